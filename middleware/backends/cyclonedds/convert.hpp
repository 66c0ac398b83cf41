// Cyclone DDS backend — the neutral structs (i2a::msg) and the idlc-generated C types.
#pragma once

#include <dds/dds.h>

#include <cstddef>

#include "i2a/middleware/messages.hpp"

namespace i2a::mw::cyclonedds {

/// What the writer and reader need to know about one message kind. All functions are
/// thread-safe for distinct arguments and never throw (allocation failure aside).
struct TypeSupport {
    const dds_topic_descriptor_t* descriptor;
    std::size_t wire_size;  ///< sizeof the generated C struct

    /// Writes the neutral sample `neutral` on `writer` through a C struct whose strings and
    /// sequences point into `neutral` (`_release = false`): Cyclone serialises straight from the
    /// caller's buffers and nothing is copied before. A status sample's counters go through a
    /// per-thread scratch array of C structs (allocation-free once large enough). Returns
    /// dds_write's code.
    dds_return_t (*write)(dds_entity_t writer, const void* neutral);

    /// Copies the received C struct `wire` into the neutral sample `neutral`, reusing the capacity
    /// of its strings and vectors.
    void (*copy_out)(const void* wire, void* neutral);

    /// Appends a copy of `wire` to `neutral_vector`, a std::vector of the neutral type.
    void (*append)(const void* wire, void* neutral_vector);

    /// Taking straight into the neutral sample, for kinds with a large sequence (the observation's
    /// image; nullptr for the others, which use copy_out). `lend_in` points that sequence of `wire`
    /// at the neutral sample's own vector, grown to hold `bound` bytes (the serialised size, which
    /// no sequence can exceed), so that Cyclone deserialises into it; `settle_in` then trims the
    /// vector to the received length, copies the other fields like copy_out and detaches the lent
    /// buffer from `wire`. `settle_in` must follow every `lend_in`. `lend_in` may throw bad_alloc.
    void (*lend_in)(void* neutral, void* wire, std::size_t bound);
    void (*settle_in)(void* wire, void* neutral);
};

/// The type support of `kind`.
const TypeSupport& type_support(MessageKind kind) noexcept;

}  // namespace i2a::mw::cyclonedds
