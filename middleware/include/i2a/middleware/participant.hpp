// i2a — a DDS participant of a run-time-chosen vendor, and the typed writers and readers it makes.
#pragma once

#include <cstdint>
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

    /// Adopts a participant the application created with the vendor's own API, so that i2a's
    /// writers and readers live on it next to the application's own entities. `native_handle` is,
    /// for "cyclonedds", the participant's dds_entity_t; for "fastdds", the
    /// eprosima::fastdds::dds::DomainParticipant* (reinterpret_cast to std::intptr_t). The
    /// application keeps ownership: i2a never deletes the participant nor changes its QoS or
    /// listener, and deletes only the entities it created itself when they go; the participant must
    /// outlive the returned object and everything created from it. What i2a does on it per vendor is
    /// in the backend READMEs. The network section and vendor XML do not apply (the participant
    /// already exists). Throws i2a::ConfigError for an unknown vendor (listing the compiled-in ones)
    /// or a null handle, i2a::TransportError when the vendor says the handle is not a participant.
    static Participant adopt(const std::string& vendor, std::intptr_t native_handle);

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

    /// A reader of T on `topic` with `options` (e.g. only some agents' samples). Throws
    /// i2a::ConfigError as create_writer, and when `options.keys` is set for a type that is not keyed
    /// (chat).
    template <class T>
    Reader<T> create_reader(const QosProfile& qos, std::string_view topic, const ReaderOptions& options);

private:
    Participant() = default;
    EndpointSpec make_spec(MessageKind kind, const QosProfile& qos, std::string_view topic,
                           const ReaderOptions* options = nullptr) const;

    TransportConfig config_;
    std::shared_ptr<ParticipantBackend> backend_;
};

}  // namespace i2a::mw

#include "i2a/middleware/detail/participant_impl.hpp"
