#include "i2a/middleware/participant.hpp"

#include <tinyxml2.h>

#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"

namespace i2a::mw {

namespace {

// Both vendors report a malformed XML file poorly (Fast DDS: a return code; Cyclone: a log line),
// so well-formedness is checked here first, with the line of the fault.
void check_vendor_xml(const std::string& path) {
    tinyxml2::XMLDocument doc;
    const tinyxml2::XMLError err = doc.LoadFile(path.c_str());
    if (err == tinyxml2::XML_ERROR_FILE_NOT_FOUND || err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED) {
        throw ConfigError(path, 0, "transport.vendor_xml", "cannot open vendor XML file");
    }
    if (err != tinyxml2::XML_SUCCESS) {
        const char* detail = doc.ErrorStr();
        throw ConfigError(path, doc.ErrorLineNum(), "transport.vendor_xml",
                          std::string("vendor XML does not parse: ") + (detail ? detail : doc.ErrorName()));
    }
}

}  // namespace

Participant::Participant(const TransportConfig& config) : config_(config) {
    if (!config_.vendor_xml_file.empty()) check_vendor_xml(config_.vendor_xml_file);
    backend_ = create_participant_backend(config_);
}

Participant Participant::adopt(const std::string& vendor, std::intptr_t native_handle) {
    Participant p;
    p.backend_ = adopt_participant_backend(vendor, native_handle);
    p.config_.vendor = vendor;
    p.config_.domain_id = p.backend_->domain_id();
    p.config_.participant_name.clear();  // the application's participant keeps its own name
    return p;
}

EndpointSpec Participant::make_spec(MessageKind kind, const QosProfile& qos, std::string_view topic,
                                    const ReaderOptions* options) const {
    if (topic.empty()) throw ConfigError("", 0, "topic", "empty topic name");
    if (options != nullptr && !options->keys.empty() && !is_keyed(kind)) {
        throw ConfigError("", 0, "reader_options.keys",
                          std::string(type_name(kind)) +
                              " is not keyed, so a reader of it cannot filter by key (route by partition instead)");
    }
    if (const auto problem = qos_check_for(config_.vendor)(qos)) {
        throw ConfigError("", 0, "qos." + qos.name, *problem);
    }
    if (qos.history == HistoryKind::KeepLast && qos.depth < 1) {
        throw ConfigError("", 0, "qos." + qos.name + ".depth", "keep_last depth must be at least 1");
    }
    EndpointSpec spec;
    spec.kind = kind;
    spec.topic = std::string(topic);
    spec.qos = qos;
    if (options != nullptr) spec.keys = options->keys;
    return spec;
}

}  // namespace i2a::mw
