// A replay store without continuous actions (or with unlabelled steps) read each empty float field
// with memcpy into an empty vector's data(), a null pointer: undefined behaviour that
// UndefinedBehaviorSanitizer reports on the first seed of fuzz/corpus/replay_store/. The reader
// now copies nothing for an empty field. Under the ASan+UBSan check (scripts/dev checks) this
// test fails without the fix; in the normal build it checks the store reads back whole.
#include <gtest/gtest.h>

#include "i2a/trainer/replay.hpp"
#include "i2a_test/temp_dir.hpp"

namespace {

using namespace i2a::trainer;

TEST(FuzzRegression, ReplayStoreWithEmptyFloatFieldsReadsBack) {
    ReplayDims d;
    d.obs_dim = 2;
    d.discrete_actions = 3;  // no continuous action, no image
    d.embed_dim = 2;
    ReplayStore store(d, 4);
    Episode e;
    e.seed = 11;
    Track t;
    for (int k = 0; k < 2; ++k) {
        Step s;
        s.features = {0.5f * k, -1.f};
        s.discrete = k;
        s.first = k == 0;
        s.last = k == 1;
        s.labelled = k == 1;  // the first step has no embedding either
        if (s.labelled) s.embedding = {0.25f, 0.75f};
        s.instruction = s.labelled ? "go" : "";
        t.steps.push_back(s);
    }
    e.tracks.push_back(t);
    store.add(e);
    const i2a::test_support::TempDir dir("fuzz_replay");
    const std::string path = (dir.path() / "store.i2arep").string();
    store.save(path);

    const ReplayStore back = ReplayStore::load(path, 4, &d);
    ASSERT_EQ(back.size(), 1u);
    const Track& bt = back.episodes().front().tracks.at(0);
    ASSERT_EQ(bt.steps.size(), 2u);
    EXPECT_TRUE(bt.steps[0].continuous.empty());
    EXPECT_TRUE(bt.steps[0].embedding.empty());
    EXPECT_EQ(bt.steps[1].embedding, (std::vector<float>{0.25f, 0.75f}));
    EXPECT_EQ(bt.steps[1].features, (std::vector<float>{0.5f, -1.f}));
    EXPECT_EQ(bt.steps[1].discrete, 1);
}

}  // namespace
