// i2a — a DDS participant of a run-time-chosen vendor, and the typed writers and readers it makes.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "i2a/middleware/config.hpp"
#include "i2a/middleware/reader.hpp"
#include "i2a/middleware/transport.hpp"
#include "i2a/middleware/writer.hpp"

namespace i2a::mw {

/// One DDS domain participant. Move-only; writers and readers keep it alive.
class Participant {
public:
    /// Creates a participant of `config.vendor` on `config.domain_id`, with the network section
    /// and any vendor XML applied. Throws i2a::ConfigError (unknown vendor — the message lists the
    /// compiled-in ones —, domain out of range, vendor XML that does not parse) or
    /// i2a::TransportError (the vendor refused). Not thread-safe against itself; the writers and
    /// readers it creates are independent.
    explicit Participant(const TransportConfig& config);

    Participant(Participant&&) noexcept = default;
    Participant& operator=(Participant&&) noexcept = default;
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;
    ~Participant() = default;

    const std::string& vendor() const noexcept { return config_.vendor; }
    std::int32_t domain_id() const noexcept { return config_.domain_id; }
    const TransportConfig& config() const noexcept { return config_; }

    /// A writer of T on `topic` (default: the type's i2a topic). Throws i2a::ConfigError when the
    /// vendor lacks a QoS field, i2a::TransportError when the vendor refuses the endpoint.
    template <class T>
    Writer<T> create_writer(const QosProfile& qos, std::string_view topic = message_traits<T>::topic);

    /// A reader of T on `topic`; as create_writer.
    template <class T>
    Reader<T> create_reader(const QosProfile& qos, std::string_view topic = message_traits<T>::topic);

private:
    EndpointSpec make_spec(MessageKind kind, const QosProfile& qos, std::string_view topic) const;

    TransportConfig config_;
    std::shared_ptr<ParticipantBackend> backend_;
};

}  // namespace i2a::mw

#include "i2a/middleware/detail/participant_impl.hpp"
