// i2a — the transport interface every DDS backend implements.
//
// Three small pure-virtual classes. The typed Participant/Writer<T>/Reader<T> in the public API
// are thin wrappers around them. Samples cross this interface as `const void*` / `void*` pointing
// at the neutral struct of the endpoint's MessageKind (as rmw does with ros messages): the typed
// wrappers guarantee the pointee's type, the backend converts it to its generated type.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "i2a/middleware/config.hpp"
#include "i2a/middleware/endpoint_state.hpp"
#include "i2a/middleware/messages.hpp"
#include "i2a/middleware/qos.hpp"
#include "i2a/middleware/status.hpp"

namespace i2a::mw {

/// What a writer or reader is created from.
struct EndpointSpec {
    MessageKind kind = MessageKind::Observation;
    std::string topic;  ///< e.g. "i2a/observation"
    QosProfile qos;
};

class WriterBackend {
public:
    virtual ~WriterBackend() = default;

    /// Sends one sample. `sample` points at the neutral struct of the writer's kind; the size
    /// limit has already been checked. The backend may lend (move or swap) the sample's buffers to
    /// the vendor for the duration of the call, which is why the pointer is not const, but leaves
    /// the sample exactly as it was on return. Allocates nothing in i2a code for vector and string
    /// payloads (they are lent, not copied). Thread-safe for distinct samples. Returns Timeout or
    /// Error instead of throwing.
    virtual WriteStatus write(void* sample) noexcept = 0;

    /// Blocks until every matched reliable reader acknowledged all samples written so far, or
    /// the timeout passes. Returns whether they did. Thread-safe.
    virtual bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) noexcept = 0;
};

class ReaderBackend {
public:
    virtual ~ReaderBackend() = default;

    /// Moves the oldest valid sample out of the reader cache into `*out` (the neutral struct of
    /// the reader's kind) and removes it from the cache, reusing `*out`'s buffers where the vendor
    /// allows. Invalid samples (dispose/unregister notices) are consumed and skipped. Returns false
    /// when no sample is available. Never throws. Thread-safe, but two threads taking from one
    /// reader race for samples.
    virtual bool take_one(void* out, SampleInfo* info) noexcept = 0;

    /// Appends copies of up to `max` valid samples in the cache to `*out_vector` (a
    /// `std::vector<T>*` of the reader's kind) without removing them: read, not take. Samples
    /// already read are returned again. Returns how many were appended. Allocates (the copies).
    virtual std::size_t read_all(void* out_vector, std::size_t max) noexcept = 0;

    /// Samples currently in the cache that read/take would return (an upper bound is fine).
    virtual std::size_t available() noexcept = 0;
};

class ParticipantBackend {
public:
    virtual ~ParticipantBackend() = default;

    /// The registered name, e.g. "fastdds".
    virtual const char* vendor() const noexcept = 0;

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

}  // namespace i2a::mw
