// i2a — ping-pong through the i2a middleware (the measured side of the transport benchmark,
// and what `i2a ping` / `i2a pong` run). Same protocol as raw_pingpong.hpp.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "i2a/middleware/config.hpp"
#include "raw_pingpong.hpp"

namespace i2a::bench {

/// The ping side over i2a (see Pinger). Its writes and round trips throw i2a::Error when a write is
/// refused (e.g. a payload over the size limit: the message says so).
std::unique_ptr<Pinger> make_i2a_pinger(const mw::TransportConfig& transport, const mw::QosProfile& qos,
                                        const PingPongOptions& options);

/// Runs the ping side over i2a; returns `count` round-trip times in nanoseconds.
/// Throws i2a::Error when no pong answers within the timeouts or a write is refused.
std::vector<std::int64_t> i2a_ping(const mw::TransportConfig& transport, const mw::QosProfile& qos,
                                   const PingPongOptions& options);

/// Runs the pong side over i2a until ping's done sample or idle_timeout; returns samples echoed.
std::uint64_t i2a_pong(const mw::TransportConfig& transport, const mw::QosProfile& qos,
                       const PingPongOptions& options);

/// The QoS of the raw reference: reliable, volatile, keep-last 1, default partition, and a size
/// limit of at least `payload_bytes` plus headers (the default 4 MiB otherwise).
mw::QosProfile pingpong_qos(std::size_t payload_bytes);

/// Median, p99 and friends of a set of round-trip times, in microseconds.
struct RttSummary {
    std::size_t count = 0;
    double median_us = 0;
    double p99_us = 0;
    double mean_us = 0;
    double min_us = 0;
    double max_us = 0;
};
RttSummary summarize(std::vector<std::int64_t> rtt_ns);

/// The q-quantile (0 <= q <= 1, linear between neighbours) of `values`; 0 when empty.
double quantile(std::vector<double> values, double q);

}  // namespace i2a::bench
