#include "cyclone_link.hpp"

#include <dds/dds.h>

#include <cstdio>
#include <memory>

#include "fleet_types/action.h"
#include "fleet_types/instruction.h"
#include "fleet_types/observation.h"
#include "fleet_types/stop_event.h"

namespace fleet {

namespace {

constexpr int batch = 32;

std::int32_t check(std::int32_t rc, const std::string& what) {
    if (rc < 0) throw DdsError("cyclonedds: " + what + ": " + dds_strretcode(rc));
    return rc;
}

struct QosDeleter {
    void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

enum class History { KeepLast1, KeepAll };

// Every policy i2a sets, set here too: the two vendors' defaults differ, so nothing is left to them.
Qos endpoint_qos(bool transient_local, History history) {
    Qos q(dds_create_qos());
    dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(q.get(), transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    dds_qset_history(q.get(), history == History::KeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_resource_limits(q.get(), DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    dds_qset_deadline(q.get(), DDS_INFINITY);
    dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
    return q;
}

Qos group_qos(const std::string& partition) {
    Qos q(dds_create_qos());
    if (!partition.empty()) dds_qset_partition1(q.get(), partition.c_str());
    return q;
}

template <class Sample, class Visit>
std::size_t take_all(dds_entity_t reader, Visit&& visit) {
    std::size_t count = 0;
    for (;;) {
        void* samples[batch] = {};
        dds_sample_info_t infos[batch];
        const std::int32_t n = check(dds_take(reader, samples, infos, batch, batch), "take");
        for (std::int32_t i = 0; i < n; ++i) {
            if (!infos[i].valid_data) continue;  // a writer went away: its instance was disposed
            visit(*static_cast<const Sample*>(samples[i]));
            ++count;
        }
        if (n > 0) dds_return_loan(reader, samples, n);
        if (n < batch) return count;
    }
}

const char* cause_name(i2a_StopCause c) noexcept {
    switch (c) {
        case i2a_STOP_CAUSE_HEAD:
            return "head";
        case i2a_STOP_CAUSE_TIMER:
            return "timer";
        case i2a_STOP_CAUSE_STUCK:
            return "stuck";
    }
    return "?";
}

}  // namespace

CycloneLink::CycloneLink(const LinkOptions& o) {
    participant_ = check(dds_create_participant(o.domain, nullptr, nullptr),
                         "cannot create a participant on domain " + std::to_string(o.domain));
    try {
        const Qos pub_qos = group_qos(o.partition);
        const dds_entity_t publisher = check(dds_create_publisher(participant_, pub_qos.get(), nullptr), "publisher");
        const dds_entity_t subscriber =
            check(dds_create_subscriber(participant_, pub_qos.get(), nullptr), "subscriber");
        const dds_entity_t observations =
            check(dds_create_topic(participant_, &i2a_Observation_desc, "i2a/observation", nullptr, nullptr),
                  "topic i2a/observation");
        const dds_entity_t actions =
            check(dds_create_topic(participant_, &i2a_Action_desc, "i2a/action", nullptr, nullptr), "topic i2a/action");
        const Qos keep_last = endpoint_qos(false, History::KeepLast1);
        Qos writer_qos(dds_create_qos());
        dds_copy_qos(writer_qos.get(), keep_last.get());
        dds_qset_lifespan(writer_qos.get(), DDS_INFINITY);
        dds_qset_writer_data_lifecycle(writer_qos.get(), true);
        observation_writer_ =
            check(dds_create_writer(publisher, observations, writer_qos.get(), nullptr), "writer of i2a/observation");
        action_reader_ =
            check(dds_create_reader(subscriber, actions, keep_last.get(), nullptr), "reader of i2a/action");
        waitset_ = check(dds_create_waitset(participant_), "waitset");
        auto attach = [&](dds_entity_t reader) {
            const dds_entity_t rc = check(dds_create_readcondition(reader, DDS_ANY_STATE), "read condition");
            check(dds_waitset_attach(waitset_, rc, rc), "waitset attach");
        };
        attach(action_reader_);
        if (o.watch) {
            const dds_entity_t instructions =
                check(dds_create_topic(participant_, &i2a_Instruction_desc, "i2a/instruction", nullptr, nullptr),
                      "topic i2a/instruction");
            const dds_entity_t stops =
                check(dds_create_topic(participant_, &i2a_StopEvent_desc, "i2a/stop_event", nullptr, nullptr),
                      "topic i2a/stop_event");
            const Qos tl = endpoint_qos(true, History::KeepLast1);
            const Qos all = endpoint_qos(false, History::KeepAll);
            instruction_reader_ =
                check(dds_create_reader(subscriber, instructions, tl.get(), nullptr), "reader of i2a/instruction");
            stop_reader_ = check(dds_create_reader(subscriber, stops, all.get(), nullptr), "reader of i2a/stop_event");
            attach(instruction_reader_);
            attach(stop_reader_);
        }
    } catch (...) {
        dds_delete(participant_);
        throw;
    }
}

// Deleting the participant deletes every entity made from it.
CycloneLink::~CycloneLink() { dds_delete(participant_); }

CycloneLink::Matches CycloneLink::wait_for_controllers(int count, std::chrono::milliseconds timeout) {
    const dds_entity_t ws = check(dds_create_waitset(participant_), "waitset");
    check(dds_set_status_mask(observation_writer_, DDS_PUBLICATION_MATCHED_STATUS), "status mask");
    check(dds_set_status_mask(action_reader_, DDS_SUBSCRIPTION_MATCHED_STATUS), "status mask");
    check(dds_waitset_attach(ws, observation_writer_, 0), "waitset attach");
    check(dds_waitset_attach(ws, action_reader_, 1), "waitset attach");
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    Matches m;
    for (;;) {
        dds_publication_matched_status_t pub{};
        dds_subscription_matched_status_t sub{};
        check(dds_get_publication_matched_status(observation_writer_, &pub), "matched status");
        check(dds_get_subscription_matched_status(action_reader_, &sub), "matched status");
        m.observation_readers = static_cast<int>(pub.current_count);
        m.action_writers = static_cast<int>(sub.current_count);
        const auto left = deadline - std::chrono::steady_clock::now();
        if ((m.observation_readers >= count && m.action_writers >= count) || left <= left.zero()) break;
        check(dds_waitset_wait(ws, nullptr, 0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count()),
              "waitset wait");
    }
    dds_delete(ws);
    return m;
}

void CycloneLink::publish(const ObservationOut& o) {
    // The C sample points at the simulator's buffers; _release = false: Cyclone never frees them.
    i2a_Observation s{};
    s.agent_id = const_cast<char*>(o.agent_id->c_str());
    s.episode = o.episode;
    s.step = o.step;
    s.stamp_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    s.features = {static_cast<std::uint32_t>(o.features->size()), static_cast<std::uint32_t>(o.features->size()),
                  o.features->data(), false};
    s.image_encoding = i2a_IMAGE_ENCODING_GRAY8;
    s.image_width = o.width;
    s.image_height = o.height;
    s.image_data = {static_cast<std::uint32_t>(o.map->size()), static_cast<std::uint32_t>(o.map->size()), o.map->data(),
                    false};
    s.reward = o.reward;
    s.done = o.done;
    s.text_state = const_cast<char*>(o.text->c_str());
    check(dds_write(observation_writer_, &s), "write to i2a/observation");
}

std::size_t CycloneLink::take_actions(const std::function<void(const ActionIn&)>& on_action) {
    ActionIn in;
    return take_all<i2a_Action>(action_reader_, [&](const i2a_Action& a) {
        in.agent_id = a.agent_id ? a.agent_id : "";
        in.episode = a.episode;
        in.step = a.step;
        in.has_discrete = a.has_discrete;
        in.discrete = a.discrete;
        on_action(in);
    });
}

std::pair<std::size_t, std::size_t> CycloneLink::take_watched(const std::function<void(const std::string&)>& on_line) {
    if (instruction_reader_ == 0) return {0, 0};
    char line[512];
    const std::size_t instructions = take_all<i2a_Instruction>(instruction_reader_, [&](const i2a_Instruction& i) {
        std::snprintf(line, sizeof line, "instruction for '%s': #%llu \"%s\" from %s, issued at step %llu", i.agent_id,
                      static_cast<unsigned long long>(i.instruction_id), i.text, i.planner,
                      static_cast<unsigned long long>(i.issued_step));
        on_line(line);
    });
    const std::size_t stops = take_all<i2a_StopEvent>(stop_reader_, [&](const i2a_StopEvent& e) {
        std::snprintf(line, sizeof line,
                      "stop event from '%s': instruction #%llu done at step %llu, cause %s, p_stop %.2f", e.agent_id,
                      static_cast<unsigned long long>(e.instruction_id), static_cast<unsigned long long>(e.step),
                      cause_name(e.cause), static_cast<double>(e.p_stop));
        on_line(line);
    });
    return {instructions, stops};
}

void CycloneLink::wait(std::chrono::nanoseconds timeout) {
    if (timeout.count() <= 0) return;
    check(dds_waitset_wait(waitset_, nullptr, 0, timeout.count()), "waitset wait");
}

}  // namespace fleet
