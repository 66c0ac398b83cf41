// i2a — the transport benchmark's reference: the same ping-pong written directly against each
// vendor's API with its generated types, the way one would without i2a. Internal to bench/.
//
// Protocol (shared with the i2a ping/pong, so any ping talks to any pong):
//   - ping writes i2a::Observation{agent_id "ping", step i, image_encoding RGB8, image_data of
//     payload_bytes} on ping_topic; pong takes each sample and writes it back unchanged on pong_topic.
//   - ping first re-sends step 0 every 100 ms until one pong comes back (so both directions are
//     matched on the reader side), then runs `warmup` untimed and `count` timed round trips, each
//     waiting for the pong whose step equals the one sent (others are dropped).
//   - ping ends by sending a sample with done = true; pong exits on it, or after idle_timeout
//     without any sample.
//   - QoS on all four endpoints: reliable, volatile, keep-last 1, default partition.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace i2a::bench {

struct PingPongOptions {
    std::int32_t domain_id = 0;
    std::size_t payload_bytes = 64;  ///< length of image_data in each sample
    int count = 2000;                ///< timed round trips
    int warmup = 100;                ///< untimed round trips before them
    std::string ping_topic = "i2a/bench/ping";
    std::string pong_topic = "i2a/bench/pong";
    std::chrono::milliseconds match_timeout{15000};  ///< for the first pong to come back
    std::chrono::milliseconds reply_timeout{5000};   ///< for each later pong
    std::chrono::milliseconds idle_timeout{30000};   ///< pong: exit after this long without a sample
};

/// Runs the ping side; returns `count` round-trip times in nanoseconds.
/// Throws i2a::Error when no pong answers within the timeouts.
std::vector<std::int64_t> raw_fastdds_ping(const PingPongOptions& options);
/// Runs the pong side until ping's done sample or idle_timeout; returns the samples echoed.
std::uint64_t raw_fastdds_pong(const PingPongOptions& options);

std::vector<std::int64_t> raw_cyclonedds_ping(const PingPongOptions& options);
std::uint64_t raw_cyclonedds_pong(const PingPongOptions& options);

}  // namespace i2a::bench
