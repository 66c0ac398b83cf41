// The trainer's task score on the kitchen with the shipped learned controller: the three rows run on the same
// seeds and repeat exactly; planner_only is the scripted episode when the planner answers every step and falls
// when it answers less often; controller_only runs on the null embedding and planner_controller on the
// planner's instructions.
#include "i2a/kitchen/score.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "i2a/controller/language_encoder.hpp"
#include "i2a/core/error.hpp"
#include "i2a/kitchen/episode.hpp"
#include "i2a/kitchen/subtasks.hpp"
#include "i2a/kitchen/training.hpp"
#include "i2a/trainer/collect.hpp"
#include "i2a/trainer/commands.hpp"
#include "i2a/trainer/task_score.hpp"

namespace {

using namespace i2a;

const std::string weights = std::string(I2A_KITCHEN_EXAMPLES) + "/controller.safetensors";
const char* const shipped_preset = "size1m";  // the sizes the shipped weights were trained with

controller::HyperParams shipped_model(const trainer::ScoreInputs& in) {
    return trainer::model_for(shipped_preset, in.environment(400)->info(), 0, 16, 384);
}

// Forwards to a kitchen and records the seed of every reset.
class SeedRecorder final : public agent::Environment {
  public:
    SeedRecorder(std::unique_ptr<agent::Environment> inner, std::vector<std::uint64_t>& seeds)
        : inner_(std::move(inner)), seeds_(seeds) {}
    std::string_view kind() const noexcept override { return inner_->kind(); }
    agent::EnvironmentInfo info() const override { return inner_->info(); }
    void reset(std::uint64_t seed) override {
        seeds_.push_back(seed);
        inner_->reset(seed);
    }
    void step(const std::vector<msg::Action>& a) override { inner_->step(a); }
    void observe(std::size_t agent, msg::Observation& out) const override { inner_->observe(agent, out); }
    bool done() const override { return inner_->done(); }
    std::vector<agent::Figure> summary() const override { return inner_->summary(); }

  private:
    std::unique_ptr<agent::Environment> inner_;
    std::vector<std::uint64_t>& seeds_;
};

// The hashing encoder, keeping every text it embeds.
class CountingEncoder final : public controller::LanguageEncoder {
  public:
    explicit CountingEncoder(std::size_t dim) : inner_(dim) {}
    std::size_t dim() const noexcept override { return inner_.dim(); }
    std::string name() const override { return inner_.name(); }
    controller::EncoderIdentity identity() const override { return inner_.identity(); }
    controller::EncodeResult encode(std::string_view text, float* out) noexcept override {
        texts.emplace_back(text);
        return inner_.encode(text, out);
    }
    std::vector<std::string> texts;

  private:
    controller::HashingEncoder inner_;
};

// A planner that never answers.
class SilentPlanner final : public planner::Planner {
  public:
    std::string_view kind() const noexcept override { return "silent"; }
    planner::AdvanceResult advance(const planner::PlannerContext&) override { return {}; }
    planner::EmitResult emit(const planner::PlannerContext&) override { return {}; }
    planner::PlannerMetrics metrics() const override { return {}; }
    planner::PlannerState state() const override { return {}; }
};

trainer::ScoreOptions short_run(std::size_t episodes, std::uint64_t horizon, std::uint64_t period) {
    trainer::ScoreOptions o;
    o.episodes = episodes;
    o.horizon = horizon;
    o.planner_period = period;
    o.seed = 77;
    return o;
}

TEST(KitchenTaskScore, TheThreeRowsRunOnTheSameSeedsAndRepeatExactly) {
    trainer::ScoreInputs in = kitchen::score_inputs();
    std::vector<std::uint64_t> resets;
    const auto make = in.environment;
    in.environment = [&](std::uint64_t h) { return std::make_unique<SeedRecorder>(make(h), resets); };
    controller::HashingEncoder enc(384);
    const auto o = short_run(3, 150, 5);
    const trainer::TaskScore a = trainer::score_task(in, weights, shipped_model(in), enc, o);
    EXPECT_EQ(a.seeds, (std::vector<std::uint64_t>{77, 78, 79}));
    EXPECT_EQ(resets, (std::vector<std::uint64_t>{77, 78, 79, 77, 78, 79, 77, 78, 79}));  // one pass per row
    for (const trainer::ScoreRow* r : {&a.planner_controller, &a.controller_only, &a.planner_only}) {
        EXPECT_EQ(r->episode_scores.size(), 3u) << r->name;
        EXPECT_FALSE(r->meaning.empty()) << r->name;
        for (const char* f : {"score", "soups_served", "shaped_score"}) {
            bool found = false;
            for (const auto& fig : r->figures) found = found || fig.first == f;
            EXPECT_TRUE(found) << r->name << " lacks " << f;
        }
    }
    EXPECT_EQ(a.planner_controller.name, "planner_controller");
    EXPECT_EQ(a.controller_only.name, "controller_only");
    EXPECT_EQ(a.planner_only.name, "planner_only");
    // The planner answers at steps 0, 5, 10, ...: 30 per chef per episode.
    EXPECT_EQ(a.planner_controller.answers, 3u * 2u * 30u);
    EXPECT_EQ(a.planner_only.answers, 3u * 2u * 30u);

    const trainer::TaskScore b = trainer::score_task(in, weights, shipped_model(in), enc, o);
    for (const auto& [x, y] :
         {std::pair{&a.planner_controller, &b.planner_controller}, std::pair{&a.controller_only, &b.controller_only},
          std::pair{&a.planner_only, &b.planner_only}}) {
        EXPECT_EQ(x->actions_digest, y->actions_digest) << x->name;
        EXPECT_EQ(x->episode_scores, y->episode_scores) << x->name;
        EXPECT_EQ(x->figure("shaped_score"), y->figure("shaped_score")) << x->name;
    }
    // Other seeds: other episodes.
    auto other = o;
    other.seed = 1000;
    const trainer::TaskScore c = trainer::score_task(in, weights, shipped_model(in), enc, other);
    EXPECT_NE(c.planner_only.actions_digest, a.planner_only.actions_digest);
    EXPECT_NE(c.controller_only.actions_digest, a.controller_only.actions_digest);
}

TEST(KitchenTaskScore, PlannerOnlyAnsweringEveryStepIsTheScriptedEpisodeAndFallsWithALongerPeriod) {
    const trainer::ScoreInputs in = kitchen::score_inputs();
    controller::HashingEncoder enc(384);
    const auto o = short_run(4, 400, 1);
    const trainer::TaskScore every = trainer::score_task(in, weights, shipped_model(in), enc, o);
    std::vector<double> scripted;
    for (const std::uint64_t seed : every.seeds) {
        kitchen::ScriptedEpisodeConfig c;
        c.kitchen.random_start = true;
        c.kitchen.seed = seed;
        c.kitchen.horizon = 400;
        c.roles = {kitchen::KitchenRole::Cook, kitchen::KitchenRole::Server};
        c.seed = seed;
        scripted.push_back(kitchen::run_scripted_episode(c).score);
    }
    EXPECT_EQ(every.planner_only.episode_scores, scripted);
    EXPECT_GT(every.planner_only.score, 0.0);  // the scripted pair serves soups

    const trainer::TaskScore slower = trainer::score_task(in, weights, shipped_model(in), enc, short_run(4, 400, 4));
    EXPECT_LT(slower.planner_only.score, every.planner_only.score);
    EXPECT_LT(slower.planner_only.figure("shaped_score"), every.planner_only.figure("shaped_score"));
}

TEST(KitchenTaskScore, ControllerOnlyRunsOnTheNullEmbeddingAndPlannerControllerOnThePlannersInstructions) {
    trainer::ScoreInputs in = kitchen::score_inputs();
    CountingEncoder enc(384);
    const auto o = short_run(2, 200, 10);
    const trainer::TaskScore instructed = trainer::score_task(in, weights, shipped_model(in), enc, o);
    // Every instruction put in force was embedded, and each is one of the kitchen's sub-tasks.
    ASSERT_GT(instructed.planner_controller.instructions, 0u);
    EXPECT_EQ(enc.texts.size(), instructed.planner_controller.instructions);
    for (const std::string& t : enc.texts) EXPECT_TRUE(kitchen::parse_instruction(t).subtask) << t;
    // The instructions change what the chefs do.
    EXPECT_NE(instructed.planner_controller.actions_digest, instructed.controller_only.actions_digest);

    // With a planner that never answers, planner_controller is the controller on the null embedding: exactly
    // controller_only's episodes.
    in.planner = [](std::size_t, std::uint64_t) { return std::make_unique<SilentPlanner>(); };
    enc.texts.clear();
    const trainer::TaskScore silent = trainer::score_task(in, weights, shipped_model(in), enc, o);
    EXPECT_TRUE(enc.texts.empty());
    EXPECT_EQ(silent.planner_controller.instructions, 0u);
    EXPECT_EQ(silent.planner_controller.actions_digest, silent.controller_only.actions_digest);
    EXPECT_EQ(silent.planner_controller.episode_scores, silent.controller_only.episode_scores);
    EXPECT_EQ(silent.controller_only.actions_digest, instructed.controller_only.actions_digest);
}

TEST(KitchenTaskScore, OptionsOutOfRangeAndMissingInputsAreRefusedNamingTheOption) {
    const trainer::ScoreInputs in = kitchen::score_inputs();
    controller::HashingEncoder enc(384);
    const auto hp = shipped_model(in);
    auto expect_refused = [&](const trainer::ScoreInputs& inputs, const trainer::ScoreOptions& o, const char* key) {
        try {
            (void)trainer::score_task(inputs, weights, hp, enc, o);
            ADD_FAILURE() << "accepted, expected a refusal naming " << key;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
        }
    };
    expect_refused(in, short_run(0, 10, 1), "episodes");
    expect_refused(in, short_run(1, 0, 1), "horizon");
    expect_refused(in, short_run(1, 10, 0), "planner_period");
    trainer::ScoreInputs none = in;
    none.actor = nullptr;
    expect_refused(none, short_run(1, 10, 1), "environment");
    // The same options with the inputs in place are accepted.
    EXPECT_EQ(trainer::score_task(in, weights, hp, enc, short_run(1, 10, 1)).seeds.size(), 1u);
    EXPECT_THROW(kitchen::score_inputs("no_such_layout"), ConfigError);
}

TEST(KitchenTaskScore, EvalCommandScoresWhenTheEnvironmentOffersTheInputsAndSaysSoWhenNot) {
    const kitchen::KitchenTraining k = kitchen::make_kitchen_training();
    trainer::EvalCommandOptions o;
    o.weights = weights;
    o.preset = shipped_preset;
    o.eval.instructions = 2;
    o.score = short_run(2, 50, 5);
    std::ostringstream with_log;
    const trainer::EvalCommandResult with = trainer::eval_command(o, k.inputs(), with_log);
    ASSERT_TRUE(with.ok()) << with.error;
    ASSERT_TRUE(with.score.has_value()) << with_log.str();
    EXPECT_EQ(with.score->seeds, (std::vector<std::uint64_t>{77, 78}));
    EXPECT_NE(with_log.str().find("  planner_only "), std::string::npos) << with_log.str();

    trainer::CommandInputs bare = k.inputs();
    bare.score = {};
    std::ostringstream log;
    const trainer::EvalCommandResult r = trainer::eval_command(o, bare, log);
    ASSERT_TRUE(r.ok()) << r.error;  // not an error
    EXPECT_FALSE(r.score.has_value());
    EXPECT_NE(log.str().find("no task score"), std::string::npos) << log.str();
    EXPECT_EQ(r.result.trials, 2u);  // the instruction figures are still there
}

}  // namespace
