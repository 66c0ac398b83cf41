#include "lockstep.hpp"

#include <chrono>
#include <cstdio>
#include <optional>
#include <unordered_map>

namespace fleet {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint64_t refusals_printed = 20;

struct Round {
    std::uint64_t episode = 0;
    std::uint64_t step = 0;
    std::vector<std::optional<std::int32_t>> moves;  ///< per robot; empty = not answered yet
    std::size_t answered = 0;
};

std::string at(std::uint64_t episode, std::uint64_t step) {
    return "episode " + std::to_string(episode) + " step " + std::to_string(step);
}

}  // namespace

Summary run_lockstep(const Options& options, FleetWorld& world, CycloneLink& link,
                     const std::function<void(const std::string&)>& log, const std::function<bool()>& stop_requested) {
    Summary s;
    const std::size_t n = world.size();
    std::unordered_map<std::string, std::size_t> index;
    for (std::size_t k = 0; k < n; ++k) index.emplace(world.id(k), k);

    std::vector<float> features;
    std::vector<std::uint8_t> map;
    std::string text;
    Round round;
    round.moves.resize(n);
    std::vector<std::int32_t> joint(n);
    int silent = 0;
    Clock::time_point first, last;

    auto refuse = [&](const ActionIn& a, const std::string& why) {
        if (++s.refused <= refusals_printed)
            log("refused action from '" + a.agent_id + "' for " + at(a.episode, a.step) + ": " + why);
        if (s.refused == refusals_printed + 1) log("further refused actions are counted, not printed");
    };
    auto on_action = [&](const ActionIn& a) {
        const auto it = index.find(a.agent_id);
        if (it == index.end()) return refuse(a, "no such robot");
        if (a.episode != round.episode || a.step != round.step)
            return refuse(a, "the simulator is at " + at(round.episode, round.step));
        if (round.moves[it->second]) return refuse(a, "a second action for this step");
        if (!a.has_discrete) return refuse(a, "no discrete action");
        if (a.discrete < 0 || a.discrete >= move_count)
            return refuse(a, "discrete " + std::to_string(a.discrete) + " is not a move (0..4)");
        round.moves[it->second] = a.discrete;
        ++round.answered;
    };
    auto on_watched = [&]() {
        const auto [i, e] = link.take_watched(log);
        s.instructions += i;
        s.stop_events += e;
    };

    for (std::uint64_t episode = 0; episode < options.episodes && !s.gave_up && !s.interrupted; ++episode) {
        world.reset(episode);
        for (std::uint64_t step = 0;; ++step) {
            const bool terminal = world.done();
            round.episode = episode;
            round.step = step;
            round.answered = 0;
            for (auto& m : round.moves) m.reset();
            const auto published = Clock::now();
            for (std::size_t k = 0; k < n; ++k) {
                world.observe(k, features, map, text);
                link.publish({&world.id(k), episode, step, &features, &map, floor_width, floor_height,
                              step == 0 ? 0.0f : world.robot(k).reward, terminal, &text});
            }
            if (s.steps == 0) first = published;
            last = published;

            // Every robot's action for this step, or the deadline. Actions that arrive late for the
            // previous step are taken here and refused.
            const auto deadline = published + options.deadline;
            for (;;) {
                link.take_actions(on_action);
                on_watched();
                const auto now = Clock::now();
                if (round.answered == n || now >= deadline) break;
                link.wait(deadline - now);
            }
            ++s.steps;
            s.missed += n - round.answered;
            silent = round.answered == 0 ? silent + 1 : 0;
            if (silent >= options.give_up) {
                log("no action from any robot for " + std::to_string(silent) + " steps in a row: ending the run");
                s.gave_up = true;
                break;
            }
            if (terminal) break;
            for (std::size_t k = 0; k < n; ++k) joint[k] = round.moves[k].value_or(Stay);
            world.step(joint);
            ++s.moves;
            if (stop_requested()) {
                s.interrupted = true;
                break;
            }
        }
        ++s.episodes;
        s.solved += world.solved() ? 1 : 0;
        s.docked += world.docked_count();
        s.robot_episodes += n;
        s.score += world.score();
        s.episode_steps.push_back(world.moves() + 1);
        char line[200];
        std::snprintf(line, sizeof line, "episode %llu: %llu moves, %s, docked %zu/%zu, score %.2f",
                      static_cast<unsigned long long>(episode), static_cast<unsigned long long>(world.moves()),
                      world.solved() ? "solved" : "not solved", world.docked_count(), n, world.score());
        log(line);
    }
    on_watched();  // what came with the last step's actions
    const double seconds = std::chrono::duration<double>(last - first).count();
    s.steps_per_s = s.steps > 1 && seconds > 0 ? static_cast<double>(s.steps - 1) / seconds : 0.0;
    return s;
}

std::string format_summary(const Summary& s, std::size_t robots, bool json) {
    char buf[1024];
    const auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    if (!json) {
        std::snprintf(buf, sizeof buf,
                      "fleet_sim: %llu episodes (%llu solved), %llu steps, %.1f steps/s, missed %llu, refused %llu, "
                      "docked %llu/%llu, score %.2f%s",
                      u(s.episodes), u(s.solved), u(s.steps), s.steps_per_s, u(s.missed), u(s.refused), u(s.docked),
                      u(s.robot_episodes), s.score,
                      s.gave_up       ? " (gave up: no controller)"
                      : s.interrupted ? " (interrupted)"
                                      : "");
        return buf;
    }
    std::snprintf(buf, sizeof buf,
                  "{\"robots\":%zu,\"episodes\":%llu,\"solved\":%llu,\"steps\":%llu,\"moves\":%llu,"
                  "\"steps_per_s\":%.3f,\"missed\":%llu,\"refused\":%llu,\"docked\":%llu,\"robot_episodes\":%llu,"
                  "\"score\":%.4f,\"instructions\":%llu,\"stop_events\":%llu,\"gave_up\":%s,\"interrupted\":%s,"
                  "\"episode_steps\":[",
                  robots, u(s.episodes), u(s.solved), u(s.steps), u(s.moves), s.steps_per_s, u(s.missed), u(s.refused),
                  u(s.docked), u(s.robot_episodes), s.score, u(s.instructions), u(s.stop_events),
                  s.gave_up ? "true" : "false", s.interrupted ? "true" : "false");
    std::string out = buf;
    for (std::size_t i = 0; i < s.episode_steps.size(); ++i) out += (i ? "," : "") + std::to_string(s.episode_steps[i]);
    return out + "]}";
}

}  // namespace fleet
