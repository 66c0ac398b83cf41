// The smallest i2a node: reads every agent's observations and answers each with an action.
// A stand-in for a controller, showing the middleware API the README describes.
//   reflex_controller [scenario.yaml]      (default: Cyclone DDS, domain 0)
#include <chrono>
#include <csignal>
#include <iostream>

#include "i2a/middleware/participant.hpp"

namespace {

volatile std::sig_atomic_t stop = 0;

}  // namespace

int main(int argc, char** argv) {
    std::signal(SIGINT, [](int) { stop = 1; });
    try {
        const i2a::mw::MiddlewareConfig cfg =
            argc > 1 ? i2a::mw::load_middleware_config(argv[1]) : i2a::mw::MiddlewareConfig{};
        i2a::mw::Participant participant(cfg.transport);
        auto actions = participant.create_writer<i2a::msg::Action>(cfg.qos.for_topic(i2a::mw::MessageKind::Action));
        auto frames =
            participant.create_reader<i2a::msg::Observation>(cfg.qos.for_topic(i2a::mw::MessageKind::Observation));
        std::cerr << "reflex_controller: " << participant.vendor() << ", domain " << participant.domain_id() << "\n";

        i2a::msg::Observation obs;  // take_one reuses its buffers
        i2a::msg::Action action;
        while (!stop) {
            if (!frames.wait_for_data(std::chrono::milliseconds(200))) continue;
            while (frames.take_one(obs)) {
                action.agent_id = obs.agent_id;
                action.step = obs.step;
                action.has_discrete = true;
                action.discrete = obs.features.empty() || obs.features[0] >= 0 ? 1 : 0;  // a reflex, not a policy
                if (const auto r = actions.write(action); !r) std::cerr << "write: " << r.message() << "\n";
            }
        }
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "reflex_controller: " << e.what() << "\n";
        return 1;
    }
}
