// A process of the loopback-only scenario test, everything about the transport from the YAML.
//   send SCENARIO TOPIC FLAG: writes instruction 14 for agent_9 the moment its writer exists (as a
//     planner does), then creates the file FLAG; once a reader matched, writes instruction 15 for
//     agent_8 (live) and waits until it is acknowledged.
//   receive SCENARIO TOPIC: notes the time, creates its reader, and prints each instruction it gets
//     — "received instruction 14 for agent_9, written before the reader existed" — until 15 came.
//     A sample written before the reader existed can only come from the writer's durable history.
// Exit codes: 0 done, 1 usage or configuration error, 2 nothing matched or arrived, 3 wrong fields.
#include <chrono>
#include <fstream>
#include <iostream>
#include <string>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using i2a::msg::Instruction;

bool same(const Instruction& a, const Instruction& b) {
    return a.agent_id == b.agent_id && a.epoch == b.epoch && a.instruction_id == b.instruction_id &&
           a.text == b.text && a.embedding == b.embedding && a.issued_step == b.issued_step &&
           a.planner == b.planner && a.stamp_ns == b.stamp_ns;
}

Instruction in_force() { return i2a::test::full_instruction(9); }  // id 14, agent_9

Instruction live() {
    Instruction s = i2a::test::full_instruction(8);
    s.instruction_id = 15;
    return s;
}

int send(i2a::mw::Participant& p, const i2a::mw::QosProfile& qos, const std::string& topic, const std::string& flag) {
    auto writer = p.create_writer<Instruction>(qos, topic);
    if (!writer.write(in_force())) return 2;
    std::ofstream(flag) << "written\n";
    if (!writer.wait_for_matched(1, 30s)) return 2;
    if (!writer.write(live()) || !writer.wait_for_acknowledgments(30s)) return 2;
    return 0;
}

int receive(i2a::mw::Participant& p, const i2a::mw::QosProfile& qos, const std::string& topic) {
    const std::int64_t created = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
    auto reader = p.create_reader<Instruction>(qos, topic);
    const auto give_up = std::chrono::steady_clock::now() + 30s;
    Instruction got;
    i2a::mw::SampleInfo info;
    bool live_came = false;
    while (!live_came && std::chrono::steady_clock::now() < give_up) {
        if (!reader.wait_for_data(1s)) continue;
        while (reader.take_one(got, &info)) {
            if (!same(got, got.instruction_id == 14 ? in_force() : live())) return 3;
            std::cout << "received instruction " << got.instruction_id << " for " << got.agent_id << ", written "
                      << (info.source_timestamp_ns < created ? "before" : "after") << " the reader existed"
                      << std::endl;
            live_came = live_came || got.instruction_id == 15;
        }
    }
    return live_came ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string role = argc > 1 ? argv[1] : "";
    if (!((role == "send" && argc == 5) || (role == "receive" && argc == 4))) {
        std::cerr << "usage: fastdds_netns_peer send SCENARIO.yaml TOPIC FLAG | receive SCENARIO.yaml TOPIC"
                  << std::endl;
        return 1;
    }
    try {
        const i2a::mw::MiddlewareConfig config = i2a::mw::load_middleware_config(argv[2]);
        i2a::mw::Participant participant(config.transport);
        const auto& qos = config.qos.for_topic(i2a::mw::MessageKind::Instruction);
        return role == "send" ? send(participant, qos, argv[3], argv[4]) : receive(participant, qos, argv[3]);
    } catch (const i2a::Error& e) {
        std::cerr << e.what() << std::endl;
        return 1;
    }
}
