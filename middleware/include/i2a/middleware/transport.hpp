// i2a — the transport interface every DDS backend implements.
//
// Three small pure-virtual classes. The typed Participant/Writer<T>/Reader<T> in the public API
// are thin wrappers around them. Samples cross this interface as `const void*` / `void*` pointing
// at the neutral struct of the endpoint's MessageKind (as rmw does with ros messages): the typed
// wrappers guarantee the pointee's type, the backend serialises it for its vendor.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "i2a/middleware/config.hpp"
#include "i2a/middleware/endpoint_state.hpp"
#include "i2a/middleware/messages.hpp"
#include "i2a/middleware/qos.hpp"
#include "i2a/middleware/reader_options.hpp"
#include "i2a/middleware/status.hpp"

namespace i2a::mw {

/// What a writer or reader is created from.
struct EndpointSpec {
    MessageKind kind = MessageKind::Observation;
    std::string topic;  ///< e.g. "i2a/observation"
    QosProfile qos;
    /// Readers only: accept just these keys (agent ids); empty = all. Only set for keyed kinds.
    std::vector<std::string> keys;
};

class WriterBackend {
public:
    virtual ~WriterBackend() = default;

    /// Sends one sample. `sample` points at the neutral struct of the writer's kind; the size
    /// limit has already been checked. The backend only reads the sample (the vendor serialises
    /// straight from its buffers, nothing is copied before), so one sample may be written from
    /// several threads at once and read by others meanwhile. Allocates nothing in i2a code.
    /// Thread-safe. Returns Timeout or Error instead of throwing.
    virtual WriteStatus write(const void* sample) noexcept = 0;

    /// Blocks until every matched reliable reader acknowledged all samples written so far, or
    /// the timeout passes. Returns whether they did. Thread-safe.
    virtual bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) noexcept = 0;
};

class ReaderBackend {
public:
    virtual ~ReaderBackend() = default;

    /// Deserialises the oldest valid sample of the reader cache straight into `*out` (the neutral
    /// struct of the reader's kind), reusing its buffers, and removes it from the cache.
    /// Invalid samples (dispose/unregister notices), samples whose key the spec's `keys` exclude
    /// (posted as filtered, never deserialised) and payloads that do not decode (posted as
    /// malformed) are consumed and skipped; `*out` is left as it was unless true is returned.
    /// Returns false when no sample is available. Never throws. Thread-safe, but two threads
    /// taking from one reader race for samples.
    virtual bool take_one(void* out, SampleInfo* info) noexcept = 0;

    /// Appends copies of up to `max` valid samples in the cache to `*out_vector` (a
    /// `std::vector<T>*` of the reader's kind) without removing them: read, not take. Samples
    /// already read are returned again; excluded and undecodable ones are dropped as by take_one.
    /// Returns how many were appended. Allocates (the copies).
    virtual std::size_t read_all(void* out_vector, std::size_t max) noexcept = 0;

    /// Samples currently in the cache that read/take would return (an upper bound is fine: it may
    /// count samples take_one then drops, which take_one removes, so a wait never spins on them).
    virtual std::size_t available() noexcept = 0;
};

class ParticipantBackend {
public:
    virtual ~ParticipantBackend() = default;

    /// The registered name, e.g. "fastdds".
    virtual const char* vendor() const noexcept = 0;

    /// The DDS domain the participant is on.
    virtual std::int32_t domain_id() const noexcept = 0;

    /// Creates a writer; its listener posts to `state`, which outlives the writer. Registers the
    /// topic and type on first use. Throws i2a::TransportError naming the vendor and topic.
    virtual std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec, EndpointState& state) = 0;
    /// Creates a reader; as create_writer.
    virtual std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec, EndpointState& state) = 0;
};

/// Returns a message when `qos` uses something this vendor cannot do (naming the field and the
/// vendor), nullopt when it is fine. Pure; used at configuration load time.
using QosCheck = std::optional<std::string> (*)(const QosProfile& qos);
/// Creates a participant. Throws i2a::TransportError (or ConfigError for a bad vendor XML).
using ParticipantFactory = std::unique_ptr<ParticipantBackend> (*)(const TransportConfig& config);
/// Wraps a participant the application created with the vendor's own API (`native` as documented for
/// Participant::adopt), without taking ownership of it. Throws i2a::TransportError when the handle
/// is not a participant of that vendor.
using ParticipantAdopter = std::unique_ptr<ParticipantBackend> (*)(std::intptr_t native);

}  // namespace i2a::mw
