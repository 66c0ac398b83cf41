// The transport benchmark's Fast DDS reference: the ping-pong of raw_pingpong.hpp written straight
// against the Fast DDS 2.9 DDS-layer API with fastddsgen's types, as one would without i2a — one
// participant, a writer and a reader, a WaitSet on the reader's data-available status, and one
// generated sample reused for every take.
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <memory>
#include <string>

#include <i2a_fastdds_types/observationPubSubTypes.h>

#include "i2a/core/error.hpp"
#include "raw_pingpong.hpp"

namespace i2a::bench {

namespace {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d) {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
    return {static_cast<std::int32_t>(s.count()), static_cast<std::uint32_t>((d - s).count())};
}

template <class T>
T* created(T* entity, const std::string& what) {
    if (entity == nullptr) throw Error("raw fastdds: could not create " + what);
    return entity;
}

// The protocol's QoS on top of Fast DDS's defaults: reliable, volatile, keep-last 1.
template <class Q>
Q pingpong_qos(Q q) {
    q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    return q;
}

struct ParticipantDeleter {
    void operator()(dds::DomainParticipant* p) const {
        p->delete_contained_entities();
        dds::DomainParticipantFactory::get_instance()->delete_participant(p);
    }
};

// A participant with one writer on `out_topic` and one reader on `in_topic`, both reliable,
// volatile, keep-last 1, and a WaitSet woken by the reader's data.
class Endpoints {
public:
    Endpoints(const PingPongOptions& o, const std::string& name, const std::string& out_topic,
              const std::string& in_topic) {
        dds::DomainParticipantQos pqos;
        pqos.name(name);
        participant_.reset(created(dds::DomainParticipantFactory::get_instance()->create_participant(
                                       static_cast<dds::DomainId_t>(o.domain_id), pqos),
                                   "participant"));
        dds::TypeSupport type(new ::i2a::ObservationPubSubType());
        // Without these Fast DDS announces type information, which Cyclone 0.10 rejects.
        type->auto_fill_type_information(false);
        type->auto_fill_type_object(false);
        if (type.register_type(participant_.get()) != ReturnCode::RETCODE_OK) {
            throw Error("raw fastdds: could not register i2a::Observation");
        }
        dds::Topic* out = created(participant_->create_topic(out_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT),
                                  "topic " + out_topic);
        dds::Topic* in = created(participant_->create_topic(in_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT),
                                 "topic " + in_topic);
        dds::Publisher* publisher = created(participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT), "publisher");
        dds::Subscriber* subscriber =
            created(participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT), "subscriber");

        writer_ = created(publisher->create_datawriter(out, pingpong_qos(publisher->get_default_datawriter_qos())),
                          "writer on " + out_topic);
        reader_ = created(subscriber->create_datareader(in, pingpong_qos(subscriber->get_default_datareader_qos())),
                          "reader on " + in_topic);

        reader_->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
        waitset_.attach_condition(reader_->get_statuscondition());
    }

    Endpoints(const Endpoints&) = delete;
    Endpoints& operator=(const Endpoints&) = delete;
    ~Endpoints() { waitset_.detach_condition(reader_->get_statuscondition()); }

    void write(::i2a::Observation& sample, const char* side) {
        if (!writer_->write(&sample)) throw Error(std::string("raw fastdds ") + side + ": write refused");
    }

    // Takes the next valid sample into `in` (reusing its buffers).
    bool take(::i2a::Observation& in) {
        dds::SampleInfo info;
        while (reader_->take_next_sample(&in, &info) == ReturnCode::RETCODE_OK) {
            if (info.valid_data) return true;
        }
        return false;
    }

    bool wait(std::chrono::nanoseconds timeout) {
        dds::ConditionSeq active;
        return waitset_.wait(active, to_duration(timeout)) == ReturnCode::RETCODE_OK;
    }

    void wait_for_acknowledgments(std::chrono::nanoseconds timeout) {
        (void)writer_->wait_for_acknowledgments(to_duration(timeout));
    }

private:
    // Declared first: destroyed last, after the WaitSet has let go of the reader's condition.
    std::unique_ptr<dds::DomainParticipant, ParticipantDeleter> participant_;
    dds::DataWriter* writer_ = nullptr;  // owned by participant_
    dds::DataReader* reader_ = nullptr;  // owned by participant_
    dds::WaitSet waitset_;
};

// Waits for the pong carrying `step`, dropping stale ones.
bool await_step(Endpoints& e, ::i2a::Observation& in, std::uint64_t step, std::chrono::nanoseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        while (e.take(in)) {
            if (in.step() == step) return true;
        }
        const auto left = deadline - Clock::now();
        if (left <= 0ns || !e.wait(left)) return false;
    }
}

class RawFastPinger final : public Pinger {
public:
    explicit RawFastPinger(const PingPongOptions& options)
        : options_(options), e_(options, "i2a-raw-ping", options.ping_topic, options.pong_topic) {
        out_.agent_id("ping");
        out_.image_encoding(::i2a::IMAGE_ENCODING_RGB8);
        out_.image_data(std::vector<std::uint8_t>(options.payload_bytes, 0x5a));
    }

    void handshake() override {
        // Re-send step 0 until a pong comes back, which proves both readers matched.
        const auto handshake_deadline = Clock::now() + options_.match_timeout;
        for (;;) {
            e_.write(out_, "ping");
            if (await_step(e_, in_, 0, 100ms)) break;
            if (Clock::now() > handshake_deadline) {
                throw Error("raw fastdds ping: no pong answered on '" + options_.pong_topic + "' within " +
                            std::to_string(options_.match_timeout.count()) + " ms (domain " +
                            std::to_string(options_.domain_id) + ")");
            }
        }
    }

    std::int64_t round_trip() override {
        out_.step(out_.step() + 1);
        const auto t0 = Clock::now();
        e_.write(out_, "ping");
        if (!await_step(e_, in_, out_.step(), options_.reply_timeout)) {
            throw Error("raw fastdds ping: pong " + std::to_string(out_.step()) + " did not come back within " +
                        std::to_string(options_.reply_timeout.count()) + " ms");
        }
        return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    }

    void finish() override {
        out_.done(true);
        out_.step(out_.step() + 1);
        out_.image_data().clear();
        e_.write(out_, "ping");
        e_.wait_for_acknowledgments(2s);
    }

private:
    PingPongOptions options_;
    Endpoints e_;
    ::i2a::Observation out_;
    ::i2a::Observation in_;
};

}  // namespace

std::unique_ptr<Pinger> make_raw_fastdds_pinger(const PingPongOptions& options) {
    return std::make_unique<RawFastPinger>(options);
}

std::uint64_t raw_fastdds_pong(const PingPongOptions& options) {
    Endpoints e(options, "i2a-raw-pong", options.pong_topic, options.ping_topic);
    ::i2a::Observation sample;
    std::uint64_t echoed = 0;
    while (e.wait(options.idle_timeout)) {
        while (e.take(sample)) {
            if (sample.done()) {
                e.wait_for_acknowledgments(2s);
                return echoed;
            }
            e.write(sample, "pong");
            ++echoed;
        }
    }
    return echoed;
}

}  // namespace i2a::bench
