// The two sides of the fleet tests: fleet_sim as its own process (its output in a file the test
// reads as it grows), and i2a agents — an i2a participant of a chosen vendor with the fleet's
// scripted controllers — answering its observations the way the agent runtime does.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "i2a/dds_app/fleet_controller.hpp"
#include "i2a/middleware/participant.hpp"

namespace fleet_test {

using namespace std::chrono_literals;

/// A name unique to this process and test, usable as a DDS partition and a file name.
inline std::string unique_name(const std::string& what) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "fleet_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name();
    for (char& c : name)
        if (c == '/') c = '_';
    return name + "_" + what;
}

/// fleet_sim running with `args`; killed (and reaped) on destruction if it still runs.
class SimProcess {
  public:
    explicit SimProcess(const std::vector<std::string>& args)
        : log_(std::filesystem::temp_directory_path() / (unique_name("sim") + ".log")) {
        std::string command = "exec '" + std::string(FLEET_SIM) + "'";
        for (const std::string& a : args) command += " '" + a + "'";
        command += " > '" + log_.string() + "' 2>&1";
        child_ = std::make_unique<i2a::bench::ChildProcess>(std::vector<std::string>{"/bin/sh", "-c", command});
    }
    ~SimProcess() {
        child_.reset();
        std::error_code ec;
        std::filesystem::remove(log_, ec);
    }
    SimProcess(const SimProcess&) = delete;
    SimProcess& operator=(const SimProcess&) = delete;

    std::string output() const {
        std::ifstream in(log_);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }
    /// Waits until the output contains `text` (the simulator flushes every line).
    bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout = 20s) const {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        while (std::chrono::steady_clock::now() < deadline) {
            if (output().find(text) != std::string::npos) return true;
            std::this_thread::sleep_for(5ms);
        }
        return output().find(text) != std::string::npos;
    }
    std::optional<int> exit_code(std::chrono::milliseconds timeout = 0ms) { return child_->wait(timeout); }
    /// SIGTERM, then SIGKILL after `grace`; the exit code.
    int terminate(std::chrono::milliseconds grace) { return child_->terminate(grace); }

    /// The last line of output that is a JSON object (the --json summary).
    nlohmann::json summary() const {
        std::istringstream in(output());
        std::string line, last;
        while (std::getline(in, line))
            if (!line.empty() && line.front() == '{') last = line;
        return last.empty() ? nlohmann::json() : nlohmann::json::parse(last, nullptr, false);
    }

  private:
    std::filesystem::path log_;
    std::unique_ptr<i2a::bench::ChildProcess> child_;
};

inline i2a::mw::QosProfile qos_for(i2a::mw::MessageKind kind, const std::string& partition) {
    i2a::mw::QosProfile q = i2a::mw::QosSet::defaults().for_topic(kind);
    q.partitions = {partition};
    return q;
}

/// What the agents saw of one robot.
struct RobotLog {
    i2a::msg::Observation last;  ///< the last observation
    std::uint64_t observations = 0;
    std::uint64_t stops = 0;
    std::uint64_t episodes = 0;  ///< distinct episodes seen
};

/// i2a agents for some of the fleet's robots on one participant: each observation of theirs is
/// answered with the scripted controller's action, after "dock" is put in force at the start of
/// every episode. Instructions and stop events go out too (acknowledged before the action that
/// follows them), so a simulator run with --watch sees each.
class FleetAgents {
  public:
    /// How the agents start.
    struct Start {
        bool wait_for_simulator = true;  ///< see the observation writer before announcing actions
        bool simulator_watches = false;  ///< fleet_sim runs with --watch: wait for its readers too
    };

    FleetAgents(const std::string& vendor, std::int32_t domain, const std::string& partition,
                const std::vector<std::string>& robots, Start start)
        : participant_(transport(vendor, domain)),
          observations_(
              participant_.create_reader<i2a::msg::Observation>(qos_for(i2a::mw::MessageKind::Observation, partition))),
          instructions_(
              participant_.create_writer<i2a::msg::Instruction>(qos_for(i2a::mw::MessageKind::Instruction, partition))),
          stops_(participant_.create_writer<i2a::msg::StopEvent>(qos_for(i2a::mw::MessageKind::StopEvent, partition))),
          epoch_(static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count())) {
        for (const std::string& r : robots) robots_[r];
        // The simulator starts once it sees the action writer: with wait_for_simulator its
        // observation writer (and watch readers) are matched before that writer exists.
        if (start.wait_for_simulator) {
            EXPECT_TRUE(observations_.wait_for_matched(1, 20s)) << vendor << ": no observation writer";
        }
        if (start.simulator_watches) {
            EXPECT_TRUE(instructions_.wait_for_matched(1, 20s)) << vendor << ": no instruction reader";
            EXPECT_TRUE(stops_.wait_for_matched(1, 20s)) << vendor << ": no stop-event reader";
        }
        actions_.emplace(
            participant_.create_writer<i2a::msg::Action>(qos_for(i2a::mw::MessageKind::Action, partition)));
        // The simulator starts when it sees this writer, which may be before this writer sees the
        // simulator's reader; an answer written in between would reach nobody (volatile).
        EXPECT_TRUE(actions_->wait_for_matched(1, 20s)) << vendor << ": no action reader";
    }

    /// Answers what has arrived within `timeout`; returns the observations answered.
    std::size_t pump(std::chrono::milliseconds timeout) {
        std::size_t answered = 0;
        if (!observations_.wait_for_data(timeout)) return 0;
        while (observations_.take_one(obs_)) {
            const auto it = robots_.find(obs_.agent_id);
            if (it == robots_.end()) continue;
            answer(it->first, it->second);
            ++answered;
        }
        return answered;
    }

    /// Takes the next observation of any robot without answering it.
    std::optional<i2a::msg::Observation> next_observation(std::chrono::milliseconds timeout) {
        if (!observations_.wait_for_data(timeout)) return std::nullopt;
        return observations_.take_one();
    }
    /// Answers `o` as pump() would.
    void answer(const i2a::msg::Observation& o) {
        obs_ = o;
        auto& [robot, state] = *robots_.find(o.agent_id);
        answer(robot, state);
    }
    i2a::mw::Writer<i2a::msg::Action>& actions() { return *actions_; }
    /// Mean time from an answered observation's stamp (the simulator's clock, same host) to its take.
    double mean_latency_us() const { return answered_ ? latency_ns_ / 1e3 / static_cast<double>(answered_) : 0.0; }
    const RobotLog& robot(const std::string& id) const { return robots_.at(id).log; }

  private:
    struct Robot {
        i2a::dds_app::FleetController controller;
        RobotLog log;
        bool started = false;
        std::uint64_t episode = 0;
        std::uint64_t instruction_id = 0;
    };

    static i2a::mw::TransportConfig transport(const std::string& vendor, std::int32_t domain) {
        i2a::mw::TransportConfig t;
        t.vendor = vendor;
        t.domain_id = domain;
        t.participant_name = "fleet-agents";
        return t;
    }

    void answer(const std::string& id, Robot& r) {
        latency_ns_ += static_cast<double>(
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count() -
            obs_.stamp_ns);
        ++answered_;
        if (!r.started || obs_.episode != r.episode) {
            r.started = true;
            r.episode = obs_.episode;
            ++r.log.episodes;
            r.controller.reset();
            EXPECT_EQ(r.controller.set_instruction("dock"), "");
            i2a::msg::Instruction in;
            in.agent_id = id;
            in.epoch = epoch_;
            in.instruction_id = ++r.instruction_id;
            in.text = "dock";
            in.issued_step = obs_.step;
            in.planner = "fleet-test";
            EXPECT_TRUE(static_cast<bool>(instructions_.write(in)));
            EXPECT_TRUE(instructions_.wait_for_acknowledgments(10s));
        }
        const auto d = r.controller.step(obs_);
        if (d.stopped) {
            ++r.log.stops;
            i2a::msg::StopEvent e;
            e.agent_id = id;
            e.epoch = epoch_;
            e.instruction_id = r.instruction_id;
            e.step = obs_.step;
            e.p_stop = d.p_stop;
            EXPECT_TRUE(static_cast<bool>(stops_.write(e)));
            EXPECT_TRUE(stops_.wait_for_acknowledgments(10s));
            r.controller.clear_instruction();
        }
        action_.agent_id = id;
        action_.episode = obs_.episode;
        action_.step = obs_.step;
        action_.has_discrete = d.has_discrete;
        action_.discrete = d.discrete;
        action_.instruction_id = r.instruction_id;
        action_.p_stop = d.p_stop;
        EXPECT_TRUE(static_cast<bool>(actions_->write(action_)));
        r.log.last = obs_;
        ++r.log.observations;
    }

    i2a::mw::Participant participant_;
    i2a::mw::Reader<i2a::msg::Observation> observations_;
    i2a::mw::Writer<i2a::msg::Instruction> instructions_;
    i2a::mw::Writer<i2a::msg::StopEvent> stops_;
    std::optional<i2a::mw::Writer<i2a::msg::Action>> actions_;
    std::uint64_t epoch_;
    std::map<std::string, Robot> robots_;
    i2a::msg::Observation obs_;
    i2a::msg::Action action_;
    double latency_ns_ = 0.0;
    std::uint64_t answered_ = 0;
};

}  // namespace fleet_test
