// The Fast DDS participant: vendor XML, the network section, type and topic registration, and the
// backend's one error helper.
#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <tinyxml2.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <set>

#include "backend.hpp"
#include "host_interfaces.hpp"
#include "i2a/core/error.hpp"
#include "security_properties.hpp"
#include "type_support.hpp"

namespace i2a::mw::fastdds {

// ---- errors ----

const char* return_code_name(ReturnCode rc) noexcept {
    switch (rc()) {
        case ReturnCode::RETCODE_OK: return "RETCODE_OK";
        case ReturnCode::RETCODE_ERROR: return "RETCODE_ERROR";
        case ReturnCode::RETCODE_UNSUPPORTED: return "RETCODE_UNSUPPORTED";
        case ReturnCode::RETCODE_BAD_PARAMETER: return "RETCODE_BAD_PARAMETER";
        case ReturnCode::RETCODE_PRECONDITION_NOT_MET: return "RETCODE_PRECONDITION_NOT_MET";
        case ReturnCode::RETCODE_OUT_OF_RESOURCES: return "RETCODE_OUT_OF_RESOURCES";
        case ReturnCode::RETCODE_NOT_ENABLED: return "RETCODE_NOT_ENABLED";
        case ReturnCode::RETCODE_IMMUTABLE_POLICY: return "RETCODE_IMMUTABLE_POLICY";
        case ReturnCode::RETCODE_INCONSISTENT_POLICY: return "RETCODE_INCONSISTENT_POLICY";
        case ReturnCode::RETCODE_ALREADY_DELETED: return "RETCODE_ALREADY_DELETED";
        case ReturnCode::RETCODE_TIMEOUT: return "RETCODE_TIMEOUT";
        case ReturnCode::RETCODE_NO_DATA: return "RETCODE_NO_DATA";
        case ReturnCode::RETCODE_ILLEGAL_OPERATION: return "RETCODE_ILLEGAL_OPERATION";
        case ReturnCode::RETCODE_NOT_ALLOWED_BY_SECURITY: return "RETCODE_NOT_ALLOWED_BY_SECURITY";
    }
    return "unknown return code";
}

void fail(const std::string& what, const std::string& why) {
    throw TransportError(std::string(vendor_name) + ": " + what + ": " + why);
}

void check(ReturnCode rc, const std::string& what) {
    if (rc != ReturnCode::RETCODE_OK) fail(what, return_code_name(rc));
}

std::string describe(const char* endpoint, const EndpointSpec& spec) {
    return std::string(endpoint) + " of " + std::string(type_name(spec.kind)) + " on '" + spec.topic + "'";
}

void ParticipantDeleter::operator()(dds::DomainParticipant* p) const noexcept {
    if (!owned) return;  // the application's participant: what i2a created on it is gone already
    // Everything i2a created is gone by now (endpoints hold the core); this catches the rest.
    p->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

// ---- types ----

dds::TypeSupport make_type_support(MessageKind kind) {
    return with_kind(kind, [](auto k) { return dds::TypeSupport(new NeutralTypeSupport<decltype(k)::value>()); });
}

bool is_own_type_support(const dds::TypeSupport& type) noexcept {
    const eprosima::fastdds::dds::TopicDataType* t = type.get();
    using K = MessageKind;
    return dynamic_cast<const NeutralTypeSupport<K::Observation>*>(t) != nullptr ||
           dynamic_cast<const NeutralTypeSupport<K::Action>*>(t) != nullptr ||
           dynamic_cast<const NeutralTypeSupport<K::Instruction>*>(t) != nullptr ||
           dynamic_cast<const NeutralTypeSupport<K::StopEvent>*>(t) != nullptr ||
           dynamic_cast<const NeutralTypeSupport<K::Chat>*>(t) != nullptr ||
           dynamic_cast<const NeutralTypeSupport<K::Status>*>(t) != nullptr;
}

// ---- vendor XML ----

namespace {

bool is_named(const tinyxml2::XMLElement* e, const char* name) { return std::strcmp(e->Name(), name) == 0; }

// Loads a vendor XML file's profiles without changing what Fast DDS keeps for the whole process on
// the application's behalf. Fast DDS makes a profile marked is_default_profile="true" the default of
// every participant, publisher and subscriber created afterwards — the application's too — so the
// marks are taken out (their names are kept: i2a applies those profiles to its own endpoints), and
// <log> (Fast DDS's log consumers) and <library_settings> are refused. The file is then loaded
// from the edited text.
XmlDefaults load_vendor_xml(dds::DomainParticipantFactory& factory, const std::string& file) {
    XmlDefaults out;
    out.file = file;
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
        throw ConfigError(file, doc.ErrorLineNum(), "transport.vendor_xml", "vendor XML does not parse");
    }
    std::vector<tinyxml2::XMLElement*> profile_lists;
    for (tinyxml2::XMLElement* top = doc.FirstChildElement(); top != nullptr; top = top->NextSiblingElement()) {
        std::vector<tinyxml2::XMLElement*> level{top};
        if (is_named(top, "dds")) {
            level.clear();
            for (auto* e = top->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) level.push_back(e);
        }
        for (tinyxml2::XMLElement* e : level) {
            if (is_named(e, "log") || is_named(e, "library_settings")) {
                throw ConfigError(file, e->GetLineNum(), "transport.vendor_xml",
                                  std::string("<") + e->Name() +
                                      "> is not applied by i2a: Fast DDS keeps it for the whole process, which belongs "
                                      "to the application (set it in the application, or in "
                                      "FASTRTPS_DEFAULT_PROFILES_FILE)");
            }
            if (is_named(e, "profiles")) profile_lists.push_back(e);
        }
    }
    for (tinyxml2::XMLElement* profiles : profile_lists) {
        for (tinyxml2::XMLElement* e = profiles->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
            const char* is_default = e->Attribute("is_default_profile");
            const char* name = e->Attribute("profile_name");
            if (is_default == nullptr) continue;
            const bool marked = std::strcmp(is_default, "true") == 0;
            if (marked && name != nullptr) {
                const std::string element = e->Name();
                if (element == "participant") out.participant = name;
                if (element == "data_writer" || element == "publisher") out.data_writer = name;
                if (element == "data_reader" || element == "subscriber") out.data_reader = name;
            }
            e->DeleteAttribute("is_default_profile");
        }
    }
    tinyxml2::XMLPrinter printer;
    doc.Print(&printer);
    const std::string text(printer.CStr(), static_cast<std::size_t>(printer.CStrSize() - 1));
    // Fast DDS refuses a profile name it already has, so a text is loaded once per process (as
    // load_XML_profiles_file does for a file name); another participant of the same file reuses it.
    static std::mutex mutex;
    static std::set<std::string> loaded;
    std::lock_guard<std::mutex> lock(mutex);
    if (loaded.count(text) != 0) return out;
    if (factory.load_XML_profiles_string(text.data(), text.size()) != ReturnCode::RETCODE_OK) {
        fail("vendor XML '" + file + "'", "not a valid Fast DDS profiles file (Fast DDS's log above says why)");
    }
    loaded.insert(text);
    return out;
}

// ---- network section ----

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

bool is_ipv4(const std::string& text) {
    in_addr addr{};
    return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

bool is_loopback(const std::string& ipv4) { return ipv4.rfind("127.", 0) == 0; }

// Interface names and addresses to the IPv4 addresses Fast DDS's whitelist wants (2.9 matches
// addresses only, and silently drops every entry it does not find, so unknown entries fail here).
std::vector<std::string> whitelist(const std::vector<std::string>& entries) {
    ResolvedInterfaces resolved = resolve_interfaces(entries);
    if (!resolved.problem.empty()) fail("transport.network.interfaces", resolved.problem);
    return std::move(resolved.addresses);
}

std::string resolve_peer(const std::string& peer) {
    if (is_ipv4(peer)) return peer;
    addrinfo hints{};
    hints.ai_family = AF_INET;
    addrinfo* result = nullptr;
    const int rc = getaddrinfo(peer.c_str(), nullptr, &hints, &result);
    if (rc != 0 || result == nullptr) {
        fail("transport.network.initial_peers",
             "cannot resolve '" + peer + "' to an IPv4 address: " + gai_strerror(rc));
    }
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(result->ai_addr)->sin_addr, text, sizeof(text));
    freeaddrinfo(result);
    return text;
}

Locator_t udp_locator(const std::string& ipv4, std::uint32_t port) {
    Locator_t locator;
    locator.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(locator, ipv4);
    locator.port = port;
    return locator;
}

// Fast DDS's built-in transport pair (UDPv4 + shared memory), made explicit so that the peer range
// can be set on it. The sizes are the ones Fast DDS itself gives the built-in pair.
void add_builtin_transports(dds::DomainParticipantQos& qos, const std::vector<std::string>& udp_whitelist,
                            bool with_shm) {
    auto udp = std::make_shared<UDPv4TransportDescriptor>();
    udp->sendBufferSize = qos.transport().send_socket_buffer_size;
    udp->receiveBufferSize = qos.transport().listen_socket_buffer_size;
    udp->interfaceWhiteList = udp_whitelist;
    qos.transport().user_transports.insert(qos.transport().user_transports.begin(), udp);
    if (with_shm) {
        auto shm = std::make_shared<SharedMemTransportDescriptor>();
        shm->segment_size(2 * std::max(udp->sendBufferSize, udp->receiveBufferSize));
        shm->max_message_size(udp->max_message_size());
        qos.transport().user_transports.insert(qos.transport().user_transports.begin() + 1, shm);
    }
    qos.transport().use_builtin_transports = false;
}

// Renders the YAML network section on top of `qos` (which may come from the vendor XML). Each
// setting applies only where the YAML departs from "the vendor's choice": interfaces listed,
// multicast off, peers given. The peer range always applies (Fast DDS's default of 4 is too few
// for unicast discovery among 10 participants).
void apply_network(const NetworkConfig& net, std::int32_t domain_id, dds::DomainParticipantQos& qos) {
    auto& builtin = qos.wire_protocol().builtin;
    if (!net.interfaces.empty()) {
        const std::vector<std::string> addresses = whitelist(net.interfaces);
        // Shared memory never leaves the host: it stays when loopback is allowed, goes otherwise.
        const bool loopback = std::any_of(addresses.begin(), addresses.end(), is_loopback);
        qos.transport().user_transports.clear();
        add_builtin_transports(qos, addresses, loopback && net.shared_memory);
    } else if (qos.transport().use_builtin_transports) {
        add_builtin_transports(qos, {}, net.shared_memory);
    }
    const auto range = static_cast<std::uint32_t>(net.max_participant_index) + 1;
    for (auto& transport : qos.transport().user_transports) transport->maxInitialPeersRange = range;

    std::vector<std::string> peers;
    for (const std::string& p : net.initial_peers) peers.push_back(resolve_peer(p));
    if (!net.multicast) {
        // A unicast metatraffic locator with no multicast one is Fast DDS's "no multicast" switch;
        // port 0 lets it pick the well-known port of its participant id.
        builtin.metatrafficMulticastLocatorList.clear();
        builtin.metatrafficUnicastLocatorList.clear();
        builtin.metatrafficUnicastLocatorList.push_back(udp_locator("0.0.0.0", 0));
        if (peers.empty()) peers.push_back("127.0.0.1");
        builtin.initialPeersList.clear();
    } else if (!peers.empty()) {
        // Peers replace Fast DDS's default initial peer, the multicast group: keep it alongside.
        builtin.initialPeersList.clear();
        const std::uint32_t port = qos.wire_protocol().port.getMulticastPort(static_cast<std::uint32_t>(domain_id));
        builtin.initialPeersList.push_back(udp_locator("239.255.0.1", port));
    }
    for (const std::string& p : peers) builtin.initialPeersList.push_back(udp_locator(p, 0));
}

// ---- security ----

// The builtin plugins of Fast DDS 2.9 and the scenario's files, as participant properties.
void apply_security(const ParticipantSecurity& security, dds::DomainParticipantQos& qos) {
    if (!security.enabled()) return;
    auto& props = qos.properties().properties();
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    for (const auto& [name, value] : security_file_properties(security)) {
        // dds.sec.auth.identity_ca -> dds.sec.auth.builtin.PKI-DH.identity_ca, and so on.
        const bool auth = name.rfind("dds.sec.auth.", 0) == 0;
        const std::string prefix = auth ? "dds.sec.auth." : "dds.sec.access.";
        const std::string plugin = auth ? "builtin.PKI-DH." : "builtin.Access-Permissions.";
        props.emplace_back(prefix + plugin + name.substr(prefix.size()), value);
    }
}

// ---- participant ids ----

// Fast DDS numbers a process's participants 0, 1, 2, ... and never reuses a number, and the
// number picks the participant's well-known unicast discovery port. Unicast discovery probes only
// the ports of ids 0..max_participant_index on each peer, so a process that creates and deletes
// participants (a test binary, a gateway that reconnects) soon has participants nobody finds.
// i2a therefore hands out the lowest id no live participant of the process holds.
std::mutex ids_mutex;
std::set<std::int32_t> ids_in_use;

// The ids of the participants of this process that i2a did not make (the application's): the
// little-endian bytes 8..11 of a Fast DDS participant's GUID prefix. Asking Fast DDS for an id one
// of them holds must never happen: the participant Fast DDS then fails to enable has that one's GUID,
// and deleting it breaks the application's participant.
std::set<std::int32_t> ids_of_other_participants() {
    std::set<std::int32_t> ids;
    auto* factory = dds::DomainParticipantFactory::get_instance();
    for (dds::DomainId_t domain = 0; domain <= static_cast<dds::DomainId_t>(max_domain_id); ++domain) {
        for (const dds::DomainParticipant* p : factory->lookup_participants(domain)) {
            const auto& prefix = p->guid().guidPrefix.value;
            ids.insert(static_cast<std::int32_t>(std::uint32_t{prefix[8]} | std::uint32_t{prefix[9]} << 8 |
                                                 std::uint32_t{prefix[10]} << 16 | std::uint32_t{prefix[11]} << 24));
        }
    }
    return ids;
}

}  // namespace

ParticipantIdLease ParticipantIdLease::acquire() {
    std::lock_guard<std::mutex> lock(ids_mutex);
    const std::set<std::int32_t> others = ids_of_other_participants();
    std::int32_t id = 0;
    while (ids_in_use.count(id) != 0 || others.count(id) != 0) ++id;
    ids_in_use.insert(id);
    return ParticipantIdLease(id);
}

ParticipantIdLease& ParticipantIdLease::operator=(ParticipantIdLease&& other) noexcept {
    if (this != &other) {
        ParticipantIdLease old(id_);  // released at the end of this scope
        id_ = other.id_;
        other.id_ = -1;
    }
    return *this;
}

ParticipantIdLease::~ParticipantIdLease() {
    if (id_ < 0) return;
    std::lock_guard<std::mutex> lock(ids_mutex);
    ids_in_use.erase(id_);
}

// ---- the participant ----

ParticipantCore::ParticipantCore(const TransportConfig& config) : domain_id_(config.domain_id) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // The library defaults, not the factory's current defaults, which an XML file loaded for
    // another participant of this process may have changed.
    dds::DomainParticipantQos qos;
    if (!config.vendor_xml_file.empty()) {
        const std::string& file = config.vendor_xml_file;
        xml_ = load_vendor_xml(*factory, file);
        if (!xml_.participant.empty()) {
            check(factory->get_participant_qos_from_profile(xml_.participant, qos),
                  "participant profile '" + xml_.participant + "' of vendor XML '" + file + "'");
        }
    }
    qos.name(config.participant_name);
    apply_network(config.network, config.domain_id, qos);
    apply_security(config.security, qos);
    std::string what = "participant on domain " + std::to_string(config.domain_id);
    if (config.security.enabled()) {
        what += " with DDS Security as '" + config.security.name + "' (certificate " + config.security.certificate +
                ", permissions " + config.security.permissions + ")";
    }
    if (qos.wire_protocol().participant_id >= 0) {  // the vendor XML chose one: keep it
        participant_.reset(check_created(create(factory, config.domain_id, qos), what));
        return;
    }
    id_ = ParticipantIdLease::acquire();
    qos.wire_protocol().participant_id = id_.id();
    participant_.reset(check_created(create(factory, config.domain_id, qos), what));
}

dds::DomainParticipant* ParticipantCore::create(dds::DomainParticipantFactory* factory, std::int32_t domain_id,
                                                const dds::DomainParticipantQos& qos) {
    return factory->create_participant(static_cast<dds::DomainId_t>(domain_id), qos, nullptr, dds::StatusMask::none());
}

ParticipantCore::ParticipantCore(dds::DomainParticipant* adopted)
    : participant_(adopted, ParticipantDeleter{false}), domain_id_(static_cast<std::int32_t>(adopted->get_domain_id())) {}

TopicRef ParticipantCore::topic(const std::string& name, MessageKind kind) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = topics_.find(name);
    if (it != topics_.end()) {
        if (it->second.first != kind) {
            fail("topic '" + name + "'", "already used with type " + std::string(type_name(it->second.first)) +
                                             " in this participant, not " + std::string(type_name(kind)));
        }
        return it->second.second;
    }
    const std::string type = std::string(type_name(kind));
    dds::TypeSupport& registered = types_[static_cast<std::size_t>(kind)];
    if (registered.empty()) {
        // On an adopted participant the application may have registered a type support of this
        // name already (fastddsgen's, say): Fast DDS keeps one per name, so i2a bridges to it.
        registered = participant_->find_type(type);
        if (registered.empty()) {
            registered = make_type_support(kind);
            check(registered.register_type(participant_.get()), "registering type " + type);
        }
    }
    TopicRef ref;
    if (!is_own_type_support(registered)) ref.foreign = registered;
    if (dds::TopicDescription* existing = participant_->lookup_topicdescription(name)) {
        // The application's topic of that name on an adopted participant: used, never deleted.
        ref.topic = dynamic_cast<dds::Topic*>(existing);
        if (ref.topic == nullptr || existing->get_type_name() != type) {
            fail("topic '" + name + "'", "the participant already has it as a " +
                                             std::string(ref.topic == nullptr ? "content-filtered topic" : "topic") +
                                             " of type " + existing->get_type_name() + ", not " + type);
        }
    } else {
        dds::Topic* created = participant_->create_topic(name, type, dds::TOPIC_QOS_DEFAULT);
        owned_topics_.emplace_back(check_created(created, "topic '" + name + "'"), TopicDeleter{participant_.get()});
        ref.topic = created;
    }
    topics_.emplace(name, std::make_pair(kind, ref));
    return ref;
}

namespace {

class FastParticipant final : public ParticipantBackend {
public:
    explicit FastParticipant(std::shared_ptr<ParticipantCore> core, ParticipantSecurity security = {})
        : core_(std::move(core)), security_(std::move(security)) {}

    const char* vendor() const noexcept override { return vendor_name; }
    std::int32_t domain_id() const noexcept override { return core_->domain_id(); }

    std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec, EndpointState& state) override {
        // Fast DDS 2.9 creates a writer or reader its permissions do not grant (its peers then
        // refuse to match it); i2a refuses it here, as Cyclone does.
        if (!permissions_allow(security_, core_->domain_id(), spec, true)) {
            fail(describe("writer", spec), security_refusal(security_, spec, true));
        }
        return explain_refusal(security_, spec, true, [&] { return make_writer(core_, spec, state); });
    }

    std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec, EndpointState& state) override {
        if (!permissions_allow(security_, core_->domain_id(), spec, false)) {
            fail(describe("reader", spec), security_refusal(security_, spec, false));
        }
        return explain_refusal(security_, spec, false, [&] { return make_reader(core_, spec, state); });
    }

private:
    std::shared_ptr<ParticipantCore> core_;
    ParticipantSecurity security_;
};

}  // namespace

std::unique_ptr<ParticipantBackend> create_participant(const TransportConfig& config) {
    return std::make_unique<FastParticipant>(std::make_shared<ParticipantCore>(config), config.security);
}

std::unique_ptr<ParticipantBackend> adopt_participant(std::intptr_t native) {
    // Fast DDS offers no way to check that a pointer is a live participant; this is the caller's
    // promise (Participant::adopt documents it).
    auto* participant = reinterpret_cast<dds::DomainParticipant*>(native);
    return std::make_unique<FastParticipant>(std::make_shared<ParticipantCore>(participant));
}

}  // namespace i2a::mw::fastdds
