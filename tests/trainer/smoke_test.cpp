// A short training run on the grid, end to end (collect with the exported weights in the Eigen controller ->
// annotate -> train -> export -> evaluate), showing every loss term fall; and a checkpoint that resumes exactly
// where the run stopped.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "grid_env.hpp"
#include "i2a/controller/controller.hpp"
#include "i2a/trainer/train_command.hpp"
#include "smoke_support.hpp"
#include "test_support.hpp"

namespace i2a::trainer {
namespace {

using test::small_run;

TEST(TrainerSmoke, EveryLossTermFallsAndTheExportRunsInTheController) {
    const std::string dir = test::temp_path("smoke");
    std::filesystem::remove_all(dir);
    test::GridEnv env;
    test::GridJudge judge;
    CommandInputs in;
    in.environment = &env;
    in.judge = &judge;
    TrainCommandOptions o = small_run(dir);
    o.rounds = 6;
    o.updates_per_round = 40;
    std::ostringstream log;
    const TrainReport r = train(o, in, log);
    std::printf("%s", log.str().c_str());
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.history.rows.size(), 240u);
    test::expect_every_term_falls(r.history, 30);
    // The export is what the Eigen controller runs, with the encoder recorded.
    const controller::HyperParams hp = model_for("tiny", env.info());
    const auto weights = controller::Weights::load(r.weights, hp);
    EXPECT_EQ(weights.metadata().at("i2a.encoder.kind"), "hashing");
    EXPECT_EQ(weights.metadata().at("i2a.trainer.step"), "240");
    EXPECT_NO_THROW((void)controller::Model::create(hp, weights));
    ASSERT_TRUE(r.eval.has_value());
    EXPECT_EQ(r.eval->trials, 30u);
    EXPECT_TRUE(std::filesystem::exists(dir + "/losses.png"));
    EXPECT_TRUE(std::filesystem::exists(dir + "/losses.csv"));
    std::filesystem::remove_all(dir);
}

TEST(TrainerSmoke, ResumingFromACheckpointContinuesTheSameRun) {
    test::GridEnv env;
    test::GridJudge judge;
    CommandInputs in;
    in.environment = &env;
    in.judge = &judge;
    const std::string a = test::temp_path("resume_a"), b = test::temp_path("resume_b");
    std::filesystem::remove_all(a);
    std::filesystem::remove_all(b);
    std::ostringstream log;
    TrainCommandOptions o = small_run(a);
    o.updates_per_round = 5;
    o.evaluate_at_end = false;
    o.rounds = 3;
    const TrainReport whole = train(o, in, log);  // three rounds at once
    ASSERT_TRUE(whole.ok()) << whole.error;
    o.out_dir = b;
    o.rounds = 2;
    ASSERT_TRUE(train(o, in, log).ok());  // two rounds, stop
    o.rounds = 3;
    o.resume = true;
    const TrainReport resumed = train(o, in, log);  // and one more from the checkpoint
    ASSERT_TRUE(resumed.ok()) << resumed.error;
    EXPECT_NE(log.str().find("resumed"), std::string::npos);
    ASSERT_EQ(resumed.history.rows.size(), whole.history.rows.size());
    ASSERT_EQ(resumed.updates, 15u);
    for (std::size_t i = 0; i < whole.history.rows.size(); ++i) {
        for (std::size_t k = 0; k < whole.history.names.size(); ++k) {
            ASSERT_NEAR(resumed.history.rows[i][k], whole.history.rows[i][k],
                        1e-9 * std::max(1.0, std::fabs(whole.history.rows[i][k])))
                << "update " << i + 1 << " term " << whole.history.names[k];
        }
    }
    // Same weights at the end.
    const controller::HyperParams hp = model_for("tiny", env.info());
    const auto wa = controller::Weights::load(whole.weights, hp), wb = controller::Weights::load(resumed.weights, hp);
    for (const auto& [name, t] : wa.tensors()) EXPECT_EQ(t.data, wb.at(name).data) << name;
    // A checkpoint of other sizes is refused, naming the field.
    o.preset = "size1m";
    const TrainReport other = train(o, in, log);
    EXPECT_FALSE(other.ok());
    EXPECT_NE(other.error.find("i2a.deter"), std::string::npos) << other.error;
    std::filesystem::remove_all(a);
    std::filesystem::remove_all(b);
}

}  // namespace
}  // namespace i2a::trainer
