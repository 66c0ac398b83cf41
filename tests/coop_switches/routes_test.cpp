// The in-process ChatRouter routes exactly as the DDS gateway's partitions do (chat_routes), for
// every chat mode: what the lock-step run proves about routing holds for the gateway's wiring.
#include <gtest/gtest.h>

#include "i2a/coop_switches/lockstep.hpp"
#include "i2a/planner_gateway/gateway.hpp"

namespace i2a::coop {
namespace {

using Mode = planner::ChatConfig::Mode;

TEST(CoopSwitchesChatRouter, MatchesTheGatewaysPartitions) {
    const std::vector<std::string> agents = {"a0", "a1", "a2", "a3", "a4"};
    for (const Mode mode : {Mode::Off, Mode::Decentralised, Mode::Centralised}) {
        for (const bool replies : {false, true}) {
            const planner::ChatConfig chat{mode, "pico", "a2", replies};
            ChatRouter router(chat, agents);
            for (std::size_t i = 0; i < agents.size(); ++i) {
                SCOPED_TRACE(std::string(planner::to_string(mode)) + (replies ? " with replies, " : ", ") + agents[i]);
                const planner::ChatRoutes r = planner::chat_routes(chat, agents, agents[i]);
                EXPECT_EQ(router.write_partitions(i), r.write_partitions);
                EXPECT_EQ(router.read_partitions(i), r.read_partitions);
                planner::EngineOptions o;
                router.configure(i, o);
                EXPECT_EQ(o.peers, r.peers);
                EXPECT_EQ(o.may_broadcast, r.may_broadcast);
                EXPECT_EQ(o.multi_agent, r.enabled);
                EXPECT_EQ(o.room, "pico");
            }
        }
    }
}

}  // namespace
}  // namespace i2a::coop
