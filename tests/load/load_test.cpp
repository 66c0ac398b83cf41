// Reliability: many agents' chat at 100 messages/s each and 32 agents' instructions and stop
// events over real DDS of the vendor under test, for a bounded time: nothing lost or duplicated
// (by sequence number), nothing out of order per sender. The figures (latency, RSS) are printed,
// never asserted; `bench_load` measures them for longer.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "i2a/middleware/backend_registry.hpp"
#include "load_bench.hpp"

namespace i2a::bench {
namespace {

std::string vendor() {
    const char* v = std::getenv("I2A_TEST_VENDOR");
    return v != nullptr && *v != '\0' ? v : "fastdds";
}

#define REQUIRE_VENDOR()                                                                         \
    do {                                                                                         \
        if (!mw::has_vendor(vendor())) {                                                         \
            if (std::getenv("CI") != nullptr) FAIL() << "CI must build " << vendor();            \
            GTEST_SKIP() << "vendor not compiled in";                                            \
        }                                                                                        \
    } while (0)

void expect_whole(const StreamFigures& f, const char* what) {
    EXPECT_GT(f.sent, 0u) << what;
    EXPECT_EQ(f.lost, 0u) << what;
    EXPECT_EQ(f.duplicated, 0u) << what;
    EXPECT_EQ(f.out_of_order, 0u) << what;
    EXPECT_EQ(f.received, f.sent) << what;
}

// Domains 231 (Fast DDS) and 232 (Cyclone DDS), shared with tests/guard, in partitions of its own.
TEST(Load, ChatInstructionsAndStopEventsOfManyAgentsArriveOnceEachWithNoLoss) {
    REQUIRE_VENDOR();
    LoadOptions o;
    o.vendor = vendor();
    o.domain = o.vendor == "cyclonedds" ? 232 : 231;
    o.room = "load-test-" + o.vendor;
    o.chat_agents = 8;
    o.chat_rate = 100.0;
    o.control_agents = 32;
    o.duration = std::chrono::seconds(5);
    const LoadReport r = run_load(o);
    ASSERT_TRUE(r.error.empty()) << r.error;
    std::printf("%s\n", load_report_json(r).c_str());
    expect_whole(r.chat, "chat");
    expect_whole(r.instructions, "instructions");
    expect_whole(r.stop_events, "stop events");
    EXPECT_GE(r.instructions.sent, o.control_agents) << "every agent got at least its first instruction";
    EXPECT_GT(r.rss_peak_kib, 0) << "RSS was sampled";
}

}  // namespace
}  // namespace i2a::bench
