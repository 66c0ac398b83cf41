// The Fast DDS writer: lends the caller's buffers to a per-call generated object, and a listener
// that only posts to EndpointState.
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "backend.hpp"
#include "wire_types.hpp"

namespace i2a::mw::fastdds {

namespace {

class WriterListener final : public dds::DataWriterListener {
public:
    explicit WriterListener(EndpointState& state) : state_(state) {}

    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
        state_.post_matched(s.current_count, s.total_count_change);
    }
    void on_offered_deadline_missed(dds::DataWriter*, const dds::OfferedDeadlineMissedStatus& s) override {
        state_.post_deadline_missed(static_cast<std::uint32_t>(s.total_count_change));
    }
    void on_offered_incompatible_qos(dds::DataWriter*, const dds::OfferedIncompatibleQosStatus& s) override {
        state_.post_incompatible_qos(static_cast<std::uint32_t>(s.total_count_change),
                                     static_cast<std::int32_t>(s.last_policy_id));
    }
    void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& s) override {
        state_.post_liveliness_lost(static_cast<std::uint32_t>(s.total_count_change));
    }

    static dds::StatusMask mask() {
        return dds::StatusMask::publication_matched() << dds::StatusMask::offered_deadline_missed()
                                                      << dds::StatusMask::offered_incompatible_qos()
                                                      << dds::StatusMask::liveliness_lost();
    }

private:
    EndpointState& state_;
};

template <MessageKind K>
class FastWriter final : public WriterBackend {
    using W = Wire<K>;

public:
    FastWriter(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec, EndpointState& state)
        : core_(std::move(core)),
          publisher_(check_created(core_->participant().create_publisher(publisher_qos(spec.qos), nullptr,
                                                                         dds::StatusMask::none()),
                                   "publisher for " + describe("writer", spec)),
                     PublisherDeleter{&core_->participant()}),
          listener_(state) {
        dds::Topic& topic = core_->topic(spec.topic, spec.kind);
        const dds::DataWriterQos qos = writer_qos(*core_, *publisher_, spec.qos);
        writer_ = DataWriterHandle(
            check_created(publisher_->create_datawriter(&topic, qos, &listener_, WriterListener::mask()),
                          describe("writer", spec)),
            DataWriterDeleter{publisher_.get()});
    }

    WriteStatus write(void* sample) noexcept override {
        // The caller's buffers are lent for the call (the interface hands us a mutable sample
        // for that reason) and given back below.
        auto& neutral = *static_cast<typename W::Neutral*>(sample);
        // One generated object per call, so concurrent writes on this writer share nothing of ours;
        // constructing it allocates nothing (empty strings and vectors).
        typename W::Generated wire;
        try {
            W::to_wire(neutral, wire);  // throws (AgentStatus only) before lending anything
        } catch (const std::exception&) {
            return WriteStatus::Error;
        }
        ReturnCode rc = ReturnCode::RETCODE_ERROR;
        try {
            rc = writer_->write(&wire, dds::HANDLE_NIL);
        } catch (const std::exception&) {
            rc = ReturnCode::RETCODE_ERROR;
        }
        // Cannot throw: the sizes it restores are the ones to_wire just made.
        W::from_wire(wire, neutral);
        switch (rc()) {
            case ReturnCode::RETCODE_OK: return WriteStatus::Ok;
            case ReturnCode::RETCODE_TIMEOUT: return WriteStatus::Timeout;
            default: return WriteStatus::Error;
        }
    }

    bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) noexcept override {
        return writer_->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode::RETCODE_OK;
    }

private:
    // Destroyed bottom-up: the vendor writer, then its listener, then its publisher, then the core.
    std::shared_ptr<ParticipantCore> core_;
    PublisherHandle publisher_;
    WriterListener listener_;
    DataWriterHandle writer_;
};

}  // namespace

std::unique_ptr<WriterBackend> make_writer(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec,
                                           EndpointState& state) {
    return with_kind(spec.kind, [&](auto kind) -> std::unique_ptr<WriterBackend> {
        return std::make_unique<FastWriter<decltype(kind)::value>>(core, spec, state);
    });
}

}  // namespace i2a::mw::fastdds
