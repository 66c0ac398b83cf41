// The packed fp32 forward pass equals a plain-loop reference of the same equations.
#include <gtest/gtest.h>

#include <random>
#include <tuple>

#include "i2a/controller/controller.hpp"
#include "kernels.hpp"
#include "layout.hpp"
#include "reference_model.hpp"
#include "simd_paths.hpp"
#include "test_support.hpp"

namespace i2a::controller::test {
namespace {

struct LayerProduct {
    std::vector<std::uint32_t> words;
    std::vector<float> scales, y;
};

// y = W x + bias for `batch` inputs through a matrix packed for `precision` and `path`.
LayerProduct product(const std::vector<float>& wt, int rows, int cols, const std::vector<float>& bias,
                     const std::vector<float>& x, int batch, Precision precision, SimdPath path) {
    const detail::PackedMatrix m(wt.data(), rows, cols, cols, bias.data(), precision, path);
    LayerProduct out;
    out.words.resize(static_cast<std::size_t>(batch) * m.ksteps());
    out.scales.resize(static_cast<std::size_t>(batch) * m.scale_stride());
    out.y.resize(static_cast<std::size_t>(batch) * rows);
    m.prepare(x.data(), cols, batch, out.words.data(), m.ksteps(), out.scales.data());
    m.multiply(out.words.data(), m.ksteps(), out.scales.data(), batch, out.y.data(), rows);
    return out;
}

struct Case {
    std::string preset;
    bool image;
};

class ReferenceStep : public ::testing::TestWithParam<std::tuple<Case, SimdPath>> {};

// Several greedy steps (so the recurrence is exercised), with and without an instruction, on every path.
TEST_P(ReferenceStep, MatchesPlainLoops) {
    const auto [c, path] = GetParam();
    I2A_REQUIRE_PATH(path, Precision::fp32);
    const HyperParams hp = sizes(c.preset, 24, 6, 2, c.image);
    const Weights w = perturbed_weights(hp, 11);
    ModelOptions mo;
    mo.precision = Precision::fp32;
    mo.simd = path;
    ControllerOptions co;
    co.greedy = true;
    co.latent_mode = true;
    co.compute_value = true;
    co.stop_threshold = 1.0f;  // never reached (p_stop < 1), so the instruction stays in force
    Controller ctl(Model::create(hp, w, mo), co);
    ASSERT_EQ(ctl.model().simd_path(), path);
    ReferenceModel ref(hp, w);
    const auto obs = observations(hp.obs_dim, 6, 3);
    const Setpoint sp = instruction(5, hp.embed_dim, 9);
    for (std::size_t t = 0; t < obs.size(); ++t) {
        const auto img = image(hp, 100 + t);
        const bool instructed = t % 3 != 2;
        const StepResult r = ctl.step(view(obs[t], &img, &hp), instructed ? sp : Setpoint{});
        ASSERT_TRUE(r.ok()) << to_string(r.status);
        ASSERT_EQ(r.instruction_in_force, instructed);
        const auto out = ref.step(obs[t], &img, instructed ? sp.embedding.data() : nullptr);
        EXPECT_LT(normalised_error(ctl.deter_state(0), out.h, hp.deter), 1e-6) << "h at step " << t;
        EXPECT_NEAR(r.p_stop, out.p_stop, 1e-6 * std::max(1.0, std::fabs(out.p_stop)));
        EXPECT_NEAR(r.value, out.value, 1e-5 * std::max(1.0, std::fabs(out.value)));
        EXPECT_EQ(r.action.discrete, out.action) << "step " << t;
        for (int i = 0; i < hp.continuous_actions; ++i) {
            EXPECT_NEAR(r.action.continuous[i], std::tanh(out.actor[hp.discrete_actions + i]), 1e-6);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Presets, ReferenceStep,
                         ::testing::Combine(::testing::Values(Case{"tiny", false}, Case{"tiny", true},
                                                              Case{"size1m", false}),
                                            ::testing::ValuesIn(all_paths())),
                         [](const auto& p) {
                             const Case& c = std::get<0>(p.param);
                             return c.preset + (c.image ? "_image_" : "_") + to_string(std::get<1>(p.param));
                         });

// The instruction layers run only when an agent's conditioning embedding changes; their cached terms must give
// the same steps as the equations. Four agents in one batch follow different schedules (new ids, the same id with
// a new embedding, no instruction, an instruction whose embedding is the null one, a return to an earlier
// embedding, resets), each checked against its own plain-loop reference at every step.
TEST(InstructionTerms, FollowTheEmbeddingOfEveryAgent) {
    const HyperParams hp = sizes("tiny", 24, 6, 2);
    const Weights w = perturbed_weights(hp, 13);
    ControllerOptions co;
    co.greedy = true;
    co.latent_mode = true;
    co.compute_value = true;
    co.stop_threshold = 1.0f;  // never reached: which embedding is in force depends on the schedule only
    constexpr int n = 4, steps = 9;
    Controller ctl(Model::create(hp, w), co, n);
    std::vector<ReferenceModel> refs(n, ReferenceModel(hp, w));
    Setpoint null_instruction = instruction(40, hp.embed_dim, 1);
    std::copy(w.at("lang.null").data.begin(), w.at("lang.null").data.end(), null_instruction.embedding.begin());
    const Setpoint a = instruction(1, hp.embed_dim, 21), b = instruction(2, hp.embed_dim, 22);
    Setpoint b_again = instruction(3, hp.embed_dim, 23);
    b_again.embedding = b.embedding;
    const Setpoint same_id_new_embedding = instruction(1, hp.embed_dim, 24);
    // schedule[t][agent]; 'R' in resets[t][agent] resets that agent before step t.
    const Setpoint none{};
    const Setpoint schedule[steps][n] = {{a, none, a, null_instruction},
                                         {a, a, a, null_instruction},
                                         {b, a, a, none},
                                         {b, same_id_new_embedding, none, a},
                                         {none, same_id_new_embedding, none, a},
                                         {b_again, b, a, b},
                                         {b_again, b, a, b},
                                         {a, none, b, null_instruction},
                                         {a, none, b, null_instruction}};
    const char* resets[steps] = {"....", "....", "....", "..R.", "....", "R...", "...R", "....", ".R.."};
    for (int t = 0; t < steps; ++t) {
        const auto obs = observations(hp.obs_dim, n, 70 + t);
        std::vector<Observation> views;
        for (int i = 0; i < n; ++i) {
            views.push_back(view(obs[i]));
            if (resets[t][i] == 'R') {
                ctl.reset(i);
                refs[i].reset();
            }
        }
        std::vector<StepResult> r(n);
        ASSERT_EQ(ctl.step_batch(views.data(), schedule[t], r.data(), n), StepStatus::ok);
        for (int i = 0; i < n; ++i) {
            const Setpoint& sp = schedule[t][i];
            const auto out = refs[i].step(obs[i], nullptr, sp.active ? sp.embedding.data() : nullptr);
            const std::string where = "agent " + std::to_string(i) + " step " + std::to_string(t);
            EXPECT_LT(normalised_error(ctl.deter_state(i), out.h, hp.deter), 1e-6) << where;
            EXPECT_NEAR(r[i].p_stop, out.p_stop, 1e-6) << where;
            EXPECT_NEAR(r[i].value, out.value, 1e-5 * std::max(1.0, std::fabs(out.value))) << where;
            EXPECT_EQ(r[i].action.discrete, out.action) << where;
        }
    }
}

// When the stop head fires, the null embedding conditions the following steps (with the same id) until a new
// id arrives; the cached terms follow.
TEST(InstructionTerms, FollowTheStopHead) {
    const HyperParams hp = sizes("tiny", 24, 6, 0);
    Weights w = perturbed_weights(hp, 14);
    for (float& v : w.at("stop.out.bias").data) v += 500.0f;  // fires whenever an instruction is in force
    ControllerOptions co;
    co.greedy = true;
    co.latent_mode = true;
    Controller ctl(Model::create(hp, w), co);
    ReferenceModel ref(hp, w);
    const Setpoint first = instruction(1, hp.embed_dim, 31), second = instruction(2, hp.embed_dim, 32);
    const Setpoint sent[] = {first, first, first, second, second, first};
    const bool in_force[] = {true, false, false, true, false, true};  // a new id each time it is in force
    const auto obs = observations(hp.obs_dim, 6, 9);
    for (int t = 0; t < 6; ++t) {
        const StepResult r = ctl.step(view(obs[t]), sent[t]);
        ASSERT_EQ(r.instruction_in_force, in_force[t]) << "step " << t;
        EXPECT_EQ(r.stopped, in_force[t]) << "step " << t;
        const auto out = ref.step(obs[t], nullptr, in_force[t] ? sent[t].embedding.data() : nullptr);
        EXPECT_LT(normalised_error(ctl.deter_state(0), out.h, hp.deter), 1e-6) << "step " << t;
        EXPECT_EQ(r.action.discrete, out.action) << "step " << t;
    }
}

// Every layer of every preset, at its real shape, on every path and at every precision: fp32 against a
// double-precision plain loop (normalised error below 1e-6); bf16 and int8 against the same loop within what their
// storage implies (1e-2, 3e-2), and, off the portable path, against the portable kernels (the plain loops of the
// quantised arithmetic): the same activation words and scales, results within 1e-6. size800m keeps its real column
// counts with 64 rows per layer (its full matrices are several GB).
class ReferenceLayers : public ::testing::TestWithParam<std::tuple<std::string, SimdPath>> {};

TEST_P(ReferenceLayers, EveryLayerShape) {
    const auto [preset, path] = GetParam();
    I2A_REQUIRE_PATH(path, Precision::fp32);
    const HyperParams hp = sizes(preset, 64, 18, 0);
    const int max_rows = preset == "size800m" ? 64 : 1 << 30;
    std::mt19937_64 gen(1);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    constexpr int batch = 3;
    for (const auto& l : detail::model_layers(hp)) {
        if (l.kind == detail::LayerKind::conv) continue;  // covered by the image step above
        const int rows = std::min(l.out / l.groups, max_rows), cols = l.in / l.groups;
        std::vector<float> wt(static_cast<std::size_t>(rows) * cols), bias(rows),
            x(static_cast<std::size_t>(batch) * cols);
        for (auto& v : wt) v = nd(gen) / std::sqrt(static_cast<float>(cols));
        for (auto& v : bias) v = nd(gen) * 0.1f;
        for (auto& v : x) v = nd(gen);
        std::vector<double> ref(static_cast<std::size_t>(batch) * rows);
        for (int b = 0; b < batch; ++b)
            for (int r = 0; r < rows; ++r) {
                double acc = bias[r];
                for (int c = 0; c < cols; ++c)
                    acc += static_cast<double>(wt[static_cast<std::size_t>(r) * cols + c]) * x[b * cols + c];
                ref[b * rows + r] = acc;
            }
        for (auto [p, limit] :
             {std::pair{Precision::fp32, 1e-6}, std::pair{Precision::bf16, 1e-2}, std::pair{Precision::int8, 3e-2}}) {
            if (!runs_here(path, p)) continue;
            const std::string what = l.name + " [" + std::to_string(rows) + " x " + std::to_string(cols) + "] " +
                                     to_string(p) + " " + to_string(path);
            const LayerProduct got = product(wt, rows, cols, bias, x, batch, p, path);
            EXPECT_LT(normalised_error(got.y, ref, got.y.size()), limit) << what;
            if (path == SimdPath::portable || p == Precision::fp32) continue;
            const LayerProduct plain = product(wt, rows, cols, bias, x, batch, p, SimdPath::portable);
            EXPECT_EQ(got.words, plain.words) << what;
            EXPECT_EQ(got.scales, plain.scales) << what;
            EXPECT_LT(normalised_error(got.y, plain.y, got.y.size()), 1e-6) << what;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Presets, ReferenceLayers,
                         ::testing::Combine(::testing::ValuesIn(preset_names()), ::testing::ValuesIn(all_paths())),
                         [](const auto& p) { return std::get<0>(p.param) + "_" + to_string(std::get<1>(p.param)); });

}  // namespace
}  // namespace i2a::controller::test
