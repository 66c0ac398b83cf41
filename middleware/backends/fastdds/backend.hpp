// i2a — the Fast DDS backend's private declarations: vendor handles, the shared participant core,
// the one error helper, and the QoS mapping used by the writer and reader files.
//
// Ownership: a ParticipantCore owns the DomainParticipant (unless it adopted the application's)
// and the topics it created. The participant backend and every writer/reader hold it by
// shared_ptr, so the vendor participant outlives each endpoint whatever order the API objects are
// destroyed in. Each endpoint owns its own publisher or subscriber (partitions are per endpoint),
// its listener and its vendor writer or reader, declared in that order so the vendor entity is
// deleted first and its listener only afterwards.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "i2a/middleware/transport.hpp"

namespace i2a::mw::fastdds {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

inline constexpr const char* vendor_name = "fastdds";

// ---- the one place where vendor failures become i2a errors ----

/// Throws i2a::TransportError "fastdds: <what>: <why>".
[[noreturn]] void fail(const std::string& what, const std::string& why);
/// Throws unless `rc` is OK, naming the return code.
void check(ReturnCode rc, const std::string& what);
/// Throws when a create_* call returned null (Fast DDS logs the reason itself).
template <class T>
T* check_created(T* entity, const std::string& what) {
    if (entity == nullptr) fail(what, "refused by Fast DDS (its log above says why)");
    return entity;
}
/// "RETCODE_TIMEOUT", ... for messages.
const char* return_code_name(ReturnCode rc) noexcept;

// ---- move-only vendor handles ----

struct ParticipantDeleter {
    bool owned = true;  ///< false for an adopted participant: the application deletes it
    void operator()(dds::DomainParticipant* p) const noexcept;
};
struct TopicDeleter {
    dds::DomainParticipant* owner = nullptr;
    void operator()(dds::Topic* t) const noexcept { owner->delete_topic(t); }
};
struct PublisherDeleter {
    dds::DomainParticipant* owner = nullptr;
    void operator()(dds::Publisher* p) const noexcept { owner->delete_publisher(p); }
};
struct SubscriberDeleter {
    dds::DomainParticipant* owner = nullptr;
    void operator()(dds::Subscriber* s) const noexcept { owner->delete_subscriber(s); }
};
struct DataWriterDeleter {
    dds::Publisher* owner = nullptr;
    void operator()(dds::DataWriter* w) const noexcept {
        // Stop callbacks first: a late one must not reach a listener about to be destroyed.
        w->set_listener(nullptr, dds::StatusMask::none());
        owner->delete_datawriter(w);
    }
};
struct DataReaderDeleter {
    dds::Subscriber* owner = nullptr;
    void operator()(dds::DataReader* r) const noexcept {
        r->set_listener(nullptr, dds::StatusMask::none());
        owner->delete_datareader(r);
    }
};

using ParticipantHandle = std::unique_ptr<dds::DomainParticipant, ParticipantDeleter>;
using TopicHandle = std::unique_ptr<dds::Topic, TopicDeleter>;
using PublisherHandle = std::unique_ptr<dds::Publisher, PublisherDeleter>;
using SubscriberHandle = std::unique_ptr<dds::Subscriber, SubscriberDeleter>;
using DataWriterHandle = std::unique_ptr<dds::DataWriter, DataWriterDeleter>;
using DataReaderHandle = std::unique_ptr<dds::DataReader, DataReaderDeleter>;

// ---- the participant shared by its endpoints ----

/// The default profiles a vendor XML file marks with is_default_profile="true".
struct XmlDefaults {
    std::string file;
    std::string participant;
    std::string data_writer;
    std::string data_reader;
};

/// A participant id held for the lifetime of one participant (see participant.cpp for why i2a
/// numbers its participants itself). Move-only.
class ParticipantIdLease {
public:
    ParticipantIdLease() = default;
    /// The lowest id no live lease of this process holds.
    static ParticipantIdLease acquire();
    ParticipantIdLease(ParticipantIdLease&& other) noexcept : id_(other.id_) { other.id_ = -1; }
    ParticipantIdLease& operator=(ParticipantIdLease&& other) noexcept;
    ParticipantIdLease(const ParticipantIdLease&) = delete;
    ParticipantIdLease& operator=(const ParticipantIdLease&) = delete;
    ~ParticipantIdLease();
    std::int32_t id() const noexcept { return id_; }

private:
    explicit ParticipantIdLease(std::int32_t id) : id_(id) {}
    std::int32_t id_ = -1;
};

/// A topic as an endpoint uses it. `foreign` is empty when the topic's type is i2a's own type
/// support; otherwise it is the type support the application registered under the i2a type name on
/// an adopted participant, which the endpoint bridges to (see foreign_type.hpp).
struct TopicRef {
    dds::Topic* topic = nullptr;
    dds::TypeSupport foreign;
};

class ParticipantCore {
public:
    /// Creates the vendor participant (network section and vendor XML applied). Throws TransportError.
    explicit ParticipantCore(const TransportConfig& config);
    /// Adopts the application's participant (never deleted here).
    explicit ParticipantCore(dds::DomainParticipant* adopted);
    ParticipantCore(const ParticipantCore&) = delete;
    ParticipantCore& operator=(const ParticipantCore&) = delete;
    ~ParticipantCore() = default;

    dds::DomainParticipant& participant() const noexcept { return *participant_; }
    const XmlDefaults& xml() const noexcept { return xml_; }
    std::int32_t domain_id() const noexcept { return domain_id_; }

    /// The topic `name` of `kind`: registers i2a's type support for the kind unless the participant
    /// already has one of that name (an adopted participant's application may have registered its
    /// own), and creates the topic unless the participant has it already (then it is used, not
    /// owned). Throws TransportError when the name is already used with another type. Thread-safe.
    TopicRef topic(const std::string& name, MessageKind kind);

private:
    static dds::DomainParticipant* create(dds::DomainParticipantFactory* factory, std::int32_t domain_id,
                                          const dds::DomainParticipantQos& qos);

    // Declared first: released only after the participant that holds it is gone.
    ParticipantIdLease id_;
    // Destroyed after the topics below, which belong to it.
    ParticipantHandle participant_;
    XmlDefaults xml_;
    std::int32_t domain_id_ = 0;
    std::mutex mutex_;
    std::array<dds::TypeSupport, message_kind_count> types_{};  // empty until looked up
    std::map<std::string, std::pair<MessageKind, TopicRef>> topics_;  // every topic an endpoint used
    std::vector<TopicHandle> owned_topics_;  // the topics i2a created; deleted before participant_
};

/// i2a's type support of `kind` (a new NeutralTypeSupport, see type_support.hpp).
dds::TypeSupport make_type_support(MessageKind kind);
/// Whether `type` is i2a's own type support (of any kind).
bool is_own_type_support(const dds::TypeSupport& type) noexcept;

// ---- QoS mapping (qos.cpp) ----

/// The vendor duration of an i2a one (absent = infinite).
eprosima::fastrtps::Duration_t to_duration(const OptionalDuration& d) noexcept;
eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d) noexcept;

/// The writer QoS of `spec`: the XML default data_writer profile when the file has one (else the
/// backend's base), with every field of the i2a profile applied on top.
dds::DataWriterQos writer_qos(const ParticipantCore& core, dds::Publisher& publisher, const QosProfile& qos);
/// The reader QoS, as writer_qos.
dds::DataReaderQos reader_qos(const ParticipantCore& core, dds::Subscriber& subscriber, const QosProfile& qos);
/// Publisher / subscriber QoS carrying the profile's partitions (empty = the default partition).
dds::PublisherQos publisher_qos(const QosProfile& qos);
dds::SubscriberQos subscriber_qos(const QosProfile& qos);

// ---- endpoints (writer.cpp, reader.cpp) ----

std::unique_ptr<WriterBackend> make_writer(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec,
                                           EndpointState& state);
std::unique_ptr<ReaderBackend> make_reader(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec,
                                           EndpointState& state);

/// "fastdds writer on 'i2a/observation'" and the like, for error messages.
std::string describe(const char* endpoint, const EndpointSpec& spec);

}  // namespace i2a::mw::fastdds
