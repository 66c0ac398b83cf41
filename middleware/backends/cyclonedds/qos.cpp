#include "qos.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace i2a::mw::cyclonedds {

namespace {

// Cyclone's default for a reliable writer, stated here because Fast DDS uses the same value and
// the two must agree on when write() reports a full history as a timeout.
constexpr dds_duration_t max_blocking_time = DDS_MSECS(100);

dds_duration_t to_cyclone(const OptionalDuration& d) noexcept { return d ? d->count() : DDS_INFINITY; }

Qos new_qos() {
    Qos qos(dds_create_qos());
    if (!qos) check(DDS_RETCODE_OUT_OF_RESOURCES, "cannot allocate a QoS object");
    return qos;
}

std::optional<std::string> check_positive(const OptionalDuration& d, const char* field) {
    if (d && d->count() <= 0) {
        return std::string(vendor_name) + ": QoS field '" + field + "' must be a positive duration (got " +
               std::to_string(d->count()) + " ns)";
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::string> check_qos(const QosProfile& qos) {
    if (qos.durability == Durability::Transient || qos.durability == Durability::Persistent) {
        return std::string(vendor_name) + ": QoS field 'durability' " + to_string(qos.durability) +
               " needs a durability service, which Cyclone DDS 0.10 does not provide (use transient_local)";
    }
    // Sequence lengths and serialised sizes are 32-bit in Cyclone's C types and CDR.
    if (qos.max_sample_bytes > UINT32_MAX) {
        return std::string(vendor_name) + ": QoS field 'max_sample_bytes' " + std::to_string(qos.max_sample_bytes) +
               " exceeds the largest sample Cyclone DDS can carry (" + std::to_string(UINT32_MAX) + " bytes)";
    }
    if (auto problem = check_positive(qos.deadline, "deadline")) return problem;
    if (auto problem = check_positive(qos.lifespan, "lifespan")) return problem;
    if (auto problem = check_positive(qos.lease, "lease")) return problem;
    return std::nullopt;
}

Qos make_endpoint_qos(const QosProfile& profile, EndpointRole role) {
    Qos qos = new_qos();
    dds_qos_t* q = qos.get();
    const bool reliable = profile.reliability == Reliability::Reliable;
    dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, max_blocking_time);
    dds_qset_durability(
        q, profile.durability == Durability::TransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    const dds_history_kind_t history =
        profile.history == HistoryKind::KeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL;
    const std::int32_t depth = profile.history == HistoryKind::KeepLast ? profile.depth : 1;
    dds_qset_history(q, history, depth);
    dds_qset_resource_limits(q, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    dds_qset_deadline(q, to_cyclone(profile.deadline));
    dds_qset_liveliness(q,
                        profile.liveliness == LivelinessKind::Automatic ? DDS_LIVELINESS_AUTOMATIC
                        : profile.liveliness == LivelinessKind::ManualByParticipant
                            ? DDS_LIVELINESS_MANUAL_BY_PARTICIPANT
                            : DDS_LIVELINESS_MANUAL_BY_TOPIC,
                        to_cyclone(profile.lease));
    if (role == EndpointRole::Writer) {
        dds_qset_lifespan(q, to_cyclone(profile.lifespan));
        // Cyclone replays transient-local data to late joiners from the durability-service
        // history (default keep-last 1), not from the writer's history: make them the same.
        dds_qset_durability_service(q, 0, history, depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                    DDS_LENGTH_UNLIMITED);
        dds_qset_writer_data_lifecycle(q, true);
    }
    return qos;
}

Qos make_group_qos(const QosProfile& profile) {
    Qos qos = new_qos();
    if (!profile.partitions.empty()) {
        std::vector<const char*> names;
        names.reserve(profile.partitions.size());
        for (const std::string& p : profile.partitions) names.push_back(p.c_str());
        dds_qset_partition(qos.get(), static_cast<std::uint32_t>(names.size()), names.data());
    }
    return qos;
}

}  // namespace i2a::mw::cyclonedds
