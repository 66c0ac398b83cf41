// The Fast DDS reader: takes and reads straight into the caller's buffers through slots (or through
// the application's type support on an adopted participant), drops excluded keys before
// deserialising, counts what is available without a false zero, and a listener that only posts to
// EndpointState.
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/core/UserAllocatedSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <optional>
#include <vector>

#include "backend.hpp"
#include "foreign_type.hpp"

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

// The element type of a loaned sequence whose samples belong to a foreign type support.
struct Opaque {};

template <MessageKind K>
class FastReader final : public ReaderBackend {
    using N = Neutral<K>;

public:
    FastReader(std::shared_ptr<ParticipantCore> core, const EndpointSpec& spec, EndpointState& state)
        : core_(std::move(core)),
          subscriber_(check_created(core_->participant().create_subscriber(subscriber_qos(spec.qos), nullptr,
                                                                           dds::StatusMask::none()),
                                    "subscriber for " + describe("reader", spec)),
                      SubscriberDeleter{&core_->participant()}),
          state_(state),
          filter_(spec.keys),
          listener_(state) {
        const TopicRef topic = core_->topic(spec.topic, spec.kind);
        if (!topic.foreign.empty()) foreign_.emplace(topic.foreign, describe("reader", spec));
        const dds::DataReaderQos qos = reader_qos(*core_, *subscriber_, spec.qos);
        reader_ = DataReaderHandle(
            check_created(subscriber_->create_datareader(topic.topic, qos, &listener_, ReaderListener::mask()),
                          describe("reader", spec)),
            DataReaderDeleter{subscriber_.get()});
    }

    bool take_one(void* out, SampleInfo* info) noexcept override {
        // take() wants an owned SampleInfo slot; one per thread allocates once, and keeps
        // concurrent takers apart.
        thread_local dds::SampleInfoSeq infos(1);
        TakeSlot<N> slot(*static_cast<N*>(out), &filter_);
        const bool got = foreign_ ? take_through_foreign(slot, infos) : take_into(slot, infos);
        state_.post_dropped(slot.filtered, slot.malformed);
        if (got && info != nullptr) {
            info->source_timestamp_ns = infos[0].source_timestamp.to_ns();
            info->reception_timestamp_ns = infos[0].reception_timestamp.to_ns();
        }
        return got;
    }

    std::size_t read_all(void* out_vector, std::size_t max) noexcept override {
        auto& out = *static_cast<std::vector<N>*>(out_vector);
        // From now on get_unread_count() misses the samples read here: see available().
        read_all_used_.store(true, std::memory_order_release);
        TakeSlot<N> counts;  // what this read dropped, over every sample
        std::size_t appended = 0;
        try {
            appended = foreign_ ? read_through_foreign(out, max, counts) : read_into(out, max, counts);
        } catch (const std::exception&) {
            // Out of memory while copying: what was appended stays.
        }
        state_.post_dropped(counts.filtered, counts.malformed);
        return appended;
    }

    // get_unread_count() is exact until read_all marks samples as read but leaves them in the
    // cache. From then on, zero comes only from Fast DDS's own look at the cache
    // (get_first_untaken_info), so it is never a false zero, and the count adds every sample
    // read_all has marked since the cache was last seen empty: an upper bound (except for the
    // instant between a read and its count, when it is still at least one). Samples of excluded
    // keys are counted until a take or read drops them (each does, before it returns).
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
    ReturnCode take_next(void* sample, dds::SampleInfoSeq& infos) noexcept {
        void* buffer[1] = {sample};
        dds::UserAllocatedSequence data(buffer, 1);
        infos.length(0);
        try {
            const ReturnCode rc =
                reader_->take(data, infos, 1, dds::ANY_SAMPLE_STATE, dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
            return rc == ReturnCode::RETCODE_OK && data.length() != 1 ? ReturnCode::RETCODE_NO_DATA : rc;
        } catch (const std::exception&) {
            return ReturnCode::RETCODE_ERROR;
        }
    }

    // Fast DDS deserialises straight into the caller's struct through the slot; a sample the slot
    // refuses (excluded key, undecodable) is removed by that same take, which goes on to the next.
    bool take_into(TakeSlot<N>& slot, dds::SampleInfoSeq& infos) noexcept {
        for (;;) {
            if (take_next(&slot, infos) != ReturnCode::RETCODE_OK) return false;
            if (infos[0].valid_data) return true;
            // A dispose or unregister notice: consumed, keep looking.
        }
    }

    bool take_through_foreign(TakeSlot<N>& slot, dds::SampleInfoSeq& infos) noexcept {
        std::lock_guard<std::mutex> lock(foreign_mutex_);
        for (;;) {
            if (take_next(foreign_->object(), infos) != ReturnCode::RETCODE_OK) return false;
            if (infos[0].valid_data && foreign_->from_foreign(foreign_->object(), slot)) return true;
        }
    }

    // Reads instance by instance (one read() returns at most max_samples_per_read samples and would
    // return the same first ones again) into slots over structs of our own, growing them until an
    // instance fits.
    std::size_t read_into(std::vector<N>& out, std::size_t max, TakeSlot<N>& counts) {
        std::size_t appended = 0;
        dds::InstanceHandle_t previous = dds::HANDLE_NIL;
        std::vector<N> samples;
        std::vector<TakeSlot<N>> slots;
        std::vector<void*> buffers;
        while (appended < max) {
            const std::size_t limit =
                std::min<std::size_t>(max - appended, static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()));
            std::size_t size = std::min<std::size_t>(limit, 16);
            std::optional<dds::SampleInfoSeq> infos;  // made anew per read: Fast DDS wants it alike to `data`
            std::int32_t got = 0;
            for (;;) {
                samples.resize(size);
                slots.clear();
                buffers.clear();
                for (N& s : samples) slots.emplace_back(s, &filter_);
                for (TakeSlot<N>& s : slots) buffers.push_back(&s);
                dds::UserAllocatedSequence data(buffers.data(), static_cast<std::int32_t>(size));
                infos.emplace(static_cast<std::int32_t>(size));  // owned, of data's maximum...
                infos->length(0);                                 // ... and empty, as data is
                const ReturnCode rc = reader_->read_next_instance(data, *infos, static_cast<std::int32_t>(size), previous,
                                                                  dds::ANY_SAMPLE_STATE, dds::ANY_VIEW_STATE,
                                                                  dds::ANY_INSTANCE_STATE);
                for (const TakeSlot<N>& s : slots) {
                    counts.filtered += s.filtered;  // each dropped sample left the cache: counted once
                    counts.malformed += s.malformed;
                }
                if (rc != ReturnCode::RETCODE_OK) return appended;
                got = data.length();
                if (static_cast<std::size_t>(got) < size || size == limit) break;
                size = std::min(limit, 2 * size);  // the instance may hold more: read it again, larger
            }
            for (std::int32_t i = 0; i < got; ++i) {
                if (!(*infos)[i].valid_data) continue;
                out.push_back(std::move(samples[static_cast<std::size_t>(i)]));
                ++appended;
            }
            read_marked_.fetch_add(static_cast<std::size_t>(got), std::memory_order_acq_rel);
            // An unkeyed topic has one instance whose handle is HANDLE_NIL: no next one.
            const bool last = got == 0 || (*infos)[0].instance_handle == previous;
            if (got > 0) previous = (*infos)[0].instance_handle;
            if (last) break;
        }
        return appended;
    }

    // The foreign type support's own loans, decoded one by one.
    std::size_t read_through_foreign(std::vector<N>& out, std::size_t max, TakeSlot<N>& counts) {
        std::lock_guard<std::mutex> lock(foreign_mutex_);
        std::size_t appended = 0;
        dds::InstanceHandle_t previous = dds::HANDLE_NIL;
        while (appended < max) {
            dds::LoanableSequence<Opaque> data;
            dds::SampleInfoSeq infos;
            const auto limit = static_cast<std::int32_t>(
                std::min<std::size_t>(max - appended, std::numeric_limits<std::int32_t>::max()));
            const ReturnCode rc = reader_->read_next_instance(data, infos, limit, previous, dds::ANY_SAMPLE_STATE,
                                                              dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
            if (rc != ReturnCode::RETCODE_OK) break;
            const ReturnLoan loan{*reader_, data, infos};
            for (dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
                if (!infos[i].valid_data) continue;
                N sample;
                TakeSlot<N> slot(sample, &filter_);
                const bool ok = foreign_->from_foreign(const_cast<void*>(data.buffer()[i]), slot);
                counts.filtered += slot.filtered;
                counts.malformed += slot.malformed;
                if (!ok) continue;
                out.push_back(std::move(sample));
                ++appended;
            }
            read_marked_.fetch_add(static_cast<std::size_t>(infos.length()), std::memory_order_acq_rel);
            const bool last = infos.length() == 0 || infos[0].instance_handle == previous;
            if (infos.length() > 0) previous = infos[0].instance_handle;
            if (last) break;
        }
        return appended;
    }

    // Destroyed bottom-up: the vendor reader, then the bridge, its listener, its subscriber, the core.
    std::shared_ptr<ParticipantCore> core_;
    SubscriberHandle subscriber_;
    EndpointState& state_;
    const KeyFilter filter_;
    ReaderListener listener_;
    std::mutex foreign_mutex_;
    std::optional<ForeignBridge<K>> foreign_;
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
