#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "convert.hpp"
#include "endpoints.hpp"
#include "key_filter.hpp"
#include "qos.hpp"

namespace i2a::mw::cyclonedds {

namespace {

// Listener callbacks run on Cyclone threads and only post to the EndpointState.
void on_subscription_matched(dds_entity_t, const dds_subscription_matched_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_matched(static_cast<std::int32_t>(status.current_count),
                                                   static_cast<std::int32_t>(status.total_count_change));
}
void on_data_available(dds_entity_t, void* arg) { static_cast<EndpointState*>(arg)->post_data_available(); }
void on_requested_deadline_missed(dds_entity_t, const dds_requested_deadline_missed_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_deadline_missed(status.total_count_change);
}
void on_requested_incompatible_qos(dds_entity_t, const dds_requested_incompatible_qos_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_incompatible_qos(status.total_count_change,
                                                            static_cast<std::int32_t>(status.last_policy_id));
}
void on_sample_lost(dds_entity_t, const dds_sample_lost_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_sample_lost(status.total_count_change);
}
void on_sample_rejected(dds_entity_t, const dds_sample_rejected_status_t status, void* arg) {
    static_cast<EndpointState*>(arg)->post_sample_rejected(status.total_count_change);
}
void on_liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
    // One event moves a writer between alive and not alive: count it once, not once per side.
    const std::uint32_t change = static_cast<std::uint32_t>(
        std::max(std::abs(status.alive_count_change), std::abs(status.not_alive_count_change)));
    static_cast<EndpointState*>(arg)->post_liveliness_changed(static_cast<std::int32_t>(status.alive_count), change);
}

// A C sample owned by the reader, which Cyclone deserialises into and keeps reusing: its sequences
// and strings grow when a larger sample comes and are never freed in between.
struct SampleDeleter {
    const dds_topic_descriptor_t* descriptor;
    void operator()(void* sample) const noexcept { dds_sample_free(sample, descriptor, DDS_FREE_ALL); }
};
using Sample = std::unique_ptr<void, SampleDeleter>;

Sample make_sample(const TypeSupport& type) {
    void* p = dds_alloc(type.wire_size);
    if (p == nullptr) check(DDS_RETCODE_OUT_OF_RESOURCES, "cannot allocate a sample");
    std::memset(p, 0, type.wire_size);
    return Sample(p, SampleDeleter{type.descriptor});
}

// A serialised sample's reference, dropped however the code that holds it ends.
struct SerdataRef {
    ddsi_serdata* data = nullptr;
    SerdataRef() = default;
    SerdataRef(const SerdataRef&) = delete;
    SerdataRef& operator=(const SerdataRef&) = delete;
    ~SerdataRef() {
        if (data != nullptr) ddsi_serdata_unref(data);
    }
};

class Reader final : public ReaderBackend {
public:
    Reader(dds_entity_t participant, dds_entity_t topic, const EndpointSpec& spec, EndpointState& state)
        : type_(type_support(spec.kind)), sample_(make_sample(type_)), state_(state), filter_(spec.keys) {
        const std::string where = "reader on topic '" + spec.topic + "'";
        subscriber_ = make_entity(dds_create_subscriber(participant, make_group_qos(spec.qos).get(), nullptr),
                                  "cannot create the subscriber of the " + where);
        // Cyclone copies the callbacks at creation; `state` is what must stay valid, and it
        // outlives this reader (dds_delete waits for callbacks in progress).
        Listener listener = make_listener(&state);
        dds_lset_subscription_matched(listener.get(), on_subscription_matched);
        dds_lset_data_available(listener.get(), on_data_available);
        dds_lset_requested_deadline_missed(listener.get(), on_requested_deadline_missed);
        dds_lset_requested_incompatible_qos(listener.get(), on_requested_incompatible_qos);
        dds_lset_sample_lost(listener.get(), on_sample_lost);
        dds_lset_sample_rejected(listener.get(), on_sample_rejected);
        dds_lset_liveliness_changed(listener.get(), on_liveliness_changed);
        reader_ =
            make_entity(dds_create_reader(handle(subscriber_), topic,
                                          make_endpoint_qos(spec.qos, EndpointRole::Reader).get(), listener.get()),
                        "cannot create the " + where);
        any_sample_ = make_entity(dds_create_readcondition(handle(reader_), DDS_ANY_STATE),
                                  "cannot create the read condition of the " + where);
    }

    bool take_one(void* out, SampleInfo* info) noexcept override {
        std::lock_guard<std::mutex> lock(sample_mutex_);
        std::uint64_t filtered = 0;
        bool got = false;
        dds_sample_info_t si;
        if (type_.lend_in != nullptr || filter_.active()) {
            got = take_serialized(out, si, filtered);
        } else {
            got = take_copied(out, si);
        }
        state_.post_dropped(filtered, malformed_);
        malformed_ = 0;
        if (got && info != nullptr) {
            info->source_timestamp_ns = si.source_timestamp;
            info->reception_timestamp_ns = 0;  // Cyclone 0.10 does not report it
        }
        return got;
    }

    std::size_t read_all(void* out_vector, std::size_t max) noexcept override {
        std::size_t appended = 0;
        std::uint64_t filtered = 0;
        std::vector<dds_instance_handle_t> excluded;
        try {
            Sample sample = make_sample(type_);
            std::vector<ddsi_serdata*> data;
            std::vector<dds_sample_info_t> infos;
            const std::size_t got = read_serialized(data, infos, std::min<std::size_t>(max, INT32_MAX));
            bool out_of_memory = false;
            for (std::size_t i = 0; i < got; ++i) {
                SerdataRef ref;
                ref.data = data[i];
                if (out_of_memory || count(infos[i], data[i], excluded) == 0) continue;
                if (!ddsi_serdata_to_sample(data[i], sample.get(), nullptr, nullptr)) continue;
                try {
                    type_.append(sample.get(), out_vector);
                    ++appended;
                } catch (...) {
                    out_of_memory = true;  // what was appended stays; every reference is still dropped
                }
            }
        } catch (...) {
            // out of memory before anything was read
        }
        // A read leaves samples in the cache; excluded ones go now, as a take would drop them.
        for (const dds_instance_handle_t ih : excluded) filtered += drop_instance(ih);
        state_.post_dropped(filtered, 0);
        return appended;
    }

    std::size_t available() noexcept override {
        // The read condition tells cheaply whether anything is cached at all.
        if (dds_triggered(handle(any_sample_)) <= 0) return 0;
        // Then count the valid samples (dispose/unregister notices are not returned by take or
        // read, so counting them would make waits return at once for nothing). Samples of excluded
        // keys are dropped here rather than counted: a wait never wakes for them, and a reader
        // that only takes when something is available does not collect them. A serialised read
        // costs a reference count per sample; a few on the stack cover the usual case.
        std::vector<dds_instance_handle_t> excluded;
        std::size_t valid = 0;
        constexpr std::uint32_t few = 16;
        ddsi_serdata* data[few];
        dds_sample_info_t infos[few];
        const dds_return_t got = dds_readcdr(handle(reader_), data, few, infos, DDS_ANY_STATE);
        try {
            if (got < static_cast<dds_return_t>(few)) {
                for (dds_return_t i = 0; i < got; ++i) valid += count(infos[i], data[i], excluded);
            } else {
                std::vector<ddsi_serdata*> all;
                std::vector<dds_sample_info_t> all_infos;
                const std::size_t n = read_serialized(all, all_infos, INT32_MAX);
                for (std::size_t i = 0; i < n; ++i) {
                    valid += count(all_infos[i], all[i], excluded);
                    ddsi_serdata_unref(all[i]);
                }
            }
        } catch (...) {
            valid = std::max<std::size_t>(valid, 1);  // out of memory: there is data, say so
        }
        for (dds_return_t i = 0; i < got; ++i) ddsi_serdata_unref(data[i]);
        std::uint64_t filtered = 0;
        for (const dds_instance_handle_t ih : excluded) filtered += drop_instance(ih);
        state_.post_dropped(filtered, 0);
        return valid;
    }

private:
    // 1 for a valid sample of an accepted key; an excluded key's instance goes into `excluded` once.
    std::size_t count(const dds_sample_info_t& info, ddsi_serdata* data, std::vector<dds_instance_handle_t>& excluded) {
        if (!info.valid_data) return 0;
        if (accepted(info.instance_handle, data)) return 1;
        if (std::find(excluded.begin(), excluded.end(), info.instance_handle) == excluded.end()) {
            excluded.push_back(info.instance_handle);
        }
        return 0;
    }

    // Takes serialised samples until one is valid and of an accepted key, then deserialises it:
    // straight into the caller's buffer for kinds that lend one (the observation image), else into
    // the reader's C sample and copied out. Excluded keys are dropped undeserialised.
    bool take_serialized(void* out, dds_sample_info_t& si, std::uint64_t& filtered) noexcept {
        for (;;) {
            // The read condition answers "empty" without the cache lock a take costs.
            if (dds_triggered(handle(any_sample_)) <= 0) return false;
            SerdataRef ref;
            if (dds_takecdr(handle(reader_), &ref.data, 1, &si, DDS_ANY_STATE) <= 0) return false;
            if (!si.valid_data) continue;  // a dispose or unregister notice: consumed, skipped
            if (!accepted(si.instance_handle, ref.data)) {
                ++filtered;
                continue;
            }
            if (deserialize(ref.data, out)) return true;
            ++malformed_;  // out of memory, or undecodable: the sample is lost, the reader goes on
        }
    }

    bool deserialize(ddsi_serdata* data, void* out) noexcept {
        if (type_.lend_in == nullptr) {
            if (!ddsi_serdata_to_sample(data, sample_.get(), nullptr, nullptr)) return false;
            try {
                type_.copy_out(sample_.get(), out);
                return true;
            } catch (...) {
                return false;
            }
        }
        bool ok = false;
        try {
            type_.lend_in(out, sample_.get(), ddsi_serdata_size(data));
            ok = ddsi_serdata_to_sample(data, sample_.get(), nullptr, nullptr);
            type_.settle_in(sample_.get(), out);
        } catch (...) {
            ok = false;
            try {
                type_.settle_in(sample_.get(), out);  // detaches whatever lend_in lent first
            } catch (...) {
            }
        }
        return ok;
    }

    // Without a key filter, kinds with no large sequence are taken into the reader's C sample.
    bool take_copied(void* out, dds_sample_info_t& si) noexcept {
        for (;;) {
            if (dds_triggered(handle(any_sample_)) <= 0) return false;
            void* buffers[1] = {sample_.get()};
            if (dds_take(handle(reader_), buffers, &si, 1, 1) <= 0) return false;
            if (!si.valid_data) continue;  // a dispose or unregister notice: consumed, skipped
            try {
                type_.copy_out(sample_.get(), out);
                return true;
            } catch (...) {
                ++malformed_;  // out of memory: the sample is lost, the reader goes on
                return false;
            }
        }
    }

    // Whether the instance `ih` (of the serialised sample `data`) has an accepted key. The key of
    // each new instance is read once from the sample's serialised bytes, then remembered: Cyclone
    // never reuses an instance handle.
    bool accepted(dds_instance_handle_t ih, ddsi_serdata* data) noexcept {
        if (!filter_.active()) return true;
        std::lock_guard<std::mutex> lock(keys_mutex_);
        const auto it = verdicts_.find(ih);
        if (it != verdicts_.end()) return it->second;
        bool verdict = false;
        try {
            // The header, the key's length and a key of up to 256 characters; all of it for a
            // longer key (once per instance).
            const std::size_t size = ddsi_serdata_size(data);
            std::string_view key;
            for (std::size_t n = std::min<std::size_t>(size, 4 + 4 + 256 + 1);; n = size) {
                key_bytes_.resize(n);
                ddsi_serdata_to_ser(data, 0, n, key_bytes_.data());
                if (read_cdr_key(key_bytes_.data(), n, key)) {
                    verdict = filter_.accepts(key);
                    break;
                }
                if (n == size) break;  // not a plain-CDR key: never accepted
            }
            verdicts_.emplace(ih, verdict);
        } catch (...) {
            // Out of memory: not remembered, asked again next time.
        }
        return verdict;
    }

    // Takes every cached sample of instance `ih` without deserialising; returns how many were valid.
    std::uint64_t drop_instance(dds_instance_handle_t ih) noexcept {
        std::lock_guard<std::mutex> lock(sample_mutex_);
        std::uint64_t dropped = 0;
        for (;;) {
            SerdataRef ref;
            dds_sample_info_t si;
            if (dds_takecdr_instance(handle(reader_), &ref.data, 1, &si, ih, DDS_ANY_STATE) <= 0) return dropped;
            if (si.valid_data) ++dropped;
        }
    }

    // Cyclone has no "read everything": reads references to up to `limit` cached samples (valid
    // or not, without removing them) into arrays that grow until a read comes back short.
    // Returns how many were read; the caller drops each reference. Throws std::bad_alloc only
    // while it holds no reference.
    std::size_t read_serialized(std::vector<ddsi_serdata*>& data, std::vector<dds_sample_info_t>& infos,
                                std::size_t limit) {
        std::size_t size = std::min<std::size_t>(limit, 64);
        for (;;) {
            data.resize(size);
            infos.resize(size);
            const dds_return_t got = dds_readcdr(handle(reader_), data.data(), static_cast<std::uint32_t>(size),
                                                 infos.data(), DDS_ANY_STATE);
            if (got <= 0) return 0;
            if (static_cast<std::size_t>(got) < size || size == limit) return static_cast<std::size_t>(got);
            for (dds_return_t i = 0; i < got; ++i) ddsi_serdata_unref(data[static_cast<std::size_t>(i)]);
            size = std::min(limit, 2 * size);
        }
    }

    const TypeSupport& type_;
    std::mutex sample_mutex_;
    Sample sample_;
    std::uint64_t malformed_ = 0;  // guarded by sample_mutex_
    EndpointState& state_;
    const KeyFilter filter_;
    std::mutex keys_mutex_;
    std::unordered_map<dds_instance_handle_t, bool> verdicts_;  // guarded by keys_mutex_
    std::vector<unsigned char> key_bytes_;                      // guarded by keys_mutex_
    // Destroyed in reverse: the read condition, then the reader, then its subscriber.
    Entity subscriber_;
    Entity reader_;
    Entity any_sample_;
};

}  // namespace

std::unique_ptr<ReaderBackend> make_reader(dds_entity_t participant, dds_entity_t topic, const EndpointSpec& spec,
                                           EndpointState& state) {
    return std::make_unique<Reader>(participant, topic, spec, state);
}

}  // namespace i2a::mw::cyclonedds
