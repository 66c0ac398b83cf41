// bf16 and int8 weights stay close to fp32 and choose the same greedy actions, on every path; the AVX2 and AVX-512
// kernels agree with the portable ones.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <set>
#include <tuple>

#include "i2a/controller/controller.hpp"
#include "kernels.hpp"
#include "model_impl.hpp"
#include "reference_model.hpp"
#include "simd_paths.hpp"
#include "test_support.hpp"

namespace i2a::controller::test {
namespace {

// Tolerances stated in controller/README.md: normalised error of h_t after one step and |delta p_stop|.
struct Tolerance {
    Precision precision;
    double h_error;
    double p_stop;
    double same_latents;  ///< share of the inputs away from ties whose latent modes all equal fp32's
};

class ReducedPrecision : public ::testing::TestWithParam<std::tuple<Tolerance, SimdPath>> {};

// A fixed test set: 96 agents, one step each from a fresh episode with an instruction, greedy actions and
// latent modes. Outputs are compared where fp32 is not at a decision boundary: the plain-loop reference (equal
// to fp32 within 1e-6) gives each input's action-logit margin and latent-probability margins, and inputs
// within 0.1 of an action tie or 0.02 of a latent tie are left out (any precision may flip a tie).
// A latent whose mode still flips (the confident posterior amplifies logit errors) moves p_stop by up to ~0.1
// through the heads' z input: that is a discrete choice, not an error of the arithmetic, so p_stop is compared
// where every latent mode equals fp32's, and the share of such inputs is checked on its own.
TEST_P(ReducedPrecision, CloseToFp32AndSameGreedyActions) {
    const auto [tol, path] = GetParam();
    I2A_REQUIRE_PATH(path, Precision::fp32);
    I2A_REQUIRE_PATH(path, tol.precision);
    const HyperParams hp = sizes("size1m", 32, 8, 0);
    Weights w = perturbed_weights(hp, 21);
    for (float& v : w.at("rssm.post.out.weight").data) v *= 12.0f;  // trained-like confident posteriors
    for (float& v : w.at("actor.out.weight").data) v *= 4.0f;
    ControllerOptions co;
    co.greedy = true;
    co.latent_mode = true;
    co.stop_threshold = 1.0f;
    constexpr int n = 96;
    const ModelOptions full{Precision::fp32, path}, reduced{tol.precision, path};
    Controller a(Model::create(hp, w, full), co, n);
    Controller b(Model::create(hp, w, reduced), co, n);
    const auto obs = observations(hp.obs_dim, n, 5);
    std::vector<Observation> views;
    std::vector<Setpoint> sps;
    for (int i = 0; i < n; ++i) {
        views.push_back(view(obs[i]));
        sps.push_back(instruction(1, hp.embed_dim, 100 + i));
    }
    std::vector<StepResult> ra(n), rb(n);
    ASSERT_EQ(a.step_batch(views.data(), sps.data(), ra.data(), n), StepStatus::ok);
    ASSERT_EQ(b.step_batch(views.data(), sps.data(), rb.data(), n), StepStatus::ok);
    double worst_h = 0.0, worst_p = 0.0;
    int kept = 0, same = 0, same_latents = 0;
    std::set<int> distinct;
    for (int i = 0; i < n; ++i) {
        worst_h = std::max(worst_h, normalised_error(b.deter_state(i), a.deter_state(i), hp.deter));
        ReferenceModel ref(hp, w);
        const auto out = ref.step(obs[i], nullptr, sps[i].embedding.data());
        ASSERT_EQ(out.action, ra[i].action.discrete) << "fp32 and the reference disagree";
        std::vector<double> logits(out.actor.begin(), out.actor.begin() + hp.discrete_actions);
        std::sort(logits.rbegin(), logits.rend());
        double latent_margin = 1.0;
        for (int s = 0; s < hp.stoch; ++s) {
            std::vector<double> p(out.post_probs.begin() + s * hp.classes,
                                  out.post_probs.begin() + (s + 1) * hp.classes);
            std::sort(p.rbegin(), p.rend());
            latent_margin = std::min(latent_margin, p[0] - p[1]);
        }
        if (logits[0] - logits[1] < 0.1 || latent_margin < 0.02) continue;
        ++kept;
        if (std::memcmp(a.latent_state(i), b.latent_state(i), sizeof(float) * hp.latent_dim()) == 0) {
            ++same_latents;
            worst_p = std::max(worst_p, static_cast<double>(std::fabs(ra[i].p_stop - rb[i].p_stop)));
        }
        same += ra[i].action.discrete == rb[i].action.discrete;
        distinct.insert(ra[i].action.discrete);
    }
    std::printf(
        "%s on %s: worst normalised h error %.2e, worst |p_stop delta| %.2e, %d of %d inputs away from ties, %d of "
        "them with fp32's latent modes\n",
        to_string(tol.precision), to_string(path), worst_h, worst_p, kept, n, same_latents);
    EXPECT_GE(kept, n / 2) << "too few inputs away from ties";
    EXPECT_GE(same_latents, tol.same_latents * kept) << "latent modes differing from fp32 too often";
    EXPECT_GE(distinct.size(), 3u) << "the test set should exercise several actions";
    EXPECT_LT(worst_h, tol.h_error);
    EXPECT_LT(worst_p, tol.p_stop);
    EXPECT_EQ(same, kept) << "greedy actions differing from fp32: " << kept - same;
}

INSTANTIATE_TEST_SUITE_P(Precisions, ReducedPrecision,
                         ::testing::Combine(::testing::Values(Tolerance{Precision::bf16, 2e-2, 3e-2, 0.9},
                                                              Tolerance{Precision::int8, 5e-2, 5e-2, 0.7}),
                                            ::testing::ValuesIn(all_paths())),
                         [](const auto& p) {
                             return std::string(to_string(std::get<0>(p.param).precision)) + "_" +
                                    to_string(std::get<1>(p.param));
                         });

// The SIMD paths, each against the portable one.
class Kernels : public ::testing::TestWithParam<SimdPath> {};

INSTANTIATE_TEST_SUITE_P(Paths, Kernels, ::testing::Values(SimdPath::avx2, SimdPath::avx512), path_name);

// Each precision's kernel against its portable kernel on odd shapes and batches (padding, masks, every register
// blocking of 1..8 items, the batch > 8 path, blocks that start at an odd half, panels longer than the prefetch
// distance), with the weights marked as streamed from memory and as cache-resident. int8 accumulates exactly in both;
// fp32/bf16 differ only in summation order.
TEST_P(Kernels, SimdMatchesPortable) {
    const SimdPath path = GetParam();
    I2A_REQUIRE_PATH(path, Precision::fp32);
    std::mt19937_64 gen(3);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    for (Precision p : {Precision::fp32, Precision::bf16, Precision::int8}) {
        if (!runs_here(path, p)) continue;
        for (auto [rows, cols, batch] :
             {std::tuple{1, 1, 1}, std::tuple{17, 3, 2}, std::tuple{33, 130, 5}, std::tuple{200, 77, 8},
              std::tuple{48, 300, 11}, std::tuple{129, 64, 20}, std::tuple{20, 2500, 3}, std::tuple{72, 131, 4},
              std::tuple{136, 129, 6}, std::tuple{9, 40, 7}, std::tuple{264, 65, 1}, std::tuple{56, 257, 2},
              std::tuple{264, 700, 3}, std::tuple{520, 96, 1}}) {
            std::vector<float> wt(static_cast<std::size_t>(rows) * cols), bias(rows),
                x(static_cast<std::size_t>(batch) * cols);
            for (auto& v : wt) v = nd(gen);
            for (auto& v : bias) v = nd(gen);
            for (auto& v : x) v = nd(gen);
            std::vector<float> y[2], scales[2], y_cached;
            std::vector<std::uint32_t> words[2];
            for (int simd = 0; simd < 2; ++simd) {
                detail::PackedMatrix m(wt.data(), rows, cols, cols, bias.data(), p,
                                       simd == 1 ? path : SimdPath::portable);
                // One guard word after the activations of every item: the conversion writes only its own words.
                const std::size_t xs = m.ksteps() + 1;
                words[simd].assign(batch * xs, 0xdeadbeefu);
                scales[simd].assign(static_cast<std::size_t>(batch) * m.scale_stride(), 0.0f);
                // Outputs beyond `rows` in each item's stride must stay untouched (masked stores).
                y[simd].assign(static_cast<std::size_t>(batch) * (rows + 3), 7.0f);
                m.prepare(x.data(), cols, batch, words[simd].data(), xs, scales[simd].data());
                m.multiply(words[simd].data(), xs, scales[simd].data(), batch, y[simd].data(), rows + 3);
                if (simd == 1) {
                    // Weights marked as cache-resident (the kernels may then prefetch differently): the same result.
                    m.set_cached(true);
                    y_cached.assign(y[1].size(), 7.0f);
                    m.multiply(words[1].data(), xs, scales[1].data(), batch, y_cached.data(), rows + 3);
                }
            }
            const std::string what = std::string(to_string(p)) + " " + to_string(path) + " " + std::to_string(rows) +
                                     "x" + std::to_string(cols) + " batch " + std::to_string(batch);
            // Both conversions produce the same activation words and scales (int8: the same quantisation).
            EXPECT_EQ(words[1], words[0]) << what;
            EXPECT_EQ(scales[1], scales[0]) << what;
            EXPECT_LT(normalised_error(y[1], y[0], y[0].size()), 1e-6) << what;
            EXPECT_EQ(y_cached, y[1]) << what;
            for (int b = 0; b < batch; ++b)
                for (int k = 0; k < 3; ++k) EXPECT_EQ(y[1][b * (rows + 3) + rows + k], 7.0f) << what;
        }
    }
}

// Every register blocking adds a row's products in the same order: an item's outputs are bit for bit the same
// whether it is multiplied alone or with up to 11 others (a batch must equal separate controllers exactly).
TEST_P(Kernels, BatchDoesNotChangeAnItemsResult) {
    const SimdPath path = GetParam();
    I2A_REQUIRE_PATH(path, Precision::fp32);
    std::mt19937_64 gen(8);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    constexpr int rows = 200, cols = 301, most = 12;  // 25 halves: every block size and a masked tail
    std::vector<float> wt(static_cast<std::size_t>(rows) * cols), bias(rows), x(static_cast<std::size_t>(most) * cols);
    for (auto& v : wt) v = nd(gen);
    for (auto& v : bias) v = nd(gen);
    for (auto& v : x) v = nd(gen);
    for (Precision p : {Precision::fp32, Precision::bf16, Precision::int8}) {
        if (!runs_here(path, p)) continue;
        detail::PackedMatrix m(wt.data(), rows, cols, cols, bias.data(), p, path);
        std::vector<std::uint32_t> words(static_cast<std::size_t>(most) * m.ksteps());
        std::vector<float> scales(static_cast<std::size_t>(most) * m.scale_stride());
        m.prepare(x.data(), cols, most, words.data(), m.ksteps(), scales.data());
        std::vector<float> alone(static_cast<std::size_t>(most) * rows);
        for (int b = 0; b < most; ++b) {
            m.multiply(words.data() + b * m.ksteps(), m.ksteps(), scales.data() + b * m.scale_stride(), 1,
                       alone.data() + b * rows, rows);
        }
        // Batches of cache-resident weights (prefetched differently at one or two items) against single items of
        // streamed ones, and the other way round.
        for (bool cached : {true, false}) {
            m.set_cached(cached);
            for (int batch = cached ? 1 : 2; batch <= most; ++batch) {
                std::vector<float> y(static_cast<std::size_t>(batch) * rows);
                m.multiply(words.data(), m.ksteps(), scales.data(), batch, y.data(), rows);
                EXPECT_EQ(std::memcmp(y.data(), alone.data(), y.size() * sizeof(float)), 0)
                    << to_string(p) << " " << to_string(path) << " batch " << batch << (cached ? " cached" : "");
            }
        }
    }
}

// The one-hot column sums (the latents' columns) of each precision: SIMD against portable, on odd row counts,
// more than 128 rows (several chunks), absent latents (-1), a shared bias as the base, and in place.
TEST_P(Kernels, OneHotColumnsSimdMatchesPortable) {
    const SimdPath path = GetParam();
    I2A_REQUIRE_PATH(path, Precision::fp32);
    std::mt19937_64 gen(6);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    for (Precision p : {Precision::fp32, Precision::bf16, Precision::int8}) {
        if (!runs_here(path, p)) continue;
        for (int rows : {1, 17, 200, 300}) {
            constexpr int cols = 24, count = 6, batch = 3;
            std::vector<float> wt(static_cast<std::size_t>(rows) * cols), bias(rows);
            for (auto& v : wt) v = nd(gen);
            for (auto& v : bias) v = nd(gen);
            std::vector<std::int32_t> idx(batch * count);
            for (int i = 0; i < batch * count; ++i) idx[i] = i % 5 == 4 ? -1 : static_cast<std::int32_t>(gen() % cols);
            std::vector<float> y[2], in_place[2];
            for (int simd = 0; simd < 2; ++simd) {
                const detail::OneHotColumns c(wt.data(), rows, cols, cols, p, simd == 1 ? path : SimdPath::portable);
                y[simd].assign(static_cast<std::size_t>(batch) * (rows + 2), 7.0f);
                c.gather(idx.data(), count, count, batch, bias.data(), 0, y[simd].data(), rows + 2);
                in_place[simd] = y[simd];
                c.gather(idx.data(), count, count, batch, in_place[simd].data(), rows + 2, in_place[simd].data(),
                         rows + 2);
            }
            std::vector<double> ref(y[0].size(), 7.0);
            for (int b = 0; b < batch; ++b)
                for (int r = 0; r < rows; ++r) {
                    ref[b * (rows + 2) + r] = bias[r];
                    for (int s = 0; s < count; ++s) {
                        const int j = idx[b * count + s];
                        if (j >= 0) ref[b * (rows + 2) + r] += wt[static_cast<std::size_t>(r) * cols + j];
                    }
                }
            const std::string what =
                std::string(to_string(p)) + " " + to_string(path) + " rows " + std::to_string(rows);
            EXPECT_LT(normalised_error(y[1], y[0], y[0].size()), 1e-6) << what;
            EXPECT_LT(normalised_error(in_place[1], in_place[0], y[0].size()), 1e-6) << what;
            EXPECT_LT(normalised_error(y[0], ref, y[0].size()), p == Precision::fp32 ? 1e-6 : 3e-2) << what;
            for (int b = 0; b < batch; ++b)
                for (int k = 0; k < 2; ++k) EXPECT_EQ(y[1][b * (rows + 2) + rows + k], 7.0f) << what;
        }
    }
}

// A model marks its matrices as cache-resident when a step's weights are at most 32 MiB (the avx2 fp32 kernel
// prefetches for one item only then): size25m's int8 weights (15 MB per step) are, its fp32 ones (56 MB) are not.
TEST(ModelPacking, MarksCacheResidentWeights) {
    const HyperParams hp = sizes("size25m");
    const Weights w = Weights::random(hp, 2);
    for (Precision p : {Precision::int8, Precision::fp32}) {
        const auto model = Model::create(hp, w, ModelOptions{p, SimdPath::portable});
        const Model::Impl& m = model->impl();
        const bool expected = p == Precision::int8;
        ASSERT_EQ(model->step_weight_bytes(false) <= (std::size_t{32} << 20), expected) << to_string(p);
        for (const detail::PackedMatrix* mat : {&m.dynin[0].matrix, &m.dynhid.shared, &m.dyngru.blocks.back(),
                                                &m.post0.matrix, &m.actor_out.matrix}) {
            EXPECT_EQ(mat->view().cached, expected) << to_string(p);
        }
        // The instruction layers are not a step's: they keep the default.
        EXPECT_FALSE(m.instr.hid.view().cached) << to_string(p);
    }
}

// The SIMD element-wise ops (polynomial exp and log, reciprocal by Newton step, in-vector group reductions)
// against the Eigen ones on the shapes the presets use and on awkward ones.
TEST_P(Kernels, ElementwiseSimdMatchesEigen) {
    const SimdPath path = GetParam();
    I2A_REQUIRE_PATH(path, Precision::fp32);
    const HyperParams hp = sizes("tiny");
    const Weights w = perturbed_weights(hp, 1);
    const auto simd = Model::create(hp, w, ModelOptions{Precision::fp32, path});
    const auto plain = Model::create(hp, w, ModelOptions{Precision::fp32, SimdPath::portable});
    const Model::Impl &a = simd->impl(), &b = plain->impl();
    std::mt19937_64 gen(5);
    std::normal_distribution<float> nd(0.0f, 3.0f);
    auto random = [&](std::size_t n, float scale) {
        std::vector<float> v(n);
        for (auto& x : v) x = nd(gen) * scale;
        return v;
    };
    for (int classes : {2, 3, 4, 8, 16, 24, 32, 64, 192}) {
        for (int groups : {1, 5, 32}) {
            std::vector<float> x = random(static_cast<std::size_t>(groups) * classes, classes == 16 ? 30.0f : 1.0f),
                               y = x;
            a.softmax_mix(x.data(), groups, classes, 0.01f);
            b.softmax_mix(y.data(), groups, classes, 0.01f);
            EXPECT_LT(normalised_error(x, y, x.size()), 1e-6) << "softmax " << groups << " x " << classes;
        }
    }
    std::vector<float> v = random(77, 1.0f);
    for (float special : {0.0f, -0.0f, 1e-30f, -3e-8f, 6e-8f, 1e-3f, 0.5f, -1.0f, 1e4f, -3e38f, 3.4e38f})
        v.push_back(special);
    for (std::size_t i = 0; i < 40; ++i) v.push_back(std::ldexp(nd(gen), static_cast<int>(i) - 20));
    std::vector<float> sa(v.size()), sb(v.size());
    a.symlog(v.data(), sa.data(), static_cast<int>(v.size()));
    b.symlog(v.data(), sb.data(), static_cast<int>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
        EXPECT_NEAR(sa[i], sb[i], 2e-7f * std::fabs(sb[i])) << "symlog(" << v[i] << ")";
    }
    for (int n : {1, 7, 17, 64, 256, 1000}) {
        const std::vector<float> gates = random(3 * static_cast<std::size_t>(n), 1.0f), h = random(n, 0.3f);
        std::vector<float> ga(n), gb(n);
        a.gru(gates.data(), h.data(), ga.data(), n);
        b.gru(gates.data(), h.data(), gb.data(), n);
        EXPECT_LT(normalised_error(ga, gb, n), 1e-6) << "gru " << n;
        for (int rows : {1, 7, 19}) {  // rows of n values, 3 apart: a row must not depend on its neighbours
            std::vector<float> na = random(static_cast<std::size_t>(rows) * (n + 3), 10.0f), nb = na;
            const std::vector<float> scale = random(n, 0.3f);
            a.norm_silu(na.data(), n + 3, rows, n, scale.data(), 1e-4f);
            b.norm_silu(nb.data(), n + 3, rows, n, scale.data(), 1e-4f);
            EXPECT_LT(normalised_error(na, nb, na.size()), 1e-6) << "norm_silu " << rows << " x " << n;
            for (int r = 0; r < rows; ++r)
                for (int k = 0; k < 3; ++k) EXPECT_EQ(na[r * (n + 3) + n + k], nb[r * (n + 3) + n + k]);
        }
    }
}

// Quantised products stay within the error their storage implies, on every path.
class Quantisation : public ::testing::TestWithParam<SimdPath> {};

INSTANTIATE_TEST_SUITE_P(Paths, Quantisation, ::testing::ValuesIn(all_paths()), path_name);

TEST_P(Quantisation, ErrorWithinWhatTheStorageImplies) {
    const SimdPath path = GetParam();
    std::mt19937_64 gen(4);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    const int rows = 64, cols = 512;
    std::vector<float> wt(static_cast<std::size_t>(rows) * cols), x(cols);
    for (auto& v : wt) v = nd(gen);
    for (auto& v : x) v = nd(gen);
    std::vector<double> ref(rows);
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) ref[r] += static_cast<double>(wt[static_cast<std::size_t>(r) * cols + c]) * x[c];
    for (auto [p, limit] : {std::pair{Precision::bf16, 1e-2}, std::pair{Precision::int8, 3e-2}}) {
        if (!runs_here(path, p)) continue;
        const detail::PackedMatrix m(wt.data(), rows, cols, cols, nullptr, p, path);
        std::vector<std::uint32_t> words(m.ksteps());
        std::vector<float> scales(m.scale_stride()), y(rows);
        m.prepare(x.data(), cols, 1, words.data(), m.ksteps(), scales.data());
        m.multiply(words.data(), m.ksteps(), scales.data(), 1, y.data(), rows);
        EXPECT_LT(normalised_error(y, ref, rows), limit) << to_string(p);
        EXPECT_GT(normalised_error(y, ref, rows), 1e-5) << to_string(p) << " should not be exact";
    }
}

}  // namespace
}  // namespace i2a::controller::test
