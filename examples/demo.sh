#!/usr/bin/env bash
# The main demo: the same i2a ping-pong across both DDS vendors, in separate processes, with
# the vendor chosen at run time (no recompilation), then a sample printed by `i2a echo`.
set -euo pipefail
build_dir=${1:-build}
i2a="$build_dir/agent/i2a"
domain=${I2A_DEMO_DOMAIN:-42}

version=$("$i2a" --version)  # "i2a 0.1.0 (DDS vendors: cyclonedds fastdds)"
vendors=$(echo "$version" | sed -n 's/.*DDS vendors: *\(.*\))/\1/p')
echo "== $version"
echo "== ping -> pong round trips, 12 KiB samples, every vendor pairing, each side its own process"
for ping in $vendors; do
  for pong in $vendors; do
    "$i2a" pong --vendor "$pong" --domain "$domain" --size 12KiB --quiet &
    pong_pid=$!
    printf '%-11s -> %-11s ' "$ping" "$pong"
    "$i2a" ping --vendor "$ping" --domain "$domain" --size 12KiB --count 500 --warmup 50
    wait "$pong_pid"
  done
done
