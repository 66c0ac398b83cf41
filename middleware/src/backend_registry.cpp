// The one place where DDS backends are registered. A backend folder is compiled in by
// i2a_add_backend() in CMake, which defines I2A_BACKEND_<NAME>; each provides three functions in
// namespace i2a::mw::<name>: create_participant(), adopt_participant() and check_qos().
#include "i2a/middleware/backend_registry.hpp"

#include "i2a/core/error.hpp"

namespace i2a::mw {

#ifdef I2A_BACKEND_CYCLONEDDS
namespace cyclonedds {
std::unique_ptr<ParticipantBackend> create_participant(const TransportConfig& config);
std::unique_ptr<ParticipantBackend> adopt_participant(std::intptr_t native);
std::optional<std::string> check_qos(const QosProfile& qos);
}  // namespace cyclonedds
#endif
#ifdef I2A_BACKEND_FASTDDS
namespace fastdds {
std::unique_ptr<ParticipantBackend> create_participant(const TransportConfig& config);
std::unique_ptr<ParticipantBackend> adopt_participant(std::intptr_t native);
std::optional<std::string> check_qos(const QosProfile& qos);
}  // namespace fastdds
#endif

namespace {

struct Entry {
    const char* name;
    ParticipantFactory create;
    ParticipantAdopter adopt;
    QosCheck check_qos;
};

const Entry registry[] = {
#ifdef I2A_BACKEND_CYCLONEDDS
    {"cyclonedds", &cyclonedds::create_participant, &cyclonedds::adopt_participant, &cyclonedds::check_qos},
#endif
#ifdef I2A_BACKEND_FASTDDS
    {"fastdds", &fastdds::create_participant, &fastdds::adopt_participant, &fastdds::check_qos},
#endif
    {nullptr, nullptr, nullptr, nullptr},  // keeps the array non-empty when no backend is compiled in
};

const Entry& find(const std::string& vendor, const std::string& where) {
    for (const Entry& e : registry) {
        if (e.name != nullptr && vendor == e.name) return e;
    }
    std::string known;
    for (const std::string& name : compiled_vendors()) known += (known.empty() ? "" : ", ") + name;
    if (known.empty()) known = "none: this build has no DDS backend";
    throw ConfigError("", 0, where, "unknown DDS vendor '" + vendor + "' (compiled in: " + known + ")");
}

}  // namespace

std::vector<std::string> compiled_vendors() {
    std::vector<std::string> out;
    for (const Entry& e : registry) {
        if (e.name != nullptr) out.emplace_back(e.name);
    }
    return out;
}

bool has_vendor(const std::string& vendor) {
    for (const Entry& e : registry) {
        if (e.name != nullptr && vendor == e.name) return true;
    }
    return false;
}

QosCheck qos_check_for(const std::string& vendor, const std::string& where) { return find(vendor, where).check_qos; }

std::unique_ptr<ParticipantBackend> create_participant_backend(const TransportConfig& config) {
    const Entry& entry = find(config.vendor, "transport.vendor");
    if (config.domain_id < 0 || config.domain_id > max_domain_id) {
        throw ConfigError("", 0, "transport.domain",
                          "domain id " + std::to_string(config.domain_id) + " is out of range [0, " +
                              std::to_string(max_domain_id) + "]");
    }
    return entry.create(config);
}

std::unique_ptr<ParticipantBackend> adopt_participant_backend(const std::string& vendor, std::intptr_t native) {
    const Entry& entry = find(vendor, "vendor");
    if (native == 0) throw ConfigError("", 0, "native_handle", "a null participant handle cannot be adopted");
    return entry.adopt(native);
}

std::string default_vendor() {
    for (const Entry& e : registry) {
        if (e.name != nullptr) return e.name;
    }
    return "none";
}

}  // namespace i2a::mw
