// Behaviour of the controller a user relies on: instruction bookkeeping, strict mode, the null embedding,
// the stop head, seeded sampling, batching and refusals.
#include "i2a/controller/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "i2a/controller/language_encoder.hpp"
#include "i2a/core/error.hpp"
#include "simd_paths.hpp"
#include "test_support.hpp"

namespace i2a::controller::test {
namespace {

std::shared_ptr<const Model> tiny_model(const HyperParams& hp, std::uint64_t seed = 3, float stop_bias = 0.0f) {
    Weights w = perturbed_weights(hp, seed);
    for (float& v : w.at("stop.out.bias").data) v += stop_bias;
    return Model::create(hp, w);
}

// Greedy actions and latent modes: outputs depend on inputs only, not on sampling streams.
ControllerOptions deterministic(float stop_threshold = 0.5f) {
    ControllerOptions co;
    co.greedy = true;
    co.latent_mode = true;
    co.stop_threshold = stop_threshold;
    return co;
}

bool same(const StepResult& a, const StepResult& b) {
    return a.status == b.status && a.action.discrete == b.action.discrete &&
           std::memcmp(a.action.continuous.data(), b.action.continuous.data(),
                       sizeof(float) * Action::kMaxContinuous) == 0 &&
           a.p_stop == b.p_stop && a.instruction_in_force == b.instruction_in_force && a.stopped == b.stopped &&
           a.noop == b.noop;
}

TEST(StopHead, ProbabilityStrictlyInsideZeroOne) {
    const HyperParams hp = sizes("tiny");
    const auto obs = observations(hp.obs_dim, 30, 1);
    for (float bias : {0.0f, 500.0f, -500.0f}) {
        ControllerOptions co;
        co.stop_threshold = 1.0f;
        Controller c(tiny_model(hp, 3, bias), co);
        for (const auto& o : obs) {
            const StepResult r = c.step(view(o), instruction(1, hp.embed_dim, 2));
            ASSERT_TRUE(r.ok());
            EXPECT_GT(r.p_stop, 0.0f) << "bias " << bias;
            EXPECT_LT(r.p_stop, 1.0f) << "bias " << bias;
        }
    }
}

TEST(NullEmbedding, UsedWhenNoInstruction) {
    const HyperParams hp = sizes("tiny");
    const Weights w = perturbed_weights(hp, 3);
    const auto model = Model::create(hp, w);
    Controller none(model, {}), explicit_null(model, {});
    Setpoint null_sp;
    ASSERT_TRUE(make_setpoint(7, w.at("lang.null").data.data(), hp.embed_dim, null_sp).ok());
    for (const auto& o : observations(hp.obs_dim, 10, 2)) {
        const StepResult a = none.step(view(o), Setpoint{});
        const StepResult b = explicit_null.step(view(o), null_sp);
        EXPECT_FALSE(a.instruction_in_force);
        EXPECT_EQ(a.instruction_id, 0u);
        EXPECT_TRUE(b.instruction_in_force);
        EXPECT_EQ(a.action.discrete, b.action.discrete);
        EXPECT_EQ(a.p_stop, b.p_stop);
        EXPECT_EQ(std::memcmp(none.deter_state(0), explicit_null.deter_state(0), hp.deter * 4), 0);
    }
}

TEST(NullEmbedding, InstructionChangesBehaviour) {
    const HyperParams hp = sizes("tiny");
    const auto model = Model::create(hp, perturbed_weights(hp, 3));
    ControllerOptions co;
    co.stop_threshold = 1.0f;
    Controller a(model, co), b(model, co);
    int differ = 0;
    for (const auto& o : observations(hp.obs_dim, 10, 2)) {
        const StepResult ra = a.step(view(o), Setpoint{});
        const StepResult rb = b.step(view(o), instruction(1, hp.embed_dim, 5));
        differ += ra.p_stop != rb.p_stop;
    }
    EXPECT_EQ(differ, 10);
}

TEST(Instructions, CompletionDropsToNullUntilANewId) {
    const HyperParams hp = sizes("tiny");
    const auto model = tiny_model(hp, 3, 500.0f);  // the stop head always fires
    Controller c(model, {}), twin(model, {});
    const auto obs = observations(hp.obs_dim, 4, 3);
    const Setpoint first = instruction(1, hp.embed_dim, 10), second = instruction(2, hp.embed_dim, 11);

    const StepResult r0 = c.step(view(obs[0]), first);
    EXPECT_TRUE(r0.instruction_in_force);
    EXPECT_TRUE(r0.stopped);
    EXPECT_EQ(r0.instruction_id, 1u);
    (void)twin.step(view(obs[0]), first);

    // Same id again: completed, so the null embedding conditions the step, exactly as with no instruction.
    const StepResult r1 = c.step(view(obs[1]), first);
    const StepResult t1 = twin.step(view(obs[1]), Setpoint{});
    EXPECT_FALSE(r1.instruction_in_force);
    EXPECT_FALSE(r1.stopped);
    EXPECT_TRUE(same(r1, t1));

    const StepResult r2 = c.step(view(obs[2]), second);
    EXPECT_TRUE(r2.instruction_in_force);
    EXPECT_TRUE(r2.stopped);
    EXPECT_EQ(r2.instruction_id, 2u);
}

TEST(StrictMode, NoOpWithoutAnUncompletedInstruction) {
    const HyperParams hp = sizes("tiny", 24, 6, 2);
    ControllerOptions co;
    co.strict = true;
    co.noop_action = 4;
    co.stop_threshold = 0.9f;
    Weights w = perturbed_weights(hp, 3);
    Controller c(Model::create(hp, w), co);
    const auto obs = observations(hp.obs_dim, 6, 3);

    const StepResult r0 = c.step(view(obs[0]), Setpoint{});
    EXPECT_TRUE(r0.noop);
    EXPECT_EQ(r0.action.discrete, 4);
    EXPECT_EQ(r0.action.continuous_size, 2u);
    EXPECT_EQ(r0.action.continuous[0], 0.0f);
    EXPECT_EQ(r0.action.continuous[1], 0.0f);
    EXPECT_EQ(r0.p_stop, 0.0f);

    // An instruction in force: the controller acts (sampled actions, not pinned to the no-op).
    int acted = 0, not_noop_action = 0;
    for (int t = 1; t < 6; ++t) {
        const StepResult r = c.step(view(obs[t]), instruction(9, hp.embed_dim, 1));
        acted += !r.noop && r.instruction_in_force;
        not_noop_action += r.action.discrete != 4 || r.action.continuous[0] != 0.0f;
        if (r.stopped) break;
    }
    EXPECT_GE(acted, 1);
    EXPECT_GE(not_noop_action, 1);

    // After completion the same instruction no longer counts.
    Controller s(tiny_model(hp, 3, 500.0f), co);
    const StepResult a = s.step(view(obs[0]), instruction(9, hp.embed_dim, 1));
    EXPECT_FALSE(a.noop);
    EXPECT_TRUE(a.stopped);
    const StepResult b = s.step(view(obs[1]), instruction(9, hp.embed_dim, 1));
    EXPECT_TRUE(b.noop);
    EXPECT_EQ(b.action.discrete, 4);
    const StepResult d = s.step(view(obs[2]), instruction(10, hp.embed_dim, 1));
    EXPECT_FALSE(d.noop);
}

TEST(Sampling, SeededAndReproducible) {
    const HyperParams hp = sizes("tiny", 24, 6, 2);
    const auto model = tiny_model(hp);
    ControllerOptions co;
    co.seed = 42;
    co.stop_threshold = 1.0f;
    Controller a(model, co), b(model, co);
    co.seed = 43;
    Controller c(model, co);
    const auto obs = observations(hp.obs_dim, 20, 4);
    int differ = 0;
    for (const auto& o : obs) {
        const Setpoint sp = instruction(1, hp.embed_dim, 3);
        const StepResult ra = a.step(view(o), sp), rb = b.step(view(o), sp), rc = c.step(view(o), sp);
        EXPECT_TRUE(same(ra, rb));
        differ += !same(ra, rc);
    }
    EXPECT_GT(differ, 0) << "another seed should sample differently";
}

TEST(Sampling, TemperatureSharpensTheActor) {
    const HyperParams hp = sizes("tiny", 24, 6, 0);
    const auto model = tiny_model(hp);
    const auto obs = observations(hp.obs_dim, 1, 4);
    // Same state every step (reset), so the action distribution is fixed; count the most frequent action.
    auto top_share = [&](float temperature) {
        ControllerOptions co;
        co.temperature = temperature;
        co.latent_mode = true;
        Controller c(model, co);
        int counts[6] = {};
        for (int i = 0; i < 400; ++i) {
            c.reset(0);
            ++counts[c.step(view(obs[0]), Setpoint{}).action.discrete];
        }
        return *std::max_element(counts, counts + 6) / 400.0;
    };
    EXPECT_GT(top_share(0.05f), 0.95);
    EXPECT_LT(top_share(5.0f), top_share(0.05f));
}

// Batches on every path: each register blocking of a batch must add a row's products in the order one agent does.
class Batch : public ::testing::TestWithParam<SimdPath> {};

INSTANTIATE_TEST_SUITE_P(Paths, Batch, ::testing::ValuesIn(all_paths()), path_name);

TEST_P(Batch, EqualsSeparateControllers) {
    const HyperParams hp = sizes("tiny", 24, 6, 2, true);
    for (Precision p : {Precision::fp32, Precision::bf16, Precision::int8}) {
        if (!runs_here(GetParam(), p)) continue;
        const ModelOptions mo{p, GetParam()};
        const auto model = Model::create(hp, perturbed_weights(hp, 5), mo);
        const ControllerOptions co = deterministic();
        constexpr int n = 11;  // more than one chunk of 8
        Controller batch(model, co, n);
        std::vector<std::unique_ptr<Controller>> singles;
        for (int i = 0; i < n; ++i) singles.push_back(std::make_unique<Controller>(model, co));
        for (int t = 0; t < 3; ++t) {
            const auto obs = observations(hp.obs_dim, n, 10 + t);
            std::vector<std::vector<std::uint8_t>> imgs;
            std::vector<Observation> views;
            std::vector<Setpoint> sps;
            for (int i = 0; i < n; ++i) imgs.push_back(image(hp, 50 * t + i));
            for (int i = 0; i < n; ++i) {
                views.push_back(view(obs[i], &imgs[i], &hp));
                sps.push_back(i % 3 ? instruction(1 + i, hp.embed_dim, i) : Setpoint{});
            }
            std::vector<StepResult> rb(n);
            ASSERT_EQ(batch.step_batch(views.data(), sps.data(), rb.data(), n), StepStatus::ok);
            for (int i = 0; i < n; ++i) {
                const StepResult rs = singles[i]->step(views[i], sps[i]);
                EXPECT_TRUE(same(rb[i], rs)) << to_string(p) << " agent " << i << " step " << t;
                EXPECT_EQ(std::memcmp(batch.deter_state(i), singles[i]->deter_state(0), hp.deter * 4), 0);
            }
        }
    }
}

// Each agent of a batch changes its embedding (new ids, the same id with another embedding, none) and is reset at
// its own steps, and some instructions complete: in every precision the batch still equals one controller per
// agent, bit for bit, so the cached instruction terms are per agent.
TEST_P(Batch, EqualsSeparateControllersThroughInstructionChanges) {
    const HyperParams hp = sizes("tiny", 24, 6, 2);
    for (Precision p : {Precision::fp32, Precision::bf16, Precision::int8}) {
        if (!runs_here(GetParam(), p)) continue;
        const ModelOptions mo{p, GetParam()};
        const auto model = Model::create(hp, perturbed_weights(hp, 8), mo);
        ControllerOptions co = deterministic(0.6f);  // each agent of a batch samples from its own stream
        co.compute_value = true;
        constexpr int n = 10, steps = 8;
        Controller batch(model, co, n);
        std::vector<std::unique_ptr<Controller>> singles;
        for (int i = 0; i < n; ++i) singles.push_back(std::make_unique<Controller>(model, co));
        int stopped = 0;
        for (int t = 0; t < steps; ++t) {
            const auto obs = observations(hp.obs_dim, n, 90 + t);
            std::vector<Observation> views;
            std::vector<Setpoint> sps;
            for (int i = 0; i < n; ++i) {
                views.push_back(view(obs[i]));
                const int phase = (t + i) / (2 + i % 3);  // agents change at different steps
                Setpoint sp = phase % 3 == 2 ? Setpoint{} : instruction(1 + phase / 2, hp.embed_dim, 7 * phase + i);
                sps.push_back(sp);
                if ((t * 7 + i) % 11 == 0) {
                    batch.reset(i);
                    singles[i]->reset(0);
                }
            }
            std::vector<StepResult> rb(n);
            ASSERT_EQ(batch.step_batch(views.data(), sps.data(), rb.data(), n), StepStatus::ok);
            for (int i = 0; i < n; ++i) {
                const StepResult rs = singles[i]->step(views[i], sps[i]);
                EXPECT_TRUE(same(rb[i], rs)) << to_string(p) << " agent " << i << " step " << t;
                EXPECT_EQ(rb[i].value, rs.value) << to_string(p) << " agent " << i << " step " << t;
                EXPECT_EQ(std::memcmp(batch.deter_state(i), singles[i]->deter_state(0), hp.deter * 4), 0);
                stopped += rb[i].stopped;
            }
        }
        EXPECT_GT(stopped, 0) << to_string(p) << ": the schedule should complete some instructions";
    }
}

TEST(Reset, StartsANewEpisode) {
    const HyperParams hp = sizes("tiny");
    const auto model = tiny_model(hp);
    const ControllerOptions co = deterministic(1.0f);
    Controller c(model, co, 2), fresh(model, co);
    const auto obs = observations(hp.obs_dim, 4, 6);
    Observation views[2] = {view(obs[0]), view(obs[1])};
    Setpoint sps[2] = {instruction(1, hp.embed_dim, 1), instruction(1, hp.embed_dim, 1)};
    StepResult r[2];
    for (int t = 0; t < 3; ++t) ASSERT_EQ(c.step_batch(views, sps, r, 2), StepStatus::ok);
    const std::vector<float> other(c.deter_state(1), c.deter_state(1) + hp.deter);
    c.reset(0);
    for (int i = 0; i < hp.deter; ++i) ASSERT_EQ(c.deter_state(0)[i], 0.0f);
    EXPECT_EQ(std::memcmp(c.deter_state(1), other.data(), hp.deter * 4), 0) << "reset touches only its agent";
    ASSERT_EQ(c.step_batch(views, sps, r, 2), StepStatus::ok);
    const StepResult f = fresh.step(views[0], sps[0]);
    EXPECT_TRUE(same(r[0], f));
}

// An episode reset does not bring a completed instruction back into force: the same still-active setpoint (same id)
// conditions nothing after reset() (exactly like no instruction on a fresh controller), until a new id arrives. An
// instruction not yet completed stays in force across a reset.
TEST(Reset, KeepsACompletedInstructionCompleted) {
    const HyperParams hp = sizes("tiny");
    const auto fires = tiny_model(hp, 3, 500.0f);  // the stop head fires whenever an instruction is in force
    Controller c(fires, deterministic());
    const auto obs = observations(hp.obs_dim, 4, 12);
    const Setpoint first = instruction(1, hp.embed_dim, 10), second = instruction(2, hp.embed_dim, 11);
    const StepResult r0 = c.step(view(obs[0]), first);
    ASSERT_TRUE(r0.instruction_in_force);
    ASSERT_TRUE(r0.stopped);

    c.reset(0);
    Controller fresh(fires, deterministic());  // a new episode with no instruction in force
    const StepResult r1 = c.step(view(obs[1]), first);
    EXPECT_FALSE(r1.instruction_in_force) << "a completed instruction came back into force after reset()";
    EXPECT_FALSE(r1.stopped);
    EXPECT_EQ(r1.instruction_id, 0u);
    EXPECT_TRUE(same(r1, fresh.step(view(obs[1]), Setpoint{})));
    EXPECT_EQ(std::memcmp(c.deter_state(0), fresh.deter_state(0), hp.deter * 4), 0);

    c.reset_all();
    EXPECT_FALSE(c.step(view(obs[2]), first).instruction_in_force) << "reset_all() too";
    const StepResult r3 = c.step(view(obs[3]), second);
    EXPECT_TRUE(r3.instruction_in_force) << "a new id is in force after the reset";
    EXPECT_EQ(r3.instruction_id, 2u);

    // Never completed (the stop head cannot reach the threshold): in force before and after the reset.
    Controller open(tiny_model(hp), deterministic(1.0f));
    EXPECT_TRUE(open.step(view(obs[0]), first).instruction_in_force);
    open.reset(0);
    const StepResult r4 = open.step(view(obs[1]), first);
    EXPECT_TRUE(r4.instruction_in_force);
    EXPECT_EQ(r4.instruction_id, 1u);
}

TEST(Refusals, BadInputIsRefusedAndStateKept) {
    const HyperParams hp = sizes("tiny");
    const auto model = tiny_model(hp);
    const ControllerOptions co = deterministic();
    Controller c(model, co, 3), fresh(model, co);
    auto obs = observations(hp.obs_dim, 3, 7);
    std::vector<float> short_obs(hp.obs_dim - 1, 0.0f), nan_obs = obs[1];
    nan_obs[3] = std::nanf("");
    Setpoint wrong_dim = instruction(1, hp.embed_dim, 1);
    wrong_dim.dim = 100;
    Setpoint nan_embedding = instruction(1, hp.embed_dim, 1);
    nan_embedding.embedding[0] = INFINITY;

    struct Bad {
        Observation o;
        Setpoint sp;
        StepStatus expect;
    };
    for (const Bad& bad : {Bad{view(short_obs), Setpoint{}, StepStatus::observation_size},
                           Bad{Observation{}, Setpoint{}, StepStatus::observation_size},
                           Bad{view(nan_obs), Setpoint{}, StepStatus::observation_not_finite},
                           Bad{view(obs[1]), wrong_dim, StepStatus::embedding_size},
                           Bad{view(obs[1]), nan_embedding, StepStatus::embedding_not_finite}}) {
        Observation views[3] = {view(obs[0]), bad.o, view(obs[2])};
        Setpoint sps[3] = {};
        sps[1] = bad.sp;
        StepResult r[3];
        EXPECT_EQ(c.step_batch(views, sps, r, 3), bad.expect);
        EXPECT_TRUE(r[0].ok());
        EXPECT_EQ(r[1].status, bad.expect) << to_string(bad.expect);
        EXPECT_TRUE(r[2].ok());
        for (int i = 0; i < hp.deter; ++i) ASSERT_EQ(c.deter_state(1)[i], 0.0f) << "refused agent kept its state";
        EXPECT_NE(std::string(to_string(bad.expect)), "ok");
    }
    // Agent 1 never stepped: its next good step equals a fresh controller's first.
    Observation views[3] = {view(obs[0]), view(obs[1]), view(obs[2])};
    Setpoint sps[3] = {};
    StepResult r[3];
    ASSERT_EQ(c.step_batch(views, sps, r, 3), StepStatus::ok);
    EXPECT_TRUE(same(r[1], fresh.step(views[1], sps[1])));

    EXPECT_EQ(c.step_batch(views, sps, r, 2), StepStatus::wrong_agent_count);
    EXPECT_EQ(c.step(views[0], sps[0]).status, StepStatus::wrong_agent_count);
}

TEST(Refusals, ImageChecks) {
    const HyperParams hp = sizes("tiny", 24, 6, 0, true);
    Controller c(tiny_model(hp), {});
    const auto obs = observations(hp.obs_dim, 1, 1);
    EXPECT_EQ(c.step(view(obs[0]), Setpoint{}).status, StepStatus::image_missing);
    auto img = image(hp, 1);
    Observation o = view(obs[0], &img, &hp);
    o.image.width = 16;
    EXPECT_EQ(c.step(o, Setpoint{}).status, StepStatus::image_shape);
    o.image.width = hp.image_width;
    EXPECT_TRUE(c.step(o, Setpoint{}).ok());
}

TEST(Options, Validated) {
    const HyperParams hp = sizes("tiny");
    const auto model = tiny_model(hp);
    auto throws_key = [&](ControllerOptions co, const std::string& key) {
        try {
            Controller c(model, co);
        } catch (const ConfigError& e) {
            EXPECT_EQ(e.key(), key);
            return;
        }
        ADD_FAILURE() << "no error for " << key;
    };
    ControllerOptions co;
    co.temperature = 0.0f;
    throws_key(co, "temperature");
    co = {};
    co.stop_threshold = 1.5f;
    throws_key(co, "stop_threshold");
    co = {};
    co.noop_action = 6;
    throws_key(co, "noop_action");
    EXPECT_THROW(Controller(model, {}, 0), ConfigError);
}

TEST(Sizes, PresetsAndValidation) {
    const HyperParams s12 = hparams_preset("size12m");
    EXPECT_EQ(s12.deter, 2048);
    EXPECT_EQ(s12.hidden, 256);
    EXPECT_EQ(s12.classes, 16);
    EXPECT_EQ(hparams_preset("size50m").deter, 4096);
    EXPECT_EQ(hparams_preset("size25m").classes, 24);
    EXPECT_EQ(hparams_preset("size1m").hidden, 64);
    // The paper's model-scale table: deter / hidden / classes / depth / units.
    struct Row {
        const char* name;
        int deter, hidden, classes, depth, units;
    };
    for (const Row& r : {Row{"size50m", 4096, 512, 32, 32, 512}, Row{"size200m", 8192, 1024, 64, 64, 1024},
                         Row{"size800m", 24576, 3072, 192, 192, 3072}}) {
        const HyperParams p = hparams_preset(r.name);
        EXPECT_EQ(p.deter, r.deter) << r.name;
        EXPECT_EQ(p.hidden, r.hidden) << r.name;
        EXPECT_EQ(p.classes, r.classes) << r.name;
        EXPECT_EQ(p.units, r.units) << r.name;
        EXPECT_EQ(preset_cnn_depth(r.name), r.depth) << r.name;
        HyperParams with_image = sizes(r.name, 64, 18, 0);
        with_image.image_width = with_image.image_height = 64;
        with_image.image_channels = 3;
        with_image.cnn_depth = preset_cnn_depth(r.name);
        EXPECT_NO_THROW(with_image.validate()) << r.name;
        EXPECT_NO_THROW((void)tensor_specs(with_image)) << r.name;
    }
    const auto names = preset_names();
    for (const char* n : {"tiny", "size1m", "size12m", "size25m", "size50m", "size200m", "size800m"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    }
    EXPECT_THROW((void)preset_cnn_depth("size7m"), ConfigError);
    try {
        (void)hparams_preset("size7m");
        ADD_FAILURE();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("size12m"), std::string::npos) << "lists the presets";
    }
    HyperParams hp = sizes("tiny");
    hp.blocks = 7;  // does not divide deter = 64
    EXPECT_THROW(hp.validate(), ConfigError);
    hp = sizes("tiny", 0, 6, 0);  // no observation at all
    EXPECT_THROW(hp.validate(), ConfigError);
}

TEST(Accounting, BytesAndFlops) {
    const HyperParams hp = sizes("size1m", 64, 18, 0);
    const Weights w = Weights::random(hp, 1);
    std::size_t macs = 0;  // dense step layers: out x in
    for (const auto& spec : tensor_specs(hp)) {
        const auto& n = spec.name;
        if (n.size() < 7 || n.compare(n.size() - 7, 7, ".weight") != 0 || n.rfind("value.", 0) == 0) continue;
        std::size_t m = 1;
        for (auto d : spec.shape) m *= static_cast<std::size_t>(d);
        macs += m;
    }
    // Columns that only the conditioning embedding feeds run when it changes, not per step: lang.proj, dynin3
    // and the columns of ê (or of N(dynin3(ê))) in rssm.dynhid, rssm.post.0, actor.0 and stop.0.
    const std::size_t E = hp.embed_dim, H = hp.hidden, U = hp.units, D = hp.deter, S = hp.stoch;
    const std::size_t SC = hp.latent_dim();
    macs -= E * H + H * H + D * H + H * H + 2 * U * H;
    // The one-hot latents' columns (all of dynin1, z's columns of actor.0 and stop.0): one column per latent is
    // added, no multiplication.
    macs -= H * SC + 2 * U * SC;
    const std::size_t adds = S * (H + 2 * U);
    const auto f32 = Model::create(hp, w), i8 = Model::create(hp, w, {Precision::int8});
    EXPECT_EQ(f32->step_flops(), 2 * macs + adds);
    const std::size_t value_macs = D * U + static_cast<std::size_t>(hp.value_layers - 1) * U * U + U * hp.value_bins;
    EXPECT_EQ(f32->step_flops(true), 2 * (macs + value_macs) + adds + S * U);
    // Bytes: the dense weights (4 per multiply-add, plus padding, biases and norm scales) and, per agent, one
    // fp32 column of each one-hot part per latent, until every column is read.
    const std::size_t onehot_column = 4 * (H + 2 * U);
    EXPECT_GE(f32->step_weight_bytes(), 4 * macs + S * onehot_column);
    EXPECT_LT(f32->step_weight_bytes(), (4 * macs + S * onehot_column) * 11 / 10);
    EXPECT_EQ(f32->step_weight_bytes(false, 2) - f32->step_weight_bytes(), S * onehot_column);
    EXPECT_EQ(f32->step_weight_bytes(false, 1000) - f32->step_weight_bytes(), (SC - S) * onehot_column);
    EXPECT_LT(i8->step_weight_bytes(), f32->step_weight_bytes() / 3);
}

}  // namespace
}  // namespace i2a::controller::test
