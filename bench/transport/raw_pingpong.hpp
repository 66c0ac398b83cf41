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
#include <memory>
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

/// The ping side of one path (i2a or a raw vendor API), kept up between timed blocks so that the
/// benchmark can alternate paths every few hundred round trips. Not thread-safe.
class Pinger {
public:
    virtual ~Pinger() = default;
    /// Re-sends step 0 every 100 ms until a pong answers, which proves both readers matched.
    /// Throws i2a::Error after options.match_timeout.
    virtual void handshake() = 0;
    /// One round trip with the next step; returns its time in nanoseconds. Throws i2a::Error when
    /// the pong does not come back within options.reply_timeout.
    virtual std::int64_t round_trip() = 0;
    /// Sends the done sample (the pong exits on it) and waits for its acknowledgement.
    virtual void finish() = 0;
};

/// Handshake, `warmup` untimed and `count` timed round trips, finish: the RTTs in nanoseconds.
std::vector<std::int64_t> run_ping(Pinger& pinger, const PingPongOptions& options);

/// The raw Fast DDS ping side (DDS-layer API, fastddsgen types, a WaitSet). Throws i2a::Error when
/// an entity cannot be created.
std::unique_ptr<Pinger> make_raw_fastdds_pinger(const PingPongOptions& options);
/// Runs the pong side until ping's done sample or idle_timeout; returns the samples echoed.
std::uint64_t raw_fastdds_pong(const PingPongOptions& options);

/// The raw Cyclone DDS ping side (C API, idlc types, a waitset on a read condition).
std::unique_ptr<Pinger> make_raw_cyclonedds_pinger(const PingPongOptions& options);
std::uint64_t raw_cyclonedds_pong(const PingPongOptions& options);

/// The raw ping side of `vendor` ("fastdds" or "cyclonedds"). Throws i2a::Error when this build has
/// no raw reference for it.
std::unique_ptr<Pinger> make_raw_pinger(const std::string& vendor, const PingPongOptions& options);

}  // namespace i2a::bench
