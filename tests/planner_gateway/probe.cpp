// Measurements of the planner gateway (`i2a doctor planner` and `i2a planner` are the user's tools):
//   probe react [--vendor NAME] [--domain D] [--rounds N]
//     a replay planner's gateway over DDS in this process: wall time from writing a stop event
//     to receiving the next instruction (what the gateway adds to instruction staleness).
//   probe overhead [--frames K] [--size WxH] [--calls N]
//     advance calls of the openai planner against a loopback server that answers at once:
//     what the planner itself costs per call (request building, JPEG, HTTP, parsing).
//   probe idle [--vendor NAME] [--domain D] [--agents N] [--seconds S]
//     the CPU time a started gateway of N agents uses while nothing happens, next to the same
//     participant with the same readers and writers and no gateway (the vendor's own threads).
#include <CLI/CLI.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <thread>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <vector>

#include "chat_server.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/planner_gateway/basic_planners.hpp"
#include "i2a/planner_gateway/gateway.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"

namespace {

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

void print_stats(const char* what, std::vector<double> ms) {
    std::sort(ms.begin(), ms.end());
    double sum = 0;
    for (double v : ms) sum += v;
    std::cout << what << ": " << ms.size() << " rounds, mean " << sum / ms.size() << " ms, median " << ms[ms.size() / 2]
              << " ms, p95 " << ms[std::min(ms.size() - 1, ms.size() * 95 / 100)] << " ms, max " << ms.back() << " ms\n";
}

int react(const std::string& vendor, int domain, int rounds) {
    using namespace i2a;
    mw::TransportConfig t;
    t.vendor = vendor;
    t.domain_id = domain;
    const mw::QosSet qos = mw::QosSet::defaults();
    mw::Participant world(t);
    auto observations = world.create_writer<msg::Observation>(qos.for_topic(mw::MessageKind::Observation));
    auto stops = world.create_writer<msg::StopEvent>(qos.for_topic(mw::MessageKind::StopEvent));
    auto instructions = world.create_reader<msg::Instruction>(qos.for_topic(mw::MessageKind::Instruction));
    mw::Participant gateway_participant(t);
    planner::GatewayConfig cfg;
    cfg.planner.agent_id = "probe";
    cfg.planner.replay.entries = {{"Go left", std::nullopt, std::nullopt, ""}, {"Go right", std::nullopt, std::nullopt, ""}};
    cfg.planner.replay.loop = true;
    cfg.agents = {"probe"};
    planner::Gateway gateway(gateway_participant, qos, cfg, std::make_unique<planner::ReplayPlanner>(cfg.planner));
    gateway.start();
    if (!instructions.wait_for_matched(1, std::chrono::seconds(20)) || !stops.wait_for_matched(1, std::chrono::seconds(20))) {
        std::cerr << "no match\n";
        return 1;
    }
    auto next = [&](std::uint64_t id) {
        for (;;) {
            while (auto i = instructions.take_one()) {
                if (i->agent_id == "probe" && i->instruction_id == id) return true;
            }
            if (!instructions.wait_for_data(std::chrono::seconds(10))) return false;
        }
    };
    msg::Observation o;
    o.agent_id = "probe";
    if (!observations.write(o) || !next(1)) return 1;
    std::vector<double> ms;
    for (int k = 1; k <= rounds; ++k) {
        o.step = static_cast<std::uint64_t>(k);
        (void)observations.write(o);
        msg::StopEvent s;
        s.agent_id = "probe";
        s.epoch = gateway.engine().epoch();
        s.instruction_id = static_cast<std::uint64_t>(k);
        s.step = o.step;
        const auto t0 = std::chrono::steady_clock::now();
        if (!stops.write(s) || !next(static_cast<std::uint64_t>(k) + 1)) return 1;
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    print_stats(("stop event -> next instruction, " + vendor).c_str(), ms);
    return 0;
}

double cpu_seconds() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// CPU milliseconds per second of wall time while `seconds` pass.
double idle_cpu_ms_per_s(double seconds) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return (cpu_seconds() - c0) * 1000.0 / wall;
}

int idle(const std::string& vendor, int domain, int agents, double seconds) {
    using namespace i2a;
    mw::TransportConfig t;
    t.vendor = vendor;
    t.domain_id = domain;
    const mw::QosSet qos = mw::QosSet::defaults();
    std::vector<std::string> ids;
    for (int i = 0; i < agents; ++i) ids.push_back("idle_" + std::to_string(i));
    planner::ChatConfig chat;
    chat.mode = planner::ChatConfig::Mode::Decentralised;
    chat.room = "idle";
    double bare = 0, served = 0;
    {
        // The reference: what the gateway creates, without its thread and planner loops.
        mw::Participant p(t);
        auto o = p.create_reader<msg::Observation>(qos.for_topic(mw::MessageKind::Observation));
        auto s = p.create_reader<msg::StopEvent>(qos.for_topic(mw::MessageKind::StopEvent));
        auto a = p.create_reader<msg::Action>(qos.for_topic(mw::MessageKind::Action));
        auto w = p.create_writer<msg::Instruction>(qos.for_topic(mw::MessageKind::Instruction));
        std::vector<mw::Reader<msg::ChatMessage>> chat_in;
        std::vector<mw::Writer<msg::ChatMessage>> chat_out;
        for (const std::string& id : ids) {
            const planner::ChatRoutes r = planner::chat_routes(chat, ids, id);
            mw::QosProfile in = qos.for_topic(mw::MessageKind::Chat);
            in.partitions = r.read_partitions;
            chat_in.push_back(p.create_reader<msg::ChatMessage>(in));
            for (const auto& [to, partition] : r.write_partitions) {
                mw::QosProfile out = qos.for_topic(mw::MessageKind::Chat);
                out.partitions = {partition};
                chat_out.push_back(p.create_writer<msg::ChatMessage>(out));
            }
        }
        // Not a wait for a peer (there is none): the participant's start-up announcements come in a
        // burst over its first second, and that burst is not idle cost.
        std::this_thread::sleep_for(std::chrono::seconds(1));
        bare = idle_cpu_ms_per_s(seconds);
    }
    {
        mw::Participant p(t);
        std::vector<planner::GatewayAgent> list;
        for (const std::string& id : ids) {
            planner::GatewayConfig cfg;
            cfg.planner.agent_id = id;
            cfg.planner.replay.entries = {{"Wait", std::nullopt, std::nullopt, ""}};
            cfg.chat = chat;
            cfg.agents = ids;
            list.push_back({cfg, std::make_unique<planner::ReplayPlanner>(cfg.planner), 0});
        }
        planner::Gateway gateway(p, qos, std::move(list));
        gateway.start();
        std::this_thread::sleep_for(std::chrono::seconds(1));  // the same start-up burst, left out likewise
        served = idle_cpu_ms_per_s(seconds);
    }
    std::cout << "idle CPU, " << vendor << ", " << agents << " agent(s), " << seconds
              << " s each: participant with the gateway's endpoints " << bare << " ms/s; with the gateway started "
              << served << " ms/s; the gateway adds " << served - bare << " ms/s\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"planner gateway probe"};
    app.require_subcommand(1);
    int frames = 4, calls = 200;
    std::string size = "320x240";
    auto* cost = app.add_subcommand("overhead", "measure the openai planner's own cost per advance");
    cost->add_option("--frames", frames);
    cost->add_option("--size", size);
    cost->add_option("--calls", calls);
    std::string vendor = "cyclonedds";
    int domain = 150, rounds = 200;
    auto* reactc = app.add_subcommand("react", "measure stop event -> instruction over DDS");
    reactc->add_option("--vendor", vendor);
    reactc->add_option("--domain", domain);
    reactc->add_option("--rounds", rounds);
    int agents = 1;
    double seconds = 5;
    auto* idlec = app.add_subcommand("idle", "measure the CPU a started, idle gateway uses");
    idlec->add_option("--vendor", vendor);
    idlec->add_option("--domain", domain);
    idlec->add_option("--agents", agents);
    idlec->add_option("--seconds", seconds);
    CLI11_PARSE(app, argc, argv);
    if (*reactc) return react(vendor, domain, rounds);
    if (*idlec) return idle(vendor, domain, agents, seconds);
    const auto x = size.find('x');
    return overhead(frames, std::stoi(size.substr(0, x)), std::stoi(size.substr(x + 1)), calls);
}
