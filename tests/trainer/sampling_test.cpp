// The trainer's window sampling: uniform over steps by default (the paper's), and with balance_labels every
// instruction's completed segments as often as any other's, however rare its label is in the store.
#include <gtest/gtest.h>

#include <random>

#include "i2a/core/error.hpp"
#include "trainer_impl.hpp"

namespace i2a::trainer {
namespace {

// 12 tracks of 40 steps. Segments of 4 steps complete at steps 9, 19, 29 and 39 of every track: "common"
// (embedding 1) everywhere except one segment of one track, which is "rare" (embedding 2): 47 against 1.
ReplayStore store_with_a_rare_label() {
    ReplayDims d;
    d.obs_dim = 2;
    d.discrete_actions = 3;
    d.embed_dim = 4;
    ReplayStore store(d, 64);
    for (int e = 0; e < 6; ++e) {
        Episode ep;
        for (std::uint32_t a = 0; a < 2; ++a) {
            Track t;
            t.agent = a;
            for (int k = 0; k < 40; ++k) {
                Step s;
                s.features = {float(k), float(a)};
                s.discrete = k % 3;
                s.first = k == 0;
                s.last = k == 39;
                if (k % 10 >= 6) {
                    const bool rare = e == 3 && a == 1 && k / 10 == 2;
                    s.labelled = true;
                    s.instruction = rare ? "rare" : "common";
                    s.embedding.assign(4, rare ? 2.0f : 1.0f);
                    s.complete = k % 10 == 9;
                }
                t.steps.push_back(std::move(s));
            }
            ep.tracks.push_back(std::move(t));
        }
        store.add(std::move(ep));
    }
    return store;
}

// Windows (of `batches` x B) holding the rare completion, and holding any completion.
std::pair<int, int> count_windows(const ReplayStore& store, double balanced, int batches) {
    const controller::HyperParams hp = controller::hparams_preset("tiny");
    std::mt19937_64 rng(7);
    int rare = 0, any = 0;
    for (int i = 0; i < batches; ++i) {
        const detail::Batch b = detail::sample_batch(store, hp, 16, 8, rng, balanced);
        for (std::int64_t j = 0; j < 16; ++j) {
            bool r = false, c = false;
            for (std::int64_t t = 0; t < 8; ++t) {
                if (b.complete[t][j].item<float>() > 0.5f) {
                    c = true;
                    r = r || b.embedding[t][j][0].item<float>() > 1.5f;
                }
            }
            rare += r;
            any += c;
        }
    }
    return {rare, any};
}

TEST(WindowSampling, BalancedWindowsGiveARareInstructionAsManyCompletionsAsACommonOne) {
    const ReplayStore store = store_with_a_rare_label();
    const int windows = 50 * 16;
    // Uniform windows (the default): the rare completion is in about 1 window of 60.
    const auto [rare_u, any_u] = count_windows(store, 0.0, 50);
    EXPECT_LT(rare_u, windows / 30) << rare_u;
    EXPECT_GT(any_u, windows / 2) << any_u;
    // Fully balanced: every window holds a completion, the rare one in about half of them.
    const auto [rare_b, any_b] = count_windows(store, 1.0, 50);
    EXPECT_EQ(any_b, windows);
    EXPECT_GT(rare_b, windows * 4 / 10) << rare_b;
    EXPECT_LT(rare_b, windows * 6 / 10) << rare_b;
    // Half balanced: in between.
    const auto [rare_h, any_h] = count_windows(store, 0.5, 50);
    (void)any_h;
    EXPECT_GT(rare_h, windows * 15 / 100) << rare_h;
    EXPECT_LT(rare_h, windows * 35 / 100) << rare_h;
}

TEST(WindowSampling, ABalancedShareOutsideZeroToOneIsRefused) {
    controller::HyperParams hp = controller::hparams_preset("tiny");
    hp.obs_dim = 2;
    hp.discrete_actions = 3;
    {
        TrainConfig ok;
        ok.balance_labels = 1.0;
        EXPECT_NO_THROW(Trainer(hp, ok, 1));
    }
    TrainConfig c;
    c.balance_labels = 1.5;
    try {
        Trainer t(hp, c, 1);
        ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("balance_labels"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace i2a::trainer
