#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

#include "convert.hpp"
#include "endpoints.hpp"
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

class Reader final : public ReaderBackend {
public:
    Reader(dds_entity_t participant, dds_entity_t topic, const EndpointSpec& spec, EndpointState& state)
        : type_(type_support(spec.kind)), sample_(make_sample(type_)) {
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
        for (;;) {
            dds_sample_info_t si;
            if (type_.lend_in != nullptr) {
                // Deserialise the large sequence straight into the caller's buffer (no copy after the take).
                ddsi_serdata* data = nullptr;
                if (dds_takecdr(handle(reader_), &data, 1, &si, DDS_ANY_STATE) <= 0) return false;
                bool ok = false;
                if (si.valid_data) {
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
                }
                ddsi_serdata_unref(data);
                if (!si.valid_data) continue;  // a dispose or unregister notice: consumed, skipped
                if (!ok) return false;         // out of memory or undecodable: the sample is lost, the reader goes on
            } else {
                void* buffers[1] = {sample_.get()};
                if (dds_take(handle(reader_), buffers, &si, 1, 1) <= 0) return false;
                if (!si.valid_data) continue;  // a dispose or unregister notice: consumed, skipped
                try {
                    type_.copy_out(sample_.get(), out);
                } catch (...) {
                    return false;  // out of memory: the sample is lost, the reader goes on
                }
            }
            if (info != nullptr) {
                info->source_timestamp_ns = si.source_timestamp;
                info->reception_timestamp_ns = 0;  // Cyclone 0.10 does not report it
            }
            return true;
        }
    }

    std::size_t read_all(void* out_vector, std::size_t max) noexcept override {
        std::size_t appended = 0;
        try {
            Sample sample = make_sample(type_);
            std::vector<ddsi_serdata*> data;
            std::vector<dds_sample_info_t> infos;
            const std::size_t got = read_serialized(data, infos, std::min<std::size_t>(max, INT32_MAX));
            bool out_of_memory = false;
            for (std::size_t i = 0; i < got; ++i) {
                if (!out_of_memory && infos[i].valid_data &&
                    ddsi_serdata_to_sample(data[i], sample.get(), nullptr, nullptr)) {
                    try {
                        type_.append(sample.get(), out_vector);
                        ++appended;
                    } catch (...) {
                        out_of_memory = true;  // what was appended stays; every reference is still dropped
                    }
                }
                ddsi_serdata_unref(data[i]);
            }
        } catch (...) {
            // out of memory before anything was read
        }
        return appended;
    }

    std::size_t available() noexcept override {
        // The read condition tells cheaply whether anything is cached at all.
        if (dds_triggered(handle(any_sample_)) <= 0) return 0;
        // Then count the valid samples (dispose/unregister notices are not returned by take or
        // read, so counting them would make waits return at once for nothing). A serialised read
        // costs a reference count per sample; a few on the stack cover the usual case.
        constexpr std::uint32_t few = 16;
        ddsi_serdata* data[few];
        dds_sample_info_t infos[few];
        const dds_return_t got = dds_readcdr(handle(reader_), data, few, infos, DDS_ANY_STATE);
        std::size_t valid = 0;
        for (dds_return_t i = 0; i < got; ++i) {
            if (infos[i].valid_data) ++valid;
            ddsi_serdata_unref(data[i]);
        }
        if (got < static_cast<dds_return_t>(few)) return valid;
        try {
            std::vector<ddsi_serdata*> all;
            std::vector<dds_sample_info_t> all_infos;
            const std::size_t n = read_serialized(all, all_infos, INT32_MAX);
            valid = 0;
            for (std::size_t i = 0; i < n; ++i) {
                if (all_infos[i].valid_data) ++valid;
                ddsi_serdata_unref(all[i]);
            }
            return valid;
        } catch (...) {
            return valid;  // out of memory: the first few still tell the truth that there is data
        }
    }

private:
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
