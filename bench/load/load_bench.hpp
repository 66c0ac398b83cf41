// Load and soak over real DDS on loopback: N agents' chat at a fixed rate each, and the
// instruction / stop-event exchange of many agents, for a bounded time. Every message carries a
// sequence number (chat: per sender; instructions and stop events: the instruction id per agent),
// so the receivers count what was lost, duplicated or out of order, and its delivery latency
// (send stamp to take, one wall clock). A sampler reads the process's RSS from /proc/self/status.
// Used by the load tests (zero loss, zero duplicates) and by the `bench_load` program (figures).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace i2a::bench {

struct LoadOptions {
    std::string vendor;
    int domain = 0;
    std::string room = "load";          ///< the chat room; partitions <room>/all and <room>/control
    std::size_t chat_agents = 8;        ///< participants, each writing and reading the room
    double chat_rate = 100.0;           ///< messages per second per agent
    std::size_t control_agents = 32;    ///< agents whose instructions and stop events go back and forth
    /// Instruction -> stop-event exchanges per second per agent at most (0 = as fast as they go).
    double control_rate = 20.0;
    std::chrono::milliseconds duration{5000};
    /// After the writers stop: wait this long at most for what is still in flight (less than
    /// the chat lifespan, so every message counted is within it).
    std::chrono::milliseconds drain{8000};
    std::chrono::milliseconds rss_period{100};
};

/// One stream's figures.
struct StreamFigures {
    std::uint64_t sent = 0;        ///< samples written (chat: times the readers that should get each)
    std::uint64_t refused = 0;     ///< writes the writer refused (back-pressure): not sent, not counted as lost
    std::uint64_t received = 0;    ///< distinct samples taken
    std::uint64_t lost = 0;        ///< expected, never taken
    std::uint64_t duplicated = 0;  ///< taken more than once
    std::uint64_t out_of_order = 0;  ///< taken after a later one of the same sender
    double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  ///< delivery latency
};

struct LoadReport {
    std::string vendor;
    double seconds = 0.0;            ///< the writing phase
    StreamFigures chat, instructions, stop_events;
    double chat_per_s = 0.0;         ///< chat deliveries per second over the writing phase
    double chat_rate = 0.0;          ///< messages written per second per agent (against LoadOptions::chat_rate)
    double round_trips_per_s = 0.0;  ///< instruction -> stop event exchanges per second
    long rss_start_kib = 0, rss_peak_kib = 0, rss_end_kib = 0;
    std::string error;               ///< set when the set-up failed (no match, DDS refused)
};

/// Runs the load; throws i2a::TransportError when DDS refuses.
LoadReport run_load(const LoadOptions& options);

/// The report as one JSON object.
std::string load_report_json(const LoadReport& report);

/// VmRSS of this process in KiB (0 when /proc is not readable).
long rss_kib();

}  // namespace i2a::bench
