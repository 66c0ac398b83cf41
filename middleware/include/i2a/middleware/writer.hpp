// i2a — a typed DDS writer for one of the six i2a messages.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "i2a/middleware/endpoint_state.hpp"
#include "i2a/middleware/messages.hpp"
#include "i2a/middleware/qos.hpp"
#include "i2a/middleware/status.hpp"
#include "i2a/middleware/transport.hpp"

namespace i2a::mw {

class Participant;

/// Publishes samples of T. Move-only; keeps its participant alive.
template <class T>
class Writer {
public:
    Writer(Writer&&) noexcept = default;
    Writer& operator=(Writer&&) noexcept = default;
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;
    ~Writer() = default;

    /// Sends `sample`. Returns TooLarge (sending nothing) when its serialised size bound exceeds
    /// the profile's max_sample_bytes. Payload vectors and strings are lent to the vendor for the
    /// duration of the call instead of being copied — hence the non-const reference: the sample
    /// is unchanged when write returns, but no other thread may use it meanwhile. Thread-safe for
    /// distinct samples; never throws.
    WriteResult write(T& sample) noexcept;
    /// Sends a temporary (same as above).
    WriteResult write(T&& sample) noexcept { return write(sample); }
    /// Not available: write lends the sample's buffers, so it needs a sample it may touch. Copy a
    /// const sample first.
    WriteResult write(const T& sample) = delete;

    /// Blocks until this writer sees at least `count` matched readers. Across vendors a writer can
    /// count a reader that rejected it: barriers should wait on the reader side (Reader's
    /// wait_for_matched) or on wait_for_acknowledgments after a write.
    bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const;

    /// Blocks until all reliable matched readers acknowledged everything written; see WriterBackend.
    bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) noexcept;

    EndpointCounters counters() const noexcept { return state_->counters(); }
    const std::string& topic() const noexcept { return topic_; }
    const QosProfile& qos() const noexcept { return qos_; }

private:
    friend class Participant;
    Writer(std::shared_ptr<ParticipantBackend> parent, const EndpointSpec& spec);

    // Destruction runs bottom-up: the vendor writer goes before the state its listener posts to,
    // and both before the participant.
    std::shared_ptr<ParticipantBackend> parent_;
    std::unique_ptr<EndpointState> state_;
    std::unique_ptr<WriterBackend> impl_;
    std::string topic_;
    QosProfile qos_;
};

}  // namespace i2a::mw

#include "i2a/middleware/detail/writer_impl.hpp"
