// The kitchen's environment kind: its scenario params, and the environment, controllers and
// planners made from them.
#include "i2a/kitchen/kind.hpp"

#include "i2a/core/error.hpp"
#include "i2a/kitchen/controller.hpp"
#include "i2a/kitchen/environment.hpp"
#include "i2a/kitchen/planner.hpp"

namespace i2a::kitchen {

namespace {

KitchenConfig kitchen_config(const agent::EnvironmentSetup& s) {
    const agent::EnvironmentParams& p = s.params;
    p.expect_keys({"layout", "horizon", "image_width", "image_height", "random_start", "random_items", "text_state"});
    KitchenConfig c;
    c.layout = p.get_string("layout", c.layout);
    c.horizon = s.horizon > 0 ? s.horizon : static_cast<std::uint64_t>(p.get_int("horizon", 400, 1, 1000000));
    c.image_width = static_cast<std::uint32_t>(p.get_int("image_width", 0, 0, 1024));
    c.image_height = static_cast<std::uint32_t>(p.get_int("image_height", 0, 0, 1024));
    c.random_start = p.get_bool("random_start", false);
    c.random_items = p.get_bool("random_items", false);
    c.text_state = p.get_bool("text_state", true);
    c.seed = s.seed;
    if (s.agents.size() != 2) p.fail("", "the kitchen has two chefs: the scenario must name two agents");
    return c;
}

KitchenRole role_param(const planner::GatewayConfig& g, const std::string& self) {
    const auto role = g.planner.environment_params.find("role");
    if (role == g.planner.environment_params.end() || role->second == "auto") return KitchenRole::Auto;
    if (role->second == "cook") return KitchenRole::Cook;
    if (role->second == "server") return KitchenRole::Server;
    throw ConfigError(g.planner.source_file, 0, "agents." + self + ".planner.params.role",
                      "unknown role '" + role->second + "' (expected one of: auto, cook, server)");
}

}  // namespace

agent::EnvironmentKind environment_kind() {
    agent::EnvironmentKind k;
    k.name = "kitchen";
    k.description = "Overcooked-AI's cramped room for two chefs (examples/kitchen)";
    k.make = [](const agent::EnvironmentSetup& s) { return make_kitchen_environment(kitchen_config(s)); };
    k.make_controller = [](const agent::EnvironmentSetup& s, std::size_t i) {
        KitchenControllerConfig c;
        c.layout = kitchen_config(s).layout;
        c.seed = s.seed + i;
        return make_kitchen_controller(c);
    };
    k.make_planner = [](const agent::EnvironmentSetup& s, std::size_t i,
                        const planner::GatewayConfig& g) -> std::unique_ptr<planner::Planner> {
        KitchenPlannerConfig c;
        c.layout = kitchen_config(s).layout;
        c.self = s.agents[i];
        c.partner = s.agents[1 - i];
        c.chat =
            g.chat.mode == planner::ChatConfig::Mode::Centralised ? ChatMode::Centralised : ChatMode::Decentralised;
        c.hub = g.chat.hub;
        c.role = role_param(g, c.self);
        return std::make_unique<KitchenPlanner>(c);
    };
    return k;
}

}  // namespace i2a::kitchen
