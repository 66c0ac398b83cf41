// How each example environment is made from a scenario's `environment.params` and agent list.
#include "environments.hpp"

#include "i2a/coop_switches/controller.hpp"
#include "i2a/coop_switches/environment.hpp"
#include "i2a/coop_switches/planner.hpp"
#include "i2a/core/error.hpp"
#include "i2a/kitchen/kind.hpp"

namespace i2a::cli {

namespace {

// environment: {kind: coop_switches, params: {horizon: 120, patience: 40, planner_wait_steps: 2}}
// The agents are the scenario's; their ids name them in the text state, as the chat does.
coop::CoopSwitchesConfig coop_config(const agent::EnvironmentSetup& s) {
    const agent::EnvironmentParams& p = s.params;
    p.expect_keys({"horizon", "wait_steps", "hold_steps", "patience", "sidestep_after", "planner_wait_steps",
                   "max_message_chars"});
    if (s.agents.size() < coop::min_agents || s.agents.size() > coop::max_agents) {
        p.fail("", "coop_switches takes " + std::to_string(coop::min_agents) + " to " +
                       std::to_string(coop::max_agents) + " agents; the scenario names " +
                       std::to_string(s.agents.size()));
    }
    coop::CoopSwitchesConfig c;
    c.agents = s.agents.size();
    c.agent_ids = s.agents;
    c.seed = s.seed;
    c.horizon = s.horizon > 0 ? s.horizon : static_cast<std::uint64_t>(p.get_int("horizon", 0, 0, 1000000));
    try {
        coop::check_config(c);
    } catch (const ConfigError& e) {
        p.fail("", std::string("the agents do not suit the puzzle: ") + e.what());
    }
    return c;
}

coop::CoopControllerConfig coop_controller_config(const agent::EnvironmentParams& p) {
    coop::CoopControllerConfig c;
    c.wait_steps = static_cast<std::uint32_t>(p.get_int("wait_steps", c.wait_steps, 1, 1000));
    c.hold_steps = static_cast<std::uint32_t>(p.get_int("hold_steps", c.hold_steps, 0, 1000000));
    c.patience = static_cast<std::uint32_t>(p.get_int("patience", c.patience, 0, 1000000));
    c.sidestep_after = static_cast<std::uint32_t>(p.get_int("sidestep_after", c.sidestep_after, 1, 1000));
    return c;
}

agent::EnvironmentKind coop_kind() {
    agent::EnvironmentKind k;
    k.name = "coop_switches";
    k.description = "N agents (2..32) on N switches open a door, then all reach the exit room (examples/coop_switches)";
    k.make = [](const agent::EnvironmentSetup& s) { return coop::make_coop_switches(coop_config(s)); };
    k.make_controller = [](const agent::EnvironmentSetup& s, std::size_t) {
        return coop::make_coop_controller(coop_controller_config(s.params));
    };
    k.make_planner = [](const agent::EnvironmentSetup& s, std::size_t i,
                        const planner::GatewayConfig& g) -> std::unique_ptr<planner::Planner> {
        const agent::EnvironmentParams& p = s.params;
        coop::CoopPlannerConfig c;
        c.agent_id = s.agents[i];
        c.agent_index = i;
        c.agents = coop::agent_names(coop_config(s));
        c.chat = g.chat.mode;
        c.hub = g.chat.hub;
        c.wait_steps = static_cast<std::uint32_t>(p.get_int("planner_wait_steps", c.wait_steps, 1, 1000));
        c.max_message_chars = static_cast<std::size_t>(
            p.get_int("max_message_chars", static_cast<std::int64_t>(c.max_message_chars), 1, 1000000));
        if (!g.planner.environment_params.empty()) {
            throw ConfigError(g.planner.source_file, 0,
                              "agents." + c.agent_id + ".planner.params." + g.planner.environment_params.begin()->first,
                              "the coop_switches planner takes no params of its own (set planner_wait_steps and "
                              "max_message_chars in environment.params)");
        }
        return coop::make_coop_planner(c);
    };
    return k;
}

}  // namespace

agent::EnvironmentRegistry environments() {
    agent::EnvironmentRegistry r = agent::EnvironmentRegistry::builtin();
    r.add(kitchen::environment_kind());
    r.add(coop_kind());
    return r;
}

}  // namespace i2a::cli
