// Cyclone DDS backend — writers and readers.
#pragma once

#include <memory>

#include "cyclone.hpp"
#include "i2a/middleware/transport.hpp"

namespace i2a::mw::cyclonedds {

/// A writer of `spec.kind` on `topic`, with its own publisher (so that its partitions are its
/// own). Its listener posts to `state`, which must outlive it. Throws i2a::TransportError naming
/// the vendor and topic.
std::unique_ptr<WriterBackend> make_writer(dds_entity_t participant, dds_entity_t topic, const EndpointSpec& spec,
                                           EndpointState& state);

/// A reader of `spec.kind` on `topic`, with its own subscriber; as make_writer.
std::unique_ptr<ReaderBackend> make_reader(dds_entity_t participant, dds_entity_t topic, const EndpointSpec& spec,
                                           EndpointState& state);

}  // namespace i2a::mw::cyclonedds
