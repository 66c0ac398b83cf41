#include "i2a/core/error.hpp"

#include "cyclone.hpp"

namespace i2a::mw::cyclonedds {

dds_return_t check(dds_return_t rc, const std::string& what) {
    if (rc >= 0) return rc;
    throw TransportError(std::string(vendor_name) + ": " + what + ": " + dds_strretcode(rc));
}

Listener make_listener(void* arg) {
    Listener listener(dds_create_listener(arg));
    if (!listener) check(DDS_RETCODE_OUT_OF_RESOURCES, "cannot create a listener");
    return listener;
}

}  // namespace i2a::mw::cyclonedds
