// Runs the coop_switches puzzle in lock-step (environment, planner engines and controllers in one
// process) and prints Markdown tables:
//   1. for N = 2..32 and each chat mode, one run: the seed, steps to open the door, steps to
//      solve, chat messages sent and instructions issued;
//   2. for N = 2, 4, 8, 16, 32 and each chat mode, ten seeds: how many were solved, and the median
//      and worst steps to open and to solve, and the median of chat messages.
// Chat "off" (no messages: every planner computes the assignment itself) is the reference.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

#include "i2a/coop_switches/lockstep.hpp"

namespace {

using Mode = i2a::planner::ChatConfig::Mode;
constexpr Mode modes[] = {Mode::Decentralised, Mode::Centralised, Mode::Off};

i2a::coop::LockstepResult run(std::size_t agents, Mode mode, std::uint64_t seed) {
    i2a::coop::LockstepConfig c;
    c.environment.agents = agents;
    c.environment.seed = seed;
    c.chat.mode = mode;
    return i2a::coop::run_lockstep(c);
}

long long median(std::vector<long long> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? -1 : v[v.size() / 2];
}

}  // namespace

int main() {
    try {
        std::printf("| N | chat | seed | horizon | steps to open | steps to solve | chat messages | instructions |\n");
        std::printf("|---:|---|---:|---:|---:|---:|---:|---:|\n");
        for (std::size_t n = i2a::coop::min_agents; n <= i2a::coop::max_agents; ++n) {
            for (const Mode mode : modes) {
                const std::uint64_t seed = 1000 + n;
                const auto r = run(n, mode, seed);
                std::printf("| %zu | %s | %llu | %llu | %lld | %lld | %llu | %llu |\n", n,
                            i2a::planner::to_string(mode), static_cast<unsigned long long>(seed),
                            static_cast<unsigned long long>(i2a::coop::default_horizon(n)),
                            static_cast<long long>(r.steps_to_open), static_cast<long long>(r.steps_to_solve),
                            static_cast<unsigned long long>(r.chat_sent),
                            static_cast<unsigned long long>(r.instructions));
                std::fflush(stdout);
            }
        }
        constexpr std::uint64_t seeds = 10;
        std::printf(
            "\n| N | chat | seeds | solved | steps to open: median / worst | steps to solve: median / worst |"
            " chat messages: median |\n");
        std::printf("|---:|---|---|---:|---:|---:|---:|\n");
        for (const std::size_t n : {2u, 4u, 8u, 16u, 32u}) {
            for (const Mode mode : modes) {
                std::vector<long long> open, solve, chat;
                for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
                    const auto r = run(n, mode, seed);
                    if (!r.solved) continue;
                    open.push_back(r.steps_to_open);
                    solve.push_back(r.steps_to_solve);
                    chat.push_back(static_cast<long long>(r.chat_sent));
                }
                const auto worst = [](const std::vector<long long>& v) {
                    return v.empty() ? -1 : *std::max_element(v.begin(), v.end());
                };
                std::printf("| %zu | %s | 1-%llu | %zu/%llu | %lld / %lld | %lld / %lld | %lld |\n", n,
                            i2a::planner::to_string(mode), static_cast<unsigned long long>(seeds), solve.size(),
                            static_cast<unsigned long long>(seeds), median(open), worst(open), median(solve),
                            worst(solve), median(chat));
                std::fflush(stdout);
            }
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "coop_switches_figures: %s\n", e.what());
        return 1;
    }
}
