// The Fast DDS reader: takes straight into the caller's buffers, reads with loans, counts what is
// available without a false zero, and a listener that only posts to EndpointState.
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/core/UserAllocatedSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <vector>

#include "backend.hpp"
#include "wire_types.hpp"

namespace i2a::mw::fastdds {

namespace {

class ReaderListener final : public dds::DataReaderListener {
public:
    explicit ReaderListener(EndpointState& state) : state_(state) {}

    void on_data_available(dds::DataReader*) override { state_.post_data_available(); }
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
        state_.post_matched(s.current_count, s.total_count_change);
    }
    void on_requested_deadline_missed(dds::DataReader*, const dds::RequestedDeadlineMissedStatus& s) override {
        state_.post_deadline_missed(static_cast<std::uint32_t>(s.total_count_change));
    }
    void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
        const int change = std::abs(s.alive_count_change) + std::abs(s.not_alive_count_change);
        state_.post_liveliness_changed(s.alive_count, static_cast<std::uint32_t>(change));
    }
    void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& s) override {
        state_.post_sample_rejected(static_cast<std::uint32_t>(s.total_count_change));
    }
    void on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus& s) override {
        state_.post_incompatible_qos(static_cast<std::uint32_t>(s.total_count_change),
                                     static_cast<std::int32_t>(s.last_policy_id));
    }
    void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
        state_.post_sample_lost(static_cast<std::uint32_t>(s.total_count_change));
    }

    static dds::StatusMask mask() {
        return dds::StatusMask::data_available() << dds::StatusMask::subscription_matched()
                                                 << dds::StatusMask::requested_deadline_missed()
                                                 << dds::StatusMask::liveliness_changed()
                                                 << dds::StatusMask::sample_rejected()
                                                 << dds::StatusMask::requested_incompatible_qos()
                                                 << dds::StatusMask::sample_lost();
    }

private:
    EndpointState& state_;
};

// Returns a read() loan however the copying that uses it ends.
struct ReturnLoan {
    dds::DataReader& reader;
    dds::LoanableCollection& data;
    dds::SampleInfoSeq& infos;
    ReturnLoan(const ReturnLoan&) = delete;
    ReturnLoan& operator=(const ReturnLoan&) = delete;
    ~ReturnLoan() { reader.return_loan(data, infos); }
};

template <MessageKind K>
class FastReader final : public ReaderBackend {
    using W = Wire<K>;

public:
    FastReader(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec, EndpointState& state)
        : core_(std::move(core)),
          subscriber_(check_created(core_->participant().create_subscriber(subscriber_qos(spec.qos), nullptr,
                                                                           dds::StatusMask::none()),
                                    "subscriber for " + describe("reader", spec)),
                      SubscriberDeleter{&core_->participant()}),
          listener_(state) {
        dds::Topic& topic = core_->topic(spec.topic, spec.kind);
        const dds::DataReaderQos qos = reader_qos(*core_, *subscriber_, spec.qos);
        reader_ = DataReaderHandle(
            check_created(subscriber_->create_datareader(&topic, qos, &listener_, ReaderListener::mask()),
                          describe("reader", spec)),
            DataReaderDeleter{subscriber_.get()});
    }

    bool take_one(void* out, SampleInfo* info) noexcept override {
        auto& neutral = *static_cast<typename W::Neutral*>(out);
        // take() wants an owned SampleInfo slot; one per thread allocates once, and keeps
        // concurrent takers apart.
        thread_local dds::SampleInfoSeq infos(1);
        for (;;) {
            typename W::Generated wire;
            try {
                W::to_wire(neutral, wire);  // Fast DDS deserialises into the caller's old buffers
            } catch (const std::exception&) {
                return false;
            }
            void* slot[1] = {&wire};
            dds::UserAllocatedSequence data(slot, 1);
            infos.length(0);
            ReturnCode rc = ReturnCode::RETCODE_ERROR;
            try {
                rc = reader_->take(data, infos, 1, dds::ANY_SAMPLE_STATE, dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
            } catch (const std::exception&) {
                rc = ReturnCode::RETCODE_ERROR;
            }
            const bool got = rc == ReturnCode::RETCODE_OK && data.length() == 1;
            const bool valid = got && infos[0].valid_data;
            // With a valid sample this hands the caller the received data; otherwise its own
            // buffers and values come back untouched. Sizes only shrink or stay: cannot throw
            // for anything but AgentStatus counters that grew, which it then reports as no sample.
            try {
                W::from_wire(wire, neutral);
            } catch (const std::exception&) {
                return false;
            }
            if (!got) return false;
            if (valid) {
                if (info != nullptr) {
                    info->source_timestamp_ns = infos[0].source_timestamp.to_ns();
                    info->reception_timestamp_ns = infos[0].reception_timestamp.to_ns();
                }
                return true;
            }
            // A dispose or unregister notice: consumed, keep looking.
        }
    }

    std::size_t read_all(void* out_vector, std::size_t max) noexcept override {
        auto& out = *static_cast<std::vector<typename W::Neutral>*>(out_vector);
        // From now on get_unread_count() misses the samples read here: see available().
        read_all_used_.store(true, std::memory_order_release);
        std::size_t appended = 0;
        dds::InstanceHandle_t previous = dds::HANDLE_NIL;
        try {
            // Instance by instance: one read() returns at most max_samples_per_read samples and
            // would return the same first ones again.
            while (appended < max) {
                dds::LoanableSequence<typename W::Generated> data;
                dds::SampleInfoSeq infos;
                const auto limit = static_cast<std::int32_t>(
                    std::min<std::size_t>(max - appended, std::numeric_limits<std::int32_t>::max()));
                const ReturnCode rc = reader_->read_next_instance(data, infos, limit, previous, dds::ANY_SAMPLE_STATE,
                                                                  dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
                if (rc != ReturnCode::RETCODE_OK) break;
                const ReturnLoan loan{*reader_, data, infos};
                for (dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
                    if (!infos[i].valid_data) continue;
                    typename W::Generated copy(data[i]);  // the loaned sample stays Fast DDS's
                    typename W::Neutral sample;
                    W::from_wire(copy, sample);
                    out.push_back(std::move(sample));
                    ++appended;
                }
                read_marked_.fetch_add(static_cast<std::size_t>(infos.length()), std::memory_order_acq_rel);
                // An unkeyed topic has one instance whose handle is HANDLE_NIL: no next one.
                const bool last = infos.length() == 0 || infos[0].instance_handle == previous;
                if (infos.length() > 0) previous = infos[0].instance_handle;
                if (last) break;
            }
        } catch (const std::exception&) {
            // Out of memory while copying: what was appended stays.
        }
        return appended;
    }

    // get_unread_count() is exact until read_all marks samples as read but leaves them in the
    // cache. From then on, zero comes only from Fast DDS's own look at the cache
    // (get_first_untaken_info), so it is never a false zero, and the count adds every sample
    // read_all has marked since the cache was last seen empty: an upper bound (except for the
    // instant between a read and its count, when it is still at least one).
    std::size_t available() noexcept override {
        const auto unread = static_cast<std::size_t>(reader_->get_unread_count());
        if (!read_all_used_.load(std::memory_order_acquire)) return unread;
        std::size_t marked = read_marked_.load(std::memory_order_acquire);
        dds::SampleInfo first;
        if (reader_->get_first_untaken_info(&first) != ReturnCode::RETCODE_OK) {
            // Empty: what read_all marked is gone. Unless it marked more meanwhile (then the CAS fails).
            read_marked_.compare_exchange_strong(marked, 0, std::memory_order_acq_rel);
            return 0;
        }
        return std::max<std::size_t>(unread + marked, 1);
    }

private:
    // Destroyed bottom-up: the vendor reader, then its listener, then its subscriber, then the core.
    std::shared_ptr<ParticipantCore> core_;
    SubscriberHandle subscriber_;
    ReaderListener listener_;
    DataReaderHandle reader_;
    std::atomic<bool> read_all_used_{false};
    std::atomic<std::size_t> read_marked_{0};
};

}  // namespace

std::unique_ptr<ReaderBackend> make_reader(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec,
                                           EndpointState& state) {
    return with_kind(spec.kind, [&](auto kind) -> std::unique_ptr<ReaderBackend> {
        return std::make_unique<FastReader<decltype(kind)::value>>(core, spec, state);
    });
}

}  // namespace i2a::mw::fastdds
