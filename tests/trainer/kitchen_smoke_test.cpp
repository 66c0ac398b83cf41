// A short training run on the kitchen (random mid-episode starts, the kitchen's judge, instructed collection):
// every loss term falls, and the collection gave instructions.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "i2a/kitchen/training.hpp"
#include "i2a/trainer/train_command.hpp"
#include "smoke_support.hpp"
#include "test_support.hpp"

namespace i2a::trainer {
namespace {

TEST(TrainerKitchenSmoke, EveryLossTermFallsOnTheKitchen) {
    const std::string dir = test::temp_path("kitchen_smoke");
    std::filesystem::remove_all(dir);
    kitchen::KitchenTraining kt = kitchen::make_kitchen_training();
    TrainCommandOptions o = test::small_run(dir);
    o.prefill_episodes = 8;
    o.episodes_per_round = 2;
    o.rounds = 5;
    o.updates_per_round = 32;
    o.collect.max_steps = 100;
    o.collect.instructed_share = 0.5;
    o.eval.instructions = 24;
    o.curves_png = false;
    std::ostringstream log;
    const TrainReport r = train(o, kt.inputs(), log);
    std::printf("%s", log.str().c_str());
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.history.rows.size(), 160u);
    EXPECT_NE(log.str().find(" instructions given"), std::string::npos);
    test::expect_every_term_falls(r.history, 25);
    ASSERT_TRUE(r.eval.has_value());
    EXPECT_EQ(r.eval->trials, 24u);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace i2a::trainer
