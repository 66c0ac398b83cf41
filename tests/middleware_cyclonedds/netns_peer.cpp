// One process of netns_test: a planner that publishes an instruction and waits for a chat reply
// from every controller, or a controller that waits for the instruction and replies. Everything
// about the transport comes from the scenario YAML given as the first argument.
//   cyclonedds_netns_peer <scenario.yaml> planner <controllers>
//   cyclonedds_netns_peer <scenario.yaml> controller <name>
// Exits 0 on success, 1 with a message on stderr otherwise.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <string>

#include "i2a/middleware/participant.hpp"

namespace {

using namespace std::chrono_literals;
using namespace i2a;

constexpr auto patience = 60s;

int planner(const mw::MiddlewareConfig& config, std::size_t controllers) {
    mw::Participant p(config.transport);
    auto instructions = p.create_writer<msg::Instruction>(config.qos.for_topic(mw::MessageKind::Instruction));
    auto replies = p.create_reader<msg::ChatMessage>(config.qos.for_topic(mw::MessageKind::Chat));
    msg::Instruction ins;
    ins.agent_id = "controller";
    ins.instruction_id = 7;
    ins.text = "collect wood";
    // Transient-local: controllers that join later still get it.
    if (!instructions.write(ins)) return std::fprintf(stderr, "planner: write failed\n"), 1;
    std::set<std::string> heard;
    const auto give_up = std::chrono::steady_clock::now() + patience;
    while (heard.size() < controllers && std::chrono::steady_clock::now() < give_up) {
        if (!replies.wait_for_data(1s)) continue;
        for (const auto& m : replies.take()) {
            if (m.text == "got 7") heard.insert(m.sender);
        }
    }
    if (heard.size() < controllers) {
        return std::fprintf(stderr, "planner: heard from %zu of %zu controllers\n", heard.size(), controllers), 1;
    }
    return 0;
}

int controller(const mw::MiddlewareConfig& config, const std::string& name) {
    mw::Participant p(config.transport);
    auto instructions = p.create_reader<msg::Instruction>(config.qos.for_topic(mw::MessageKind::Instruction));
    auto replies = p.create_writer<msg::ChatMessage>(config.qos.for_topic(mw::MessageKind::Chat));
    if (!instructions.wait_for_data(patience)) return std::fprintf(stderr, "%s: no instruction\n", name.c_str()), 1;
    const auto got = instructions.take_one();
    if (!got || got->instruction_id != 7 || got->text != "collect wood") {
        return std::fprintf(stderr, "%s: wrong instruction\n", name.c_str()), 1;
    }
    msg::ChatMessage reply;
    reply.sender = name;
    reply.recipient = "planner";
    reply.text = "got 7";
    // Wait for the planner's reader before writing: a volatile sample written earlier is lost.
    if (!replies.wait_for_matched(1, patience) || !replies.write(reply) ||
        !replies.wait_for_acknowledgments(patience)) {
        return std::fprintf(stderr, "%s: reply not delivered\n", name.c_str()), 1;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) return std::fprintf(stderr, "usage: %s scenario.yaml planner N | controller NAME\n", argv[0]), 2;
    try {
        const mw::MiddlewareConfig config = mw::load_middleware_config(argv[1]);
        const std::string role = argv[2];
        if (role == "planner") return planner(config, std::stoul(argv[3]));
        if (role == "controller") return controller(config, argv[3]);
        return std::fprintf(stderr, "unknown role %s\n", role.c_str()), 2;
    } catch (const std::exception& e) {
        return std::fprintf(stderr, "%s\n", e.what()), 1;
    }
}
