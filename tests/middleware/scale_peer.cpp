// A participant for the scale test: publishes its AgentStatus every 100 ms until killed or timed out.
#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <thread>

#include "i2a/middleware/participant.hpp"

int main(int argc, char** argv) {
    CLI::App app{"i2a scale-test peer"};
    std::string config;
    std::string vendor;
    std::string id;
    double seconds = 60;
    app.add_option("--config", config)->required();
    app.add_option("--vendor", vendor)->required();
    app.add_option("--id", id)->required();
    app.add_option("--seconds", seconds);
    CLI11_PARSE(app, argc, argv);
    try {
        i2a::mw::MiddlewareConfig cfg = i2a::mw::load_middleware_config(config);
        cfg.transport.vendor = vendor;
        i2a::mw::Participant p(cfg.transport);
        auto writer = p.create_writer<i2a::msg::AgentStatus>(cfg.qos.for_topic(i2a::mw::MessageKind::Status));
        i2a::msg::AgentStatus status;
        status.agent_id = id;
        status.state = i2a::msg::AgentState::Running;
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < end) {
            ++status.step;
            if (!writer.write(status)) std::cerr << "scale_peer " << id << ": write failed\n";
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "scale_peer " << id << ": " << e.what() << "\n";
        return 1;
    }
}
