// A small command-line front end for end-to-end checks of the planner gateway's entry points:
//   probe doctor [scenario.yaml --agent ID | --base-url URL --model NAME] [--api-key-env VAR] [--json]
//   probe planner scenario.yaml --agent ID        (Ctrl-C stops it)
//   probe overhead [--frames K] [--size WxH] [--calls N]
//     advance calls of the openai planner against a loopback server that answers at once:
//     what the planner itself costs per call (request building, JPEG, HTTP, parsing).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <vector>

#include "chat_server.hpp"
#include "i2a/planner_gateway/commands.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"

namespace {

std::atomic<bool> stop_requested{false};

int overhead(int frames, int width, int height, int calls) {
    using namespace i2a::planner;
    testing::ChatServer server;
    testing::Reply reply;
    reply.content = R"({"emit": false, "instruction": "Walk to the onions", "reasoning": "", "plan": "onions"})";
    server.set_default(reply);
    PlannerConfig cfg;
    cfg.agent_id = "a";
    cfg.kind = PlannerKind::OpenAi;
    cfg.openai.base_url = server.base_url();
    cfg.openai.model = "m";
    cfg.openai.frames = frames;
    OpenAiPlanner planner(cfg);
    std::vector<double> ms;
    for (int i = 0; i < calls; ++i) {
        auto obs = std::make_shared<i2a::msg::Observation>();
        obs->agent_id = "a";
        obs->step = static_cast<std::uint64_t>(i + 1);
        obs->image_encoding = i2a::msg::ImageEncoding::Rgb8;
        obs->image_width = static_cast<std::uint32_t>(width);
        obs->image_height = static_cast<std::uint32_t>(height);
        obs->image_data.resize(static_cast<std::size_t>(width) * height * 3);
        for (std::size_t j = 0; j < obs->image_data.size(); ++j) obs->image_data[j] = static_cast<std::uint8_t>((j * 31 + i) % 251);
        PlannerContext c;
        c.agent_id = "a";
        c.step = obs->step;
        c.observation = obs;
        const auto t0 = std::chrono::steady_clock::now();
        (void)planner.advance(c);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const auto body = server.requests().back().body.size();
    std::sort(ms.begin(), ms.end());
    double sum = 0;
    for (double v : ms) sum += v;
    std::cout << "advance over loopback, " << frames << " frames of " << width << "x" << height << ", " << calls
              << " calls: mean " << sum / ms.size() << " ms, median " << ms[ms.size() / 2] << " ms, p95 "
              << ms[std::min(ms.size() - 1, ms.size() * 95 / 100)] << " ms; request body " << body << " bytes; failures "
              << planner.metrics().total_failures() << "\n";
    return planner.metrics().total_failures() == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"planner gateway probe"};
    app.require_subcommand(1);
    i2a::planner::DoctorOptions d;
    int timeout_ms = 0;
    auto* doctor = app.add_subcommand("doctor", "check an OpenAI-compatible endpoint");
    doctor->add_option("scenario", d.scenario_path);
    doctor->add_option("--agent", d.agent_id);
    doctor->add_option("--base-url", d.base_url);
    doctor->add_option("--model", d.model);
    doctor->add_option("--api-key-env", d.api_key_env);
    doctor->add_option("--timeout-ms", timeout_ms);
    doctor->add_flag("--json", d.json);
    std::string scenario, agent;
    auto* planner = app.add_subcommand("planner", "run one agent's planner gateway");
    planner->add_option("scenario", scenario)->required();
    planner->add_option("--agent", agent)->required();
    int frames = 4, calls = 200;
    std::string size = "320x240";
    auto* cost = app.add_subcommand("overhead", "measure the openai planner's own cost per advance");
    cost->add_option("--frames", frames);
    cost->add_option("--size", size);
    cost->add_option("--calls", calls);
    CLI11_PARSE(app, argc, argv);
    if (*doctor) {
        d.timeout = std::chrono::milliseconds(timeout_ms);
        return i2a::planner::run_doctor_planner(d, std::cout, std::cerr);
    }
    if (*planner) {
        std::signal(SIGINT, [](int) { stop_requested = true; });
        std::signal(SIGTERM, [](int) { stop_requested = true; });
        return i2a::planner::run_planner_command(scenario, agent, stop_requested, std::cerr);
    }
    const auto x = size.find('x');
    return overhead(frames, std::stoi(size.substr(0, x)), std::stoi(size.substr(x + 1)), calls);
}
