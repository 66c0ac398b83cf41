#include <chrono>

#include "convert.hpp"
#include "endpoints.hpp"
#include "qos.hpp"

namespace i2a::mw::cyclonedds {

namespace {

// Listener callbacks run on Cyclone threads and only post to the EndpointState.
void on_publication_matched(dds_entity_t, const dds_publication_matched_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_matched(static_cast<std::int32_t>(status.current_count),
                                                   static_cast<std::int32_t>(status.total_count_change));
}
void on_offered_deadline_missed(dds_entity_t, const dds_offered_deadline_missed_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_deadline_missed(status.total_count_change);
}
void on_offered_incompatible_qos(dds_entity_t, const dds_offered_incompatible_qos_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_incompatible_qos(status.total_count_change,
                                                            static_cast<std::int32_t>(status.last_policy_id));
}
void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_liveliness_lost(status.total_count_change);
}

class Writer final : public WriterBackend {
public:
    Writer(dds_entity_t participant, dds_entity_t topic, const EndpointSpec& spec, EndpointState& state)
        : type_(type_support(spec.kind)) {
        const std::string where = "writer on topic '" + spec.topic + "'";
        publisher_ = make_entity(dds_create_publisher(participant, make_group_qos(spec.qos).get(), nullptr),
                                 "cannot create the publisher of the " + where);
        // Cyclone copies the callbacks at creation; `state` is what must stay valid, and it
        // outlives this writer (dds_delete waits for callbacks in progress).
        Listener listener = make_listener(&state);
        dds_lset_publication_matched(listener.get(), on_publication_matched);
        dds_lset_offered_deadline_missed(listener.get(), on_offered_deadline_missed);
        dds_lset_offered_incompatible_qos(listener.get(), on_offered_incompatible_qos);
        dds_lset_liveliness_lost(listener.get(), on_liveliness_lost);
        writer_ =
            make_entity(dds_create_writer(handle(publisher_), topic,
                                          make_endpoint_qos(spec.qos, EndpointRole::Writer).get(), listener.get()),
                        "cannot create the " + where);
    }

    WriteStatus write(const void* sample) noexcept override {
        const dds_return_t rc = type_.write(handle(writer_), sample);
        if (rc == DDS_RETCODE_OK) return WriteStatus::Ok;
        return rc == DDS_RETCODE_TIMEOUT ? WriteStatus::Timeout : WriteStatus::Error;
    }

    bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) noexcept override {
        return dds_wait_for_acks(handle(writer_), static_cast<dds_duration_t>(timeout.count())) == DDS_RETCODE_OK;
    }

private:
    const TypeSupport& type_;
    // Destroyed in reverse: the writer before its publisher.
    Entity publisher_;
    Entity writer_;
};

}  // namespace

std::unique_ptr<WriterBackend> make_writer(dds_entity_t participant, dds_entity_t topic, const EndpointSpec& spec,
                                           EndpointState& state) {
    return std::make_unique<Writer>(participant, topic, spec, state);
}

}  // namespace i2a::mw::cyclonedds
