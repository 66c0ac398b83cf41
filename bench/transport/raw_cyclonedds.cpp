// The reference ping-pong written directly against the Cyclone DDS C API, with the idlc types and
// a waitset, as one would without i2a: samples are taken into buffers the application owns (which
// Cyclone reuses from one take to the next), and pong writes the taken sample back as it is.
#include <dds/dds.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "i2a/core/error.hpp"
#include "i2a_cyclonedds_idl/observation.h"
#include "raw_pingpong.hpp"

namespace i2a::bench {

namespace {

using Clock = std::chrono::steady_clock;

dds_return_t check(dds_return_t rc, const char* what) {
    if (rc < 0) throw TransportError(std::string("raw cyclonedds: ") + what + ": " + dds_strretcode(rc));
    return rc;
}

dds_duration_t to_dds(std::chrono::nanoseconds d) { return static_cast<dds_duration_t>(d.count()); }

// One participant with a writer on one topic and a waitset-attached reader on the other.
class Endpoints {
public:
    Endpoints(std::int32_t domain_id, const std::string& write_topic, const std::string& read_topic) {
        participant_ = check(dds_create_participant(static_cast<dds_domainid_t>(domain_id), nullptr, nullptr),
                             "create participant");
        dds_qos_t* qos = dds_create_qos();
        dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
        dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
        dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
        const dds_entity_t wt =
            dds_create_topic(participant_, &i2a_Observation_desc, write_topic.c_str(), nullptr, nullptr);
        const dds_entity_t rt =
            dds_create_topic(participant_, &i2a_Observation_desc, read_topic.c_str(), nullptr, nullptr);
        writer_ = dds_create_writer(participant_, check(wt, "create topic"), qos, nullptr);
        reader_ = dds_create_reader(participant_, check(rt, "create topic"), qos, nullptr);
        dds_delete_qos(qos);
        check(writer_, "create writer");
        check(reader_, "create reader");
        waitset_ = check(dds_create_waitset(participant_), "create waitset");
        const dds_entity_t condition = check(dds_create_readcondition(reader_, DDS_ANY_STATE), "create readcondition");
        check(dds_waitset_attach(waitset_, condition, 0), "attach readcondition");
    }
    ~Endpoints() {
        i2a_Observation_free(&received_, DDS_FREE_CONTENTS);
        (void)dds_delete(participant_);
    }
    Endpoints(const Endpoints&) = delete;
    Endpoints& operator=(const Endpoints&) = delete;

    void write(const i2a_Observation& sample) { check(dds_write(writer_, &sample), "write"); }

    // Waits up to `timeout` for a valid sample and takes it into `received()`.
    bool wait_and_take(std::chrono::nanoseconds timeout) {
        const auto deadline = Clock::now() + timeout;
        for (;;) {
            const dds_time_t left = to_dds(deadline - Clock::now());
            if (left <= 0 || check(dds_waitset_wait(waitset_, nullptr, 0, left), "wait") == 0) return false;
            if (take()) return true;  // otherwise only dispose/unregister notices were there
        }
    }

    const i2a_Observation& received() const { return received_; }

    void flush(std::chrono::nanoseconds timeout) { (void)dds_wait_for_acks(writer_, to_dds(timeout)); }

private:
    bool take() {
        void* buffers[1] = {&received_};
        dds_sample_info_t info;
        while (check(dds_take(reader_, buffers, &info, 1, 1), "take") > 0) {
            if (info.valid_data) return true;
        }
        return false;
    }

    dds_entity_t participant_ = 0;
    dds_entity_t writer_ = 0;
    dds_entity_t reader_ = 0;
    dds_entity_t waitset_ = 0;
    i2a_Observation received_{};
};

class RawCyclonePinger final : public Pinger {
public:
    explicit RawCyclonePinger(const PingPongOptions& options)
        : options_(options), ep_(options.domain_id, options.ping_topic, options.pong_topic),
          payload_(options.payload_bytes, 0x5a) {
        sample_.agent_id = const_cast<char*>("ping");
        sample_.text_state = const_cast<char*>("");
        sample_.image_encoding = i2a_IMAGE_ENCODING_RGB8;
        sample_.image_data._buffer = payload_.data();
        sample_.image_data._length = sample_.image_data._maximum = static_cast<std::uint32_t>(payload_.size());
        sample_.image_data._release = false;
    }

    void handshake() override {
        // Both directions are matched once one pong has come back.
        const auto give_up = Clock::now() + options_.match_timeout;
        for (bool answered = false; !answered;) {
            if (Clock::now() > give_up) throw Error("raw cyclonedds ping: no pong answered within the match timeout");
            sample_.step = 0;
            ep_.write(sample_);
            answered = ep_.wait_and_take(std::chrono::milliseconds(100)) && ep_.received().step == 0;
        }
    }

    std::int64_t round_trip() override {
        ++sample_.step;
        const auto start = Clock::now();
        ep_.write(sample_);
        for (;;) {
            if (!ep_.wait_and_take(options_.reply_timeout)) {
                throw Error("raw cyclonedds ping: no pong for step " + std::to_string(sample_.step));
            }
            if (ep_.received().step == sample_.step) break;
        }
        return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count();
    }

    void finish() override {
        sample_.done = true;
        ++sample_.step;
        ep_.write(sample_);
        ep_.flush(std::chrono::seconds(1));
    }

private:
    PingPongOptions options_;
    Endpoints ep_;
    std::vector<std::uint8_t> payload_;
    i2a_Observation sample_{};
};

}  // namespace

std::unique_ptr<Pinger> make_raw_cyclonedds_pinger(const PingPongOptions& options) {
    return std::make_unique<RawCyclonePinger>(options);
}

std::uint64_t raw_cyclonedds_pong(const PingPongOptions& options) {
    Endpoints ep(options.domain_id, options.pong_topic, options.ping_topic);
    std::uint64_t echoed = 0;
    while (ep.wait_and_take(options.idle_timeout)) {
        if (ep.received().done) break;
        ep.write(ep.received());
        ++echoed;
    }
    return echoed;
}

}  // namespace i2a::bench
