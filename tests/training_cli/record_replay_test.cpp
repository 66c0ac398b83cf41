// Recording and replaying topics over real DDS: a store published by play_topics on one vendor is recorded by
// record_topics on either vendor and comes back step for step (observations, actions, rewards, flags, the
// instruction in force with its embedding, the completion at each stop event), paced by its stamps; a version
// 1 store (no stamps) still loads; bad options and files are refused naming what is wrong.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/trainer/record.hpp"
#include "i2a_test/temp_dir.hpp"

namespace i2a::trainer {
namespace {

using namespace std::chrono_literals;

ReplayDims dims() {
    ReplayDims d;
    d.obs_dim = 3;
    d.discrete_actions = 5;
    d.embed_dim = 8;
    return d;
}

// Two agents, `steps` steps; agent 0 follows "go left" over steps 1..3 (complete at 3), agent 1 none.
Episode episode(std::size_t steps, std::int64_t stamp0, std::uint64_t seed) {
    Episode e;
    e.seed = seed;
    for (std::uint32_t a = 0; a < 2; ++a) {
        Track t;
        t.agent = a;
        for (std::size_t k = 0; k < steps; ++k) {
            Step s;
            s.features = {float(k), float(a), 0.5f * float(seed)};
            s.discrete = static_cast<std::int32_t>((k + a) % 5);
            s.reward = 0.25f * float(k);
            s.first = k == 0;
            s.last = k + 1 == steps;
            s.terminal = s.last;
            s.p_stop = 0.01f * float(k);
            s.text = "step " + std::to_string(k);
            s.stamp_ns = stamp0 + static_cast<std::int64_t>(k) * 20'000'000;
            if (a == 0 && k >= 1 && k <= 3) {
                s.labelled = true;
                s.instruction = "go left";
                s.embedding.assign(8, 0.5f);
                s.complete = k == 3;
            }
            t.steps.push_back(std::move(s));
        }
        e.tracks.push_back(std::move(t));
    }
    return e;
}

int domain_for(const std::string& tag) { return static_cast<int>(30 + std::hash<std::string>{}(tag) % 150); }

void require(const std::string& vendor) {
    if (!mw::has_vendor(vendor)) {
        if (std::getenv("CI") != nullptr) FAIL() << "CI must build " << vendor;
        GTEST_SKIP() << vendor << " not compiled in";
    }
}

class RecordReplay : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(RecordReplay, AStorePlayedOnOneVendorIsRecordedBackStepForStep) {
    const auto [player_vendor, recorder_vendor] = GetParam();
    require(player_vendor);
    require(recorder_vendor);
    test_support::TempDir dir("record_replay");
    const int domain = domain_for(player_vendor + recorder_vendor + "store");
    ReplayStore original(dims(), 16);
    original.add(episode(6, 1'000'000'000'000, 11));
    original.add(episode(4, 1'000'200'000'000, 12));
    const std::string in = (dir.path() / "in.i2ar").string(), out = (dir.path() / "out.i2ar").string();
    original.save(in);

    RecordOptions ro;
    ro.transport.vendor = recorder_vendor;
    ro.transport.domain_id = domain;
    ro.agents = {"p0", "p1"};
    ro.dims = dims();
    ro.path = out;
    ro.seed = 11;
    ro.max_episodes = 2;
    ro.timeout = 60s;
    std::atomic<bool> recording{false};
    std::mutex log_mutex;
    std::string record_log;  // what the recorder said, for a failure's message
    ro.log = [&](const std::string& line) {
        if (line.rfind("recording", 0) == 0) recording = true;
        std::lock_guard<std::mutex> lock(log_mutex);
        record_log += line + "\n";
    };
    RecordStats rs;
    std::string record_error;
    std::thread recorder([&] {
        try {
            rs = record_topics(ro);
        } catch (const std::exception& e) {
            record_error = e.what();
        }
    });
    PlayOptions po;
    po.transport.vendor = player_vendor;
    po.transport.domain_id = domain;
    po.agents = {"p0", "p1"};
    po.path = in;
    po.rate = 4.0;
    po.wait_for_reader = 30s;
    while (!recording && record_error.empty()) std::this_thread::sleep_for(5ms);  // the readers exist
    const PlayStats ps = play_topics(po);
    recorder.join();
    ASSERT_EQ(record_error, "");
    EXPECT_EQ(ps.episodes, 2u);
    EXPECT_EQ(ps.steps, 10u);
    EXPECT_EQ(ps.observations, 20u);
    EXPECT_EQ(ps.actions, 20u);
    EXPECT_EQ(ps.instructions, 2u);
    EXPECT_EQ(ps.stop_events, 2u);
    EXPECT_EQ(ps.write_failures, 0u);
    EXPECT_EQ(rs.ended_by, "episodes") << record_log;
    EXPECT_EQ(rs.episodes, 2u);
    EXPECT_EQ(rs.incomplete_episodes, 0u);
    EXPECT_EQ(rs.missing_actions, 0u);
    EXPECT_EQ(rs.labelled_steps, 6u);
    EXPECT_EQ(rs.completed, 2u);

    const ReplayStore back = ReplayStore::load(out, 16, &original.dims());
    ASSERT_EQ(back.size(), 2u);
    for (std::size_t e = 0; e < 2; ++e) {
        const Episode& a = original.episodes()[e];
        const Episode& b = back.episodes()[e];
        EXPECT_EQ(b.seed, 11 + e);
        ASSERT_EQ(b.tracks.size(), 2u);
        for (std::size_t t = 0; t < 2; ++t) {
            ASSERT_EQ(b.tracks[t].steps.size(), a.tracks[t].steps.size());
            for (std::size_t k = 0; k < a.tracks[t].steps.size(); ++k) {
                SCOPED_TRACE("episode " + std::to_string(e) + " track " + std::to_string(t) + " step " +
                             std::to_string(k));
                const Step& x = a.tracks[t].steps[k];
                const Step& y = b.tracks[t].steps[k];
                EXPECT_EQ(y.features, x.features);
                EXPECT_EQ(y.discrete, x.discrete);
                EXPECT_EQ(y.reward, x.reward);
                EXPECT_EQ(y.first, x.first);
                EXPECT_EQ(y.last, x.last);
                EXPECT_EQ(y.text, x.text);
                EXPECT_EQ(y.labelled, x.labelled);
                EXPECT_EQ(y.complete, x.complete);
                EXPECT_EQ(y.instruction, x.instruction);
                EXPECT_EQ(y.embedding, x.embedding);
                EXPECT_FLOAT_EQ(y.p_stop, x.p_stop);
                EXPECT_GT(y.stamp_ns, 0);
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Vendors, RecordReplay,
                         ::testing::Values(std::make_pair(std::string("cyclonedds"), std::string("cyclonedds")),
                                           std::make_pair(std::string("fastdds"), std::string("fastdds")),
                                           std::make_pair(std::string("fastdds"), std::string("cyclonedds"))),
                         [](const auto& info) { return info.param.first + "_to_" + info.param.second; });

TEST(Replay, IsPacedByTheRecordedStampsScaledByTheRate) {
    require("cyclonedds");
    test_support::TempDir dir("replay_pace");
    ReplayStore s(dims(), 4);
    s.add(episode(6, 5'000'000'000, 1));  // 5 intervals of 20 ms = 100 ms recorded
    const std::string path = (dir.path() / "s.i2ar").string();
    s.save(path);
    PlayOptions po;
    po.transport.vendor = "cyclonedds";
    po.transport.domain_id = domain_for("pace");
    po.path = path;
    po.wait_for_reader = 0s;
    po.rate = 0.5;  // half speed: at least 200 ms
    const PlayStats slow = play_topics(po);
    EXPECT_GE(slow.seconds, 0.2);
    EXPECT_EQ(slow.steps, 6u);
}

TEST(Replay, RefusesBadOptionsAndFilesNamingThem) {
    test_support::TempDir dir("replay_bad");
    ReplayStore s(dims(), 4);
    Episode e = episode(3, 0, 1);  // no stamps
    s.add(e);
    const std::string path = (dir.path() / "s.i2ar").string();
    s.save(path);
    PlayOptions po;
    po.transport.vendor = mw::compiled_vendors().front();
    po.path = path;
    po.wait_for_reader = 0s;
    try {
        (void)play_topics(po);
        FAIL() << "unstamped store played at rate 1 without a period";
    } catch (const ConfigError& x) {
        EXPECT_NE(std::string(x.what()).find("'period'"), std::string::npos) << x.what();
    }
    po.agents = {"only_one"};
    po.period = 1ms;
    try {
        (void)play_topics(po);
        FAIL() << "two tracks published as one agent";
    } catch (const ConfigError& x) {
        EXPECT_NE(std::string(x.what()).find("tracks of 2 agents; 1 agent ids given"), std::string::npos) << x.what();
    }
    po.rate = -1;
    EXPECT_THROW((void)play_topics(po), ConfigError);
    // A truncated file: the reader names it and the offset.
    std::ifstream f(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::string cut = (dir.path() / "cut.i2ar").string();
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 7);
    po.rate = 1;
    po.agents.clear();
    po.path = cut;
    try {
        (void)play_topics(po);
        FAIL() << "truncated file played";
    } catch (const Error& x) {
        EXPECT_NE(std::string(x.what()).find(cut + ": offset"), std::string::npos) << x.what();
        EXPECT_NE(std::string(x.what()).find("truncated"), std::string::npos) << x.what();
    }
}

TEST(Record, RefusesAnExistingFileUnlessAppendingAndOtherDims) {
    test_support::TempDir dir("record_bad");
    const std::string path = (dir.path() / "s.i2ar").string();
    ReplayStore s(dims(), 4);
    s.add(episode(3, 1, 1));
    s.save(path);
    RecordOptions ro;
    ro.transport.vendor = mw::compiled_vendors().front();
    ro.transport.domain_id = domain_for("record_bad");
    ro.agents = {"p0", "p1"};
    ro.dims = dims();
    ro.path = path;
    ro.timeout = 1ms;
    try {
        (void)record_topics(ro);
        FAIL() << "overwrote an existing store";
    } catch (const ConfigError& x) {
        EXPECT_NE(std::string(x.what()).find(path + ": 'out': the file exists"), std::string::npos) << x.what();
    }
    ro.append = true;
    const RecordStats st = record_topics(ro);  // the positive path: the kept episode stays
    EXPECT_EQ(st.ended_by, "timeout");
    EXPECT_EQ(st.store_episodes, 1u);
    ro.dims.obs_dim = 4;
    try {
        (void)record_topics(ro);
        FAIL() << "appended to a store of other dims";
    } catch (const Error& x) {
        EXPECT_NE(std::string(x.what()).find("obs_dim is 3 but the store expects 4"), std::string::npos) << x.what();
    }
}

// A version 1 file, written byte by byte as trainer/README.md describes it, still loads (stamps 0).
TEST(ReplayFormat, Version1FilesStillLoadAndCannotBeAppendedTo) {
    test_support::TempDir dir("replay_v1");
    std::string body;
    auto put = [&body](const void* p, std::size_t n) { body.append(static_cast<const char*>(p), n); };
    const std::uint64_t id = 7, seed = 3;
    const std::uint32_t tracks = 1, agent = 0, steps = 1, nil = 0;
    const std::uint8_t annotated = 0, flags = 1 | 2;
    const float f[3] = {1, 2, 3}, reward = 0.5f, p_stop = 0.f;
    const std::int32_t discrete = 2, subtask = -1;
    put(&id, 8), put(&seed, 8), put(&tracks, 4), put(&agent, 4), put(&annotated, 1), put(&steps, 4);
    put(f, 12), put(&discrete, 4), put(&reward, 4), put(&p_stop, 4), put(&flags, 1), put(&subtask, 4);
    put(&nil, 4), put(&nil, 4);
    std::uint32_t h = 2166136261u;
    for (unsigned char c : body) h = (h ^ c) * 16777619u;
    std::string file = "I2AREPLY";
    const std::uint32_t version = 1, d[7] = {3, 0, 0, 0, 5, 0, 8}, tag = 0x53495045;
    const std::uint64_t len = body.size();
    file.append(reinterpret_cast<const char*>(&version), 4);
    file.append(reinterpret_cast<const char*>(d), 28);
    file.append(reinterpret_cast<const char*>(&tag), 4);
    file.append(reinterpret_cast<const char*>(&len), 8);
    file += body;
    file.append(reinterpret_cast<const char*>(&h), 4);
    const std::string path = dir.write("v1.i2ar", file);
    const ReplayStore s = ReplayStore::load(path);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s.episodes()[0].tracks[0].steps[0].features, (std::vector<float>{1, 2, 3}));
    EXPECT_EQ(s.episodes()[0].tracks[0].steps[0].stamp_ns, 0);
    try {
        ReplayWriter w(path, dims());
        FAIL() << "appended version 2 records to a version 1 file";
    } catch (const Error& x) {
        EXPECT_NE(std::string(x.what()).find("format version 1 cannot be appended to"), std::string::npos) << x.what();
    }
    // Saving converts it: the new file is version 2 and reads back the same.
    const std::string v2 = (dir.path() / "v2.i2ar").string();
    s.save(v2);
    EXPECT_EQ(ReplayStore::load(v2).episodes()[0].tracks[0].steps[0].discrete, 2);
}

}  // namespace
}  // namespace i2a::trainer
