// i2a — results and counters returned on the hot path (no exceptions there).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace i2a::mw {

enum class WriteStatus : std::uint8_t {
    Ok,
    TooLarge,  ///< the sample's size bound exceeds the profile's max_sample_bytes; nothing was sent
    Timeout,   ///< a reliable writer's history was full for longer than the blocking time
    Error,     ///< the vendor refused the write
};

/// The outcome of one write. Converts to true when the sample was accepted.
struct [[nodiscard]] WriteResult {
    WriteStatus status = WriteStatus::Ok;
    std::size_t size_bytes = 0;  ///< the sample's serialised size bound
    std::size_t limit_bytes = 0;  ///< the profile's max_sample_bytes

    explicit operator bool() const noexcept { return status == WriteStatus::Ok; }
    /// A one-line description, e.g. "sample of 5000000 bytes exceeds max_sample_bytes 4194304".
    std::string message() const;
};

/// Per-endpoint status counters, updated by the backend's listener and readable at any time.
/// `matched` is the current number of matched remote endpoints as this endpoint sees it.
struct EndpointCounters {
    std::int32_t matched = 0;
    std::uint64_t matched_total = 0;     ///< matches ever made
    std::uint64_t deadline_missed = 0;   ///< offered (writer) or requested (reader) deadline misses
    std::uint64_t incompatible_qos = 0;  ///< offered (writer) or requested (reader) incompatible QoS
    std::int32_t last_incompatible_policy = -1;  ///< DDS QosPolicyId_t of the last incompatibility
    std::uint64_t sample_lost = 0;       ///< reader only
    std::uint64_t sample_rejected = 0;   ///< reader only
    std::uint64_t liveliness_lost = 0;   ///< writer only
    std::int32_t alive_writers = 0;      ///< reader only: writers currently alive
    std::uint64_t liveliness_changed = 0;  ///< reader only
    std::uint64_t data_available = 0;    ///< reader only: data-available notifications
    /// Reader only: samples dropped because their key is not in ReaderOptions::keys (never
    /// deserialised, never returned).
    std::uint64_t filtered = 0;
    /// Reader only: samples dropped because their payload did not decode (truncated, garbage, an
    /// unknown encapsulation or an enumerator out of range). Vendors that check payloads on reception
    /// drop them before i2a sees them and never count them here.
    std::uint64_t malformed = 0;
};

/// Metadata of one received sample.
struct SampleInfo {
    std::int64_t source_timestamp_ns = 0;
    std::int64_t reception_timestamp_ns = 0;  ///< 0 when the vendor does not provide it
};

}  // namespace i2a::mw
