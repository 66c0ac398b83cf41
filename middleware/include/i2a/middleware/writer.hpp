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
    /// the profile's max_sample_bytes. The vendor serialises straight from the sample's buffers
    /// (no copy in i2a) and only reads them, so a sample shared with other threads (a
    /// `shared_ptr<const T>`, a frame a renderer also reads) can be written as it is, even from
    /// several threads at once. Thread-safe; never throws; allocates nothing in i2a code.
    WriteResult write(const T& sample) noexcept;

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
