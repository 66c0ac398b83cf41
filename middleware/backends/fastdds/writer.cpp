// The Fast DDS writer: hands Fast DDS a slot pointing at the caller's sample, which i2a's type
// support serialises straight from (or, on an adopted participant with the application's type
// support, goes through it), and a listener that only posts to EndpointState.
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <mutex>
#include <optional>

#include "backend.hpp"
#include "foreign_type.hpp"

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
    using N = Neutral<K>;

public:
    FastWriter(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec, EndpointState& state)
        : core_(std::move(core)),
          publisher_(check_created(core_->participant().create_publisher(publisher_qos(spec.qos), nullptr,
                                                                         dds::StatusMask::none()),
                                   "publisher for " + describe("writer", spec)),
                     PublisherDeleter{&core_->participant()}),
          listener_(state) {
        const TopicRef topic = core_->topic(spec.topic, spec.kind);
        if (!topic.foreign.empty()) foreign_.emplace(topic.foreign, describe("writer", spec));
        const dds::DataWriterQos qos = writer_qos(*core_, *publisher_, spec.qos);
        writer_ = DataWriterHandle(
            check_created(publisher_->create_datawriter(topic.topic, qos, &listener_, WriterListener::mask()),
                          describe("writer", spec)),
            DataWriterDeleter{publisher_.get()});
    }

    WriteStatus write(const void* sample) noexcept override {
        const N& neutral = *static_cast<const N*>(sample);
        ReturnCode rc = ReturnCode::RETCODE_ERROR;
        try {
            if (foreign_) {
                std::lock_guard<std::mutex> lock(foreign_mutex_);
                if (!foreign_->to_foreign(neutral)) return WriteStatus::Error;
                rc = writer_->write(foreign_->object(), dds::HANDLE_NIL);
            } else {
                // The slot lives on this stack: concurrent writes share nothing of ours, and Fast
                // DDS only reads the sample through it (getKey, the size, serialize).
                WriteSlot<N> slot(neutral);
                rc = writer_->write(&slot, dds::HANDLE_NIL);
            }
        } catch (const std::exception&) {
            rc = ReturnCode::RETCODE_ERROR;
        }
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
    // Destroyed bottom-up: the vendor writer, then the bridge, its listener, its publisher, the core.
    std::shared_ptr<ParticipantCore> core_;
    PublisherHandle publisher_;
    WriterListener listener_;
    std::mutex foreign_mutex_;
    std::optional<ForeignBridge<K>> foreign_;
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
