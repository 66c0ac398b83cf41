// What the short training runs share: the small run's options and the check that every loss term fell.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "i2a/trainer/train_command.hpp"

namespace i2a::trainer::test {

/// Tiny model, batch 8 x 16, 64 imagination starts, 16 prefill and 4 episodes per round, 30 evaluation trials.
inline TrainCommandOptions small_run(const std::string& dir) {
    TrainCommandOptions o;
    o.out_dir = dir;
    o.preset = "tiny";
    o.prefill_episodes = 16;
    o.episodes_per_round = 4;
    o.config.batch = 8;
    o.config.sequence = 16;
    o.config.imagine_starts = 64;
    o.eval.instructions = 30;
    o.log_every = 0;
    o.curves_png = true;
    return o;
}

/// The first and the last `w` updates of each term: each must have fallen, and the imagined return (the actor
/// loss is a policy gradient, its value is not a fit) must have risen.
inline void expect_every_term_falls(const LossHistory& h, std::size_t w) {
    const std::size_t n = h.rows.size();
    ASSERT_GE(n, 2 * w);
    for (const char* term : {"recon", "reward", "cont", "dyn", "rep", "bc", "stop", "value", "total"}) {
        const double first = h.mean(term, 0, w), last = h.mean(term, n - w, n);
        std::printf("%-8s first %8.4f last %8.4f\n", term, first, last);
        EXPECT_LT(last, first) << term;
    }
    const double ret0 = h.mean("return", 0, w), ret1 = h.mean("return", n - w, n);
    std::printf("%-8s first %8.4f last %8.4f\n", "return", ret0, ret1);
    EXPECT_GT(ret1, ret0);
}

}  // namespace i2a::trainer::test
