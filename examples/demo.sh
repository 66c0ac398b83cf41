#!/usr/bin/env bash
# The main demo:
#  1. the kitchen: two chefs cook onion soup in Overcooked-AI's cramped room, each an agent over DDS
#     (the kitchen's scripted planner and controller, roles split over chat), one 400-step episode
#     run by `i2a run`; it prints the summary (score, soups served) and records the episode as a PNG;
#  2. the same i2a ping-pong across every pairing of the compiled-in vendors, each side its own process;
#  3. the mission loop: `i2a planner` (a replay planner) on one vendor instructs `instructed_agent` (a point
#     world + the RSSM controller with seeded, untrained weights) on the other; the agent publishes
#     observations and actions at control rate, reports stop events, and the planner answers each stop event
#     with the next instruction. It ends after three instructions.
#   examples/demo.sh [BUILD_DIR]        environment: I2A_DEMO_DOMAIN (default 42),
#                                       I2A_DEMO_RECORD (default BUILD_DIR/kitchen_episode.png)
set -euo pipefail
build_dir=${1:-build}
i2a="$build_dir/agent/i2a"
agent="$build_dir/examples/instructed_agent"
examples=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
domain=${I2A_DEMO_DOMAIN:-42}
record=${I2A_DEMO_RECORD:-$build_dir/kitchen_episode.png}
for exe in "$i2a" "$agent"; do
  [[ -x $exe ]] || { echo "demo.sh: '$exe' is not built (build dir '$build_dir'; examples need -DI2A_BUILD_EXAMPLES=ON)" >&2; exit 2; }
done

# Every child is ended by its pid when the demo ends, however it ends.
children=()
cleanup() {
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

version=$("$i2a" --version)  # "i2a 0.1.0 (DDS vendors: cyclonedds fastdds)"
vendors=$(echo "$version" | sed -n 's/.*DDS vendors: *\(.*\))/\1/p')
read -r -a vendor_list <<<"$vendors"
echo "== $version"
echo "== kitchen: two chefs, decentralised chat, lock-step, 400 steps (examples/kitchen/two_agents.yaml)"
# The summary goes to stdout, the progress and the recorded file's path to stderr.
"$i2a" run "$examples/kitchen/two_agents.yaml" --vendor "${vendor_list[0]}" --domain "$domain" --record "$record"
echo "== ping -> pong round trips, 12 KiB samples, every vendor pairing, each side its own process"
for ping in $vendors; do
  for pong in $vendors; do
    "$i2a" pong --vendor "$pong" --domain "$domain" --size 12KiB --quiet &
    pong_pid=$!
    children+=("$pong_pid")
    printf '%-11s -> %-11s ' "$ping" "$pong"
    "$i2a" ping --vendor "$ping" --domain "$domain" --size 12KiB --count 500 --warmup 50
    wait "$pong_pid"
  done
done

# The planner takes the first compiled-in vendor, the agent the last: different ones when both are there.
planner_vendor=${vendor_list[0]}
agent_vendor=${vendor_list[${#vendor_list[@]} - 1]}
scenario="$examples/demo_scenario.yaml"
echo "== mission loop, agent rover_0, domain $domain: i2a planner (replay) on $planner_vendor" \
  "instructs instructed_agent on $agent_vendor"
# The planner logs to stderr; its closing one-line metrics JSON is left out here.
"$i2a" planner "$scenario" --agent rover_0 --vendor "$planner_vendor" --domain "$domain" \
  2> >(grep --line-buffered -v '^\[planner\] metrics {' >&2) &
planner_pid=$!
children+=("$planner_pid")
"$agent" "$scenario" --agent rover_0 --vendor "$agent_vendor" --domain "$domain" --instructions 3 --wait 10 --timeout 30
kill -TERM "$planner_pid"
wait "$planner_pid"
