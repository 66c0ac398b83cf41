// i2a — QoS profiles: one plain struct, mapped field by field onto every backend.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "i2a/middleware/messages.hpp"

namespace i2a::mw {

enum class Reliability : std::uint8_t { BestEffort, Reliable };
/// Transient and Persistent need a durability service; the shipped backends reject them at load time.
enum class Durability : std::uint8_t { Volatile, TransientLocal, Transient, Persistent };
enum class HistoryKind : std::uint8_t { KeepLast, KeepAll };
enum class LivelinessKind : std::uint8_t { Automatic, ManualByParticipant, ManualByTopic };

/// An absent duration means "infinite" (the DDS default for deadline, lifespan and lease).
using OptionalDuration = std::optional<std::chrono::nanoseconds>;

/// A named set of QoS policies for one writer or reader.
///
/// Every field is applied explicitly on both vendors (their defaults differ). Partitions are
/// per endpoint: each writer and reader gets its own publisher or subscriber.
struct QosProfile {
    std::string name = "default";
    Reliability reliability = Reliability::Reliable;
    Durability durability = Durability::Volatile;
    HistoryKind history = HistoryKind::KeepLast;
    std::int32_t depth = 1;  ///< keep-last depth; ignored for keep-all
    OptionalDuration deadline;
    OptionalDuration lifespan;
    LivelinessKind liveliness = LivelinessKind::Automatic;
    OptionalDuration lease;
    std::vector<std::string> partitions;  ///< empty = the default partition ""
    /// Writes whose serialised size bound exceeds this are refused with WriteStatus::TooLarge.
    std::uint64_t max_sample_bytes = 4u << 20;
};

/// The project defaults for each topic (README.md, "The wire contract"):
/// observation reliable keep-last 1; action reliable keep-last 1; instruction reliable,
/// transient-local, keep-last 1; stop_event reliable keep-all; chat reliable keep-all with a 10 s
/// lifespan; status best-effort keep-last 1 with automatic liveliness, 3 s lease.
QosProfile default_qos(MessageKind kind);

const char* to_string(Reliability v) noexcept;
const char* to_string(Durability v) noexcept;
const char* to_string(HistoryKind v) noexcept;
const char* to_string(LivelinessKind v) noexcept;

}  // namespace i2a::mw
