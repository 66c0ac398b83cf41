// The trainer's libtorch model and the Eigen controller compute the same step from the same exported weights:
// h_t, the latents' modes, p_stop, the value and the actor output (greedy discrete action and tanh(mean)).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "i2a/controller/controller.hpp"
#include "i2a/controller/weights.hpp"
#include "torch_model.hpp"

namespace i2a::trainer {
namespace {

using controller::HyperParams;

struct Case {
    const char* name;
    const char* preset;
    int obs_dim, discrete, continuous;
    bool image;
};

// gtest prints the case by name in test listings.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

HyperParams sizes(const Case& c) {
    HyperParams hp = controller::hparams_preset(c.preset);
    hp.obs_dim = c.obs_dim;
    hp.discrete_actions = c.discrete;
    hp.continuous_actions = c.continuous;
    if (c.image) {
        hp.image_width = 32;
        hp.image_height = 16;
        hp.image_channels = 3;
        hp.cnn_depth = 4;
    }
    return hp;
}

class Parity : public ::testing::TestWithParam<Case> {};

TEST_P(Parity, EigenControllerMatchesLibtorch) {
    const Case c = GetParam();
    const HyperParams hp = sizes(c);
    torch::manual_seed(3);
    detail::TorchModel m(hp);
    m.init(11);
    {
        // Trained weights have non-zero biases and scales away from 1: perturb every tensor so each term counts.
        torch::NoGradGuard ng;
        torch::Generator g = at::make_generator<at::CPUGeneratorImpl>(5);
        for (auto& p : m.parameters()) p.add_(torch::randn(p.sizes(), g) * 0.1);
    }
    const auto path = (std::filesystem::temp_directory_path() / (std::string("i2a_parity_") + c.name + ".safetensors")).string();
    m.to_weights(false).save(path);
    const auto weights = controller::Weights::load(path, hp);
    std::filesystem::remove(path);
    controller::ControllerOptions opt;
    opt.greedy = true;
    opt.latent_mode = true;
    opt.compute_value = true;
    opt.stop_threshold = 1.0f;  // p_stop is clamped below 1: the instruction stays in force
    for (controller::SimdPath kernels :
         {controller::SimdPath::portable, controller::SimdPath::avx2, controller::SimdPath::avx512}) {
        // Every path this processor runs (portable always does).
        if (!controller::simd_path_available(kernels, controller::Precision::fp32)) continue;
        const char* simd = controller::to_string(kernels);
        controller::ModelOptions mo;
        mo.simd = kernels;
        controller::Controller ctl(controller::Model::create(hp, weights, mo), opt);

        std::mt19937_64 rng(7);
        std::normal_distribution<float> nd(0.0f, 2.0f);
        std::uniform_int_distribution<int> px(0, 255);
        controller::Setpoint sp;
        std::vector<float> e(hp.embed_dim);
        for (auto& v : e) v = nd(rng) * 0.05f;
        ASSERT_TRUE(controller::make_setpoint(1, e.data(), e.size(), sp).ok());
        const torch::Tensor et = torch::from_blob(e.data(), {1, hp.embed_dim}).clone();

        torch::NoGradGuard ng;
        detail::RssmState prev = m.initial(1);
        double max_h = 0, max_stop = 0, max_value = 0, max_mean = 0;
        for (int t = 0; t < 14; ++t) {
            if (t == 7) {  // a reset: both start again from the zero state
                ctl.reset(0);
                prev = m.initial(1);
            }
            sp.active = t < 10 || t == 12;  // instruction, then the null embedding, then the instruction again
            std::vector<float> f(hp.obs_dim);
            for (auto& v : f) v = nd(rng);
            std::vector<std::uint8_t> img(static_cast<std::size_t>(hp.image_width) * hp.image_height * hp.image_channels);
            for (auto& v : img) v = static_cast<std::uint8_t>(px(rng));
            controller::Observation o;
            o.features = f.data();
            o.size = f.size();
            if (hp.has_image()) o.image = {img.data(), hp.image_width, hp.image_height, hp.image_channels};
            const controller::StepResult r = ctl.step(o, sp);
            ASSERT_TRUE(r.ok()) << controller::to_string(r.status);

            const torch::Tensor ft = torch::from_blob(f.data(), {1, hp.obs_dim}).clone();
            torch::Tensor it;
            if (hp.has_image()) {
                it = torch::from_blob(img.data(), {1, hp.image_height, hp.image_width, hp.image_channels}, torch::kUInt8)
                         .clone();
            }
            const torch::Tensor ehat = m.project(sp.active ? et : m.p("lang.null").unsqueeze(0));
            const detail::PostStep ps = m.observe_step(prev, ft, it, ehat, /*mode=*/true);
            const torch::Tensor feat = detail::TorchModel::features(ps.state);
            const torch::Tensor out = m.actor(feat);
            const double p_stop = torch::sigmoid(m.stop_logit(feat)).item<double>();
            const double value = detail::twohot_mean(m.value_logits(feat)).item<double>();

            const float* h = ctl.deter_state(0);
            const torch::Tensor ht = ps.state.h.contiguous();
            double num = 0, den = 0;
            for (int i = 0; i < hp.deter; ++i) {
                const double d = h[i] - ht.data_ptr<float>()[i];
                num += d * d;
                den += double(h[i]) * h[i];
            }
            max_h = std::max(max_h, std::sqrt(num / std::max(den, 1e-30)));
            const float* z = ctl.latent_state(0);
            const torch::Tensor zt = ps.state.z.contiguous();
            for (int i = 0; i < hp.latent_dim(); ++i) ASSERT_NEAR(z[i], zt.data_ptr<float>()[i], 1e-6) << "latent column " << i << " at step " << t;
            max_stop = std::max(max_stop, std::fabs(p_stop - r.p_stop));
            max_value = std::max(max_value, std::fabs(value - r.value) / std::max(1.0, std::fabs(value)));
            if (hp.discrete_actions > 0) {
                EXPECT_EQ(r.action.discrete, out.narrow(-1, 0, hp.discrete_actions).argmax(-1).item<int>()) << "step " << t;
            }
            for (int k = 0; k < hp.continuous_actions; ++k) {
                const double mean = std::tanh(out[0][hp.discrete_actions + k].item<double>());
                max_mean = std::max(max_mean, std::fabs(mean - r.action.continuous[k]));
            }
            // The next step's previous action is the one the controller chose.
            torch::Tensor a = torch::zeros({1, hp.action_input_dim()});
            if (hp.discrete_actions > 0) a[0][r.action.discrete] = 1.0f;
            for (int k = 0; k < hp.continuous_actions; ++k) a[0][hp.discrete_actions + k] = r.action.continuous[k];
            prev = {ps.state.h, ps.state.z, a, ehat};
        }
        // fp32 both sides; the kernels sum in another order than libtorch's GEMM.
        EXPECT_LT(max_h, 1e-5) << "simd " << simd;
        EXPECT_LT(max_stop, 1e-5) << "simd " << simd;
        EXPECT_LT(max_value, 1e-5) << "simd " << simd;
        EXPECT_LT(max_mean, 1e-5) << "simd " << simd;
        std::printf("%s simd=%s: |dh|/|h| %.2e, |dp_stop| %.2e, |dvalue| %.2e, |dtanh(mean)| %.2e\n", c.name, simd,
                    max_h, max_stop, max_value, max_mean);
    }
}

INSTANTIATE_TEST_SUITE_P(Presets, Parity,
                         ::testing::Values(Case{"tiny", "tiny", 14, 5, 0, false},
                                           Case{"tiny_image", "tiny", 6, 4, 0, true},
                                           Case{"size1m_both_actions", "size1m", 24, 6, 2, false}),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace i2a::trainer
