// Cyclone DDS backend — handles and the one place where return codes become errors.
//
// Private to the backend: this header includes <dds/dds.h>.
#pragma once

#include <dds/dds.h>

#include <cstddef>
#include <memory>
#include <string>

namespace i2a::mw::cyclonedds {

inline constexpr const char* vendor_name = "cyclonedds";

/// Throws i2a::TransportError "cyclonedds: <what>: <Cyclone's text for rc>" when `rc` is negative,
/// and returns `rc` otherwise (entity handles are positive return codes). The only function of the
/// backend that turns a Cyclone return code into an exception.
dds_return_t check(dds_return_t rc, const std::string& what);

/// Deletes a Cyclone entity (and, as Cyclone does, its children). dds_delete waits for listener
/// callbacks still running on the entity, so the state they post to may go right after.
struct EntityDeleter {
    /// A dds_entity_t that std::unique_ptr can hold: 0 is "none", valid handles are positive.
    struct pointer {
        dds_entity_t handle = 0;
        pointer() = default;
        pointer(std::nullptr_t) {}  // NOLINT: unique_ptr needs the implicit conversion
        explicit pointer(dds_entity_t h) : handle(h) {}
        explicit operator bool() const noexcept { return handle > 0; }
        friend bool operator==(pointer a, pointer b) noexcept { return a.handle == b.handle; }
        friend bool operator!=(pointer a, pointer b) noexcept { return a.handle != b.handle; }
    };
    void operator()(pointer p) const noexcept { (void)dds_delete(p.handle); }
};
struct EntityTag;
using Entity = std::unique_ptr<EntityTag, EntityDeleter>;

/// Wraps a freshly created entity handle; throws (through check) when creation failed.
inline Entity make_entity(dds_entity_t rc, const std::string& what) {
    return Entity(EntityDeleter::pointer(check(rc, what)));
}

/// The raw handle of an entity.
inline dds_entity_t handle(const Entity& e) noexcept { return e.get().handle; }

struct QosDeleter {
    void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

struct ListenerDeleter {
    void operator()(dds_listener_t* l) const noexcept { dds_delete_listener(l); }
};
using Listener = std::unique_ptr<dds_listener_t, ListenerDeleter>;

/// A new listener with every callback unset; throws when Cyclone cannot allocate one.
Listener make_listener(void* arg);

}  // namespace i2a::mw::cyclonedds
