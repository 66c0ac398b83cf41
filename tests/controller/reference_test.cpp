// The packed fp32 forward pass equals a plain-loop reference of the same equations.
#include <gtest/gtest.h>

#include <random>

#include "i2a/controller/controller.hpp"
#include "kernels.hpp"
#include "layout.hpp"
#include "reference_model.hpp"
#include "test_support.hpp"

namespace i2a::controller::test {
namespace {

struct Case {
    std::string preset;
    bool image;
    bool simd;  ///< AVX-512 kernels and element-wise ops when the processor has them; else portable + Eigen
};

class ReferenceStep : public ::testing::TestWithParam<Case> {};

// Several greedy steps (so the recurrence is exercised), with and without an instruction.
TEST_P(ReferenceStep, MatchesPlainLoops) {
    const Case c = GetParam();
    const HyperParams hp = sizes(c.preset, 24, 6, 2, c.image);
    const Weights w = perturbed_weights(hp, 11);
    ModelOptions mo;
    mo.precision = Precision::fp32;
    mo.allow_simd = c.simd;
    ControllerOptions co;
    co.greedy = true;
    co.latent_mode = true;
    co.compute_value = true;
    co.stop_threshold = 1.0f;  // never reached (p_stop < 1), so the instruction stays in force
    Controller ctl(Model::create(hp, w, mo), co);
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
                         ::testing::Values(Case{"tiny", false, true}, Case{"tiny", true, true},
                                           Case{"size1m", false, true}, Case{"tiny", true, false},
                                           Case{"size1m", false, false}),
                         [](const auto& p) {
                             return p.param.preset + (p.param.image ? "_image" : "") +
                                    (p.param.simd ? "_simd" : "_portable");
                         });

// Every layer of every preset, at its real shape, against a double-precision plain loop (fp32 weights).
class ReferenceLayers : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceLayers, EveryLayerShape) {
    const HyperParams hp = sizes(GetParam(), 64, 18, 0);
    std::mt19937_64 gen(1);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    constexpr int batch = 3;
    for (const auto& l : detail::model_layers(hp)) {
        if (l.kind == detail::LayerKind::conv) continue;  // covered by the image step above
        const int rows = l.out / l.groups, cols = l.in / l.groups;
        std::vector<float> wt(static_cast<std::size_t>(rows) * cols), bias(rows),
            x(static_cast<std::size_t>(batch) * cols);
        for (auto& v : wt) v = nd(gen) / std::sqrt(static_cast<float>(cols));
        for (auto& v : bias) v = nd(gen) * 0.1f;
        for (auto& v : x) v = nd(gen);
        for (bool simd : {true, false}) {
            const detail::PackedMatrix m(wt.data(), rows, cols, cols, bias.data(), Precision::fp32, simd);
            std::vector<std::uint32_t> words(static_cast<std::size_t>(batch) * m.ksteps());
            std::vector<float> scales(static_cast<std::size_t>(batch) * m.scale_stride()),
                y(static_cast<std::size_t>(batch) * rows);
            m.prepare(x.data(), cols, batch, words.data(), m.ksteps(), scales.data());
            m.multiply(words.data(), m.ksteps(), scales.data(), batch, y.data(), rows);
            std::vector<double> ref(y.size());
            for (int b = 0; b < batch; ++b)
                for (int r = 0; r < rows; ++r) {
                    double acc = bias[r];
                    for (int c = 0; c < cols; ++c)
                        acc += static_cast<double>(wt[static_cast<std::size_t>(r) * cols + c]) * x[b * cols + c];
                    ref[b * rows + r] = acc;
                }
            EXPECT_LT(normalised_error(y, ref, y.size()), 1e-6)
                << l.name << " [" << rows << " x " << cols << "] " << (simd ? "simd" : "portable");
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Presets, ReferenceLayers,
                         ::testing::Values("tiny", "size1m", "size12m", "size25m", "size50m"));

}  // namespace
}  // namespace i2a::controller::test
