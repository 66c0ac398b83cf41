#include "domain.hpp"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

#include "i2a/core/error.hpp"
#include "network_xml.hpp"

namespace i2a::mw::cyclonedds {

namespace {

// Domains by id, with the number of participants holding each. A reference count of our own
// rather than weak_ptr: a domain is deleted under the registry lock, so a participant created at
// the same moment either shares it or creates it anew, never meets one that is half gone.
struct Registry {
    std::mutex mutex;
    std::map<dds_domainid_t, std::pair<std::unique_ptr<Domain>, int>> domains;
};

Registry& registry() {
    // Leaked on purpose: participants held by static objects may outlive any static registry.
    static Registry* r = new Registry;
    return *r;
}

// Cyclone reports why it refused a configuration only in its log. While a domain is created, a
// sink collects the errors for the exception and still prints everything as the default sink does.
// It takes every error of that moment: configuration errors do not carry the id of the domain
// being created, so they cannot be told from another domain's by that.
class LogCapture {
public:
    LogCapture() { dds_set_log_sink(&LogCapture::sink, this); }
    ~LogCapture() { dds_set_log_sink(nullptr, nullptr); }
    LogCapture(const LogCapture&) = delete;
    LogCapture& operator=(const LogCapture&) = delete;

    std::string errors() {
        std::lock_guard<std::mutex> lock(mutex_);
        return errors_;
    }

private:
    static void sink(void* arg, const dds_log_data_t* data) {
        auto* self = static_cast<LogCapture*>(arg);
        std::fwrite(data->message, 1, data->size, stderr);
        if (data->size == 0 || data->message[data->size - 1] != '\n') std::fputc('\n', stderr);
        if ((data->priority & (DDS_LC_ERROR | DDS_LC_FATAL)) == 0) return;
        std::string line(data->message, data->size);
        while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
        std::lock_guard<std::mutex> lock(self->mutex_);
        if (!self->errors_.empty()) self->errors_ += "; ";
        self->errors_ += line;
    }

    std::mutex mutex_;
    std::string errors_;
};

std::string describe_sources(const TransportConfig& config) {
    std::string s = "the transport.network section";
    if (!config.vendor_xml_file.empty()) s += " and vendor XML file '" + config.vendor_xml_file + "'";
    const char* env = std::getenv("CYCLONEDDS_URI");
    if (env != nullptr && *env != '\0') s += " over CYCLONEDDS_URI";
    return s;
}

}  // namespace

Domain::Domain(dds_domainid_t id, std::string config, Entity domain)
    : id_(id), config_(std::move(config)), domain_(std::move(domain)) {}

Domain::~Domain() = default;

std::shared_ptr<Domain> Domain::acquire(const TransportConfig& transport) {
    const dds_domainid_t id = static_cast<dds_domainid_t>(transport.domain_id);
    const char* env = std::getenv("CYCLONEDDS_URI");
    const std::string config = compose_domain_config(env != nullptr ? env : "", render_network_xml(transport.network),
                                                     transport.vendor_xml_file);
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    auto it = r.domains.find(id);
    if (it != r.domains.end()) {
        if (it->second.first->config() != config) {
            throw TransportError(std::string(vendor_name) + ": domain " + std::to_string(id) +
                                 " is already in use in this process with another network configuration or vendor "
                                 "XML (Cyclone DDS runs one configuration per domain and process); in use: " +
                                 it->second.first->config() + "; asked for: " + config);
        }
    } else {
        dds_entity_t rc = 0;
        std::string logged;
        {
            LogCapture capture;
            rc = dds_create_domain(id, config.c_str());
            if (rc < 0) logged = capture.errors();
        }
        if (rc == DDS_RETCODE_PRECONDITION_NOT_MET) {
            check(rc, "domain " + std::to_string(id) +
                          " was already created in this process outside i2a, so its configuration cannot be applied");
        }
        if (rc < 0) {
            check(rc, "cannot create domain " + std::to_string(id) + " from " + describe_sources(transport) +
                          (logged.empty() ? std::string() : ": " + logged));
        }
        std::unique_ptr<Domain> domain(new Domain(id, config, Entity(EntityDeleter::pointer(rc))));
        it = r.domains.emplace(id, std::make_pair(std::move(domain), 0)).first;
    }
    ++it->second.second;
    return std::shared_ptr<Domain>(it->second.first.get(), [id](Domain*) {
        Registry& reg = registry();
        std::lock_guard<std::mutex> guard(reg.mutex);
        auto found = reg.domains.find(id);
        if (found != reg.domains.end() && --found->second.second == 0) reg.domains.erase(found);
    });
}

}  // namespace i2a::mw::cyclonedds
