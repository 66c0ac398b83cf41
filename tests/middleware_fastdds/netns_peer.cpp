// A process of the loopback-only scenario test: `send` publishes one instruction the moment its
// writer exists (as a planner does) and waits until a reader acknowledged it; `receive` waits
// for it and checks every field. Both take everything from the scenario YAML.
// Exit codes: 0 done, 1 usage or configuration error, 2 nothing matched or arrived, 3 wrong fields.
#include <iostream>
#include <string>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;
using i2a::msg::Instruction;

bool same(const Instruction& a, const Instruction& b) {
    return a.agent_id == b.agent_id && a.instruction_id == b.instruction_id && a.text == b.text &&
           a.embedding == b.embedding && a.issued_step == b.issued_step && a.planner == b.planner &&
           a.stamp_ns == b.stamp_ns;
}

int send(i2a::mw::Participant& p, const i2a::mw::QosProfile& qos, const std::string& topic) {
    auto writer = p.create_writer<Instruction>(qos, topic);
    Instruction sample = i2a::test::full_instruction(9);
    if (!writer.write(sample)) return 2;
    if (!writer.wait_for_matched(1, 30s) || !writer.wait_for_acknowledgments(30s)) return 2;
    return 0;
}

int receive(i2a::mw::Participant& p, const i2a::mw::QosProfile& qos, const std::string& topic) {
    auto reader = p.create_reader<Instruction>(qos, topic);
    Instruction got;
    if (!reader.wait_for_data(30s) || !reader.take_one(got)) return 2;
    if (!same(got, i2a::test::full_instruction(9))) return 3;
    std::cout << "received instruction " << got.instruction_id << " for " << got.agent_id << std::endl;
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: fastdds_netns_peer send|receive SCENARIO.yaml TOPIC" << std::endl;
        return 1;
    }
    try {
        const i2a::mw::MiddlewareConfig config = i2a::mw::load_middleware_config(argv[2]);
        i2a::mw::Participant participant(config.transport);
        const auto& qos = config.qos.for_topic(i2a::mw::MessageKind::Instruction);
        const std::string role = argv[1];
        return role == "send" ? send(participant, qos, argv[3]) : receive(participant, qos, argv[3]);
    } catch (const i2a::Error& e) {
        std::cerr << e.what() << std::endl;
        return 1;
    }
}
