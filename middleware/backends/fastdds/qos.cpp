// i2a QoS profiles on Fast DDS 2.9: what the backend can do (check_qos) and the mapping of every
// profile field onto DataWriterQos / DataReaderQos / partitions.
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

#include <limits>

#include "backend.hpp"

namespace i2a::mw::fastdds {

using eprosima::fastrtps::Duration_t;

Duration_t to_duration(std::chrono::nanoseconds d) noexcept {
    const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(d);
    // Beyond Fast DDS's 32-bit seconds (68 years) is as good as infinite.
    if (d.count() < 0) return Duration_t(0, 0);
    if (seconds.count() >= std::numeric_limits<std::int32_t>::max()) return eprosima::fastrtps::c_TimeInfinite;
    return Duration_t(static_cast<std::int32_t>(seconds.count()), static_cast<std::uint32_t>((d - seconds).count()));
}

Duration_t to_duration(const OptionalDuration& d) noexcept {
    return d ? to_duration(*d) : eprosima::fastrtps::c_TimeInfinite;
}

namespace {

std::optional<std::string> check_positive(const char* field, const OptionalDuration& d) {
    if (d && d->count() <= 0) {
        return std::string("qos field '") + field + "' must be positive on " + vendor_name +
               " (omit it, or write 'infinite', for no limit)";
    }
    return std::nullopt;
}

// A keep-last writer that announces a reliable heartbeat every 3 s (Fast DDS's default) recovers
// a lost first heartbeat that late; see README.md ("transient-local writes right after creation").
constexpr std::int32_t heartbeat_period_ms = 100;

// What the backend sets where no XML profile says otherwise: unlimited instances (Fast DDS's
// default of 10 agents per keyed topic would reject the 11th), no data sharing (the generated types
// are unbounded, so it would be refused anyway; shared memory carries Fast↔Fast traffic), the
// memory policy unbounded types need, synchronous publication.
template <class Q>
void apply_base(Q& q) {
    q.resource_limits().max_samples = 0;  // 0 = unlimited in Fast DDS
    q.resource_limits().max_instances = 0;
    q.resource_limits().max_samples_per_instance = 0;
    q.data_sharing().off();
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

// The i2a profile fields, common to writers and readers.
template <class Q>
void apply_profile(Q& q, const QosProfile& p) {
    q.reliability().kind =
        p.reliability == Reliability::Reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind =
        p.durability == Durability::TransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
    q.history().kind = p.history == HistoryKind::KeepLast ? dds::KEEP_LAST_HISTORY_QOS : dds::KEEP_ALL_HISTORY_QOS;
    q.history().depth = p.history == HistoryKind::KeepLast ? p.depth : 1;
    // Fast DDS replays transient-local history from `history`; durability_service is what it
    // announces for it, so keep the two equal.
    q.durability_service().history_kind = q.history().kind;
    q.durability_service().history_depth = q.history().depth;
    q.deadline().period = to_duration(p.deadline);
    // Fast DDS readers expire samples by their own lifespan, not the writer's: set both.
    q.lifespan().duration = to_duration(p.lifespan);
    switch (p.liveliness) {
        case LivelinessKind::Automatic: q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS; break;
        case LivelinessKind::ManualByParticipant:
            q.liveliness().kind = dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
            break;
        case LivelinessKind::ManualByTopic: q.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS; break;
    }
    q.liveliness().lease_duration = to_duration(p.lease);
    // Fast DDS refuses an announcement period that is not below the lease; half of it leaves room
    // for one lost announcement.
    q.liveliness().announcement_period = p.lease ? to_duration(*p.lease / 2) : eprosima::fastrtps::c_TimeInfinite;
}

template <class Q>
Q partition_qos(const QosProfile& p) {
    Q q;
    q.partition().clear();
    for (const std::string& name : p.partitions) q.partition().push_back(name.c_str());
    return q;
}

}  // namespace

std::optional<std::string> check_qos(const QosProfile& qos) {
    if (qos.durability == Durability::Transient || qos.durability == Durability::Persistent) {
        return std::string("qos field 'durability' = ") + to_string(qos.durability) +
               " needs a durability service, which " + vendor_name +
               " does not provide here (use volatile or transient_local)";
    }
    if (auto problem = check_positive("deadline", qos.deadline)) return problem;
    if (auto problem = check_positive("lifespan", qos.lifespan)) return problem;
    if (auto problem = check_positive("lease", qos.lease)) return problem;
    if (qos.max_sample_bytes > std::numeric_limits<std::uint32_t>::max()) {
        return std::string("qos field 'max_sample_bytes' exceeds the 4 GiB payload limit of ") + vendor_name;
    }
    return std::nullopt;
}

dds::DataWriterQos writer_qos(const ParticipantCore& core, dds::Publisher& publisher, const QosProfile& qos) {
    dds::DataWriterQos q;
    if (!core.xml().data_writer.empty()) {
        check(publisher.get_datawriter_qos_from_profile(core.xml().data_writer, q),
              "data_writer profile '" + core.xml().data_writer + "' of vendor XML '" + core.xml().file + "'");
    } else {
        apply_base(q);
        q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
        q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, heartbeat_period_ms * 1000000u);
    }
    apply_profile(q, qos);
    return q;
}

dds::DataReaderQos reader_qos(const ParticipantCore& core, dds::Subscriber& subscriber, const QosProfile& qos) {
    dds::DataReaderQos q;
    if (!core.xml().data_reader.empty()) {
        check(subscriber.get_datareader_qos_from_profile(core.xml().data_reader, q),
              "data_reader profile '" + core.xml().data_reader + "' of vendor XML '" + core.xml().file + "'");
    } else {
        apply_base(q);
        // read_all returns at most this many samples per instance per call (Fast DDS's default is 32).
        q.reader_resource_limits().max_samples_per_read = 1024;
    }
    apply_profile(q, qos);
    return q;
}

dds::PublisherQos publisher_qos(const QosProfile& qos) { return partition_qos<dds::PublisherQos>(qos); }

dds::SubscriberQos subscriber_qos(const QosProfile& qos) { return partition_qos<dds::SubscriberQos>(qos); }

}  // namespace i2a::mw::fastdds
