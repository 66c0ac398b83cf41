// The agent runtime's YAML: `environment`, `run`, and the runtime's keys of each `agents[i]`
// (vendor, controller kind, planning, gateway, stop). The other sections are read by their own
// components' loaders (transport and qos: the middleware; planner and chat: the planner gateway;
// controller: the controller), all from the same file.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>

#include "i2a/agent/scenario.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/planner_gateway/factory.hpp"
#include "yaml_node.hpp"

namespace i2a::agent {

namespace {

std::chrono::nanoseconds duration(const yaml::Node& n, bool allow_zero) {
    const auto d = n.as_duration();
    if (!d) n.fail("must be a finite duration");
    if (!allow_zero && d->count() <= 0) n.fail("must be positive");
    if (d->count() < 0) n.fail("must not be negative");
    return *d;
}

RunSettings parse_run(const yaml::Node& r) {
    RunSettings run;
    if (!r.defined()) return run;
    r.expect_keys({"mode", "control_period", "deadline", "max_hold", "episodes", "horizon", "seed", "planning",
                   "start_timeout", "observers"});
    if (r.has("mode")) run.mode = static_cast<StepMode>(r["mode"].as_choice({"lockstep", "realtime"}));
    if (r.has("control_period")) run.control_period = duration(r["control_period"], true);
    if (r.has("deadline")) run.deadline = duration(r["deadline"], false);
    if (r.has("max_hold")) run.max_hold = duration(r["max_hold"], false);
    if (r.has("start_timeout")) run.start_timeout = duration(r["start_timeout"], false);
    if (r.has("observers")) run.observers = static_cast<std::uint32_t>(r["observers"].as_int(0, 64));
    if (r.has("episodes")) run.episodes = static_cast<std::uint64_t>(r["episodes"].as_int(1, 1000000));
    if (r.has("horizon")) run.horizon = static_cast<std::uint64_t>(r["horizon"].as_int(0, 100000000));
    if (r.has("seed")) run.seed = static_cast<std::uint64_t>(r["seed"].as_int(0, INT64_MAX));
    if (r.has("planning")) run.planning = static_cast<PlanningMode>(r["planning"].as_choice({"online", "offline"}));
    if (run.mode == StepMode::RealTime && run.control_period.count() <= 0) {
        (r.has("control_period") ? r["control_period"] : r["mode"]).fail("real-time mode needs a positive control_period");
    }
    return run;
}

StopGating parse_stop(const yaml::Node& s) {
    StopGating g;
    if (!s.defined()) return g;
    s.expect_keys({"threshold", "min_steps", "max_steps", "stuck_steps", "stuck_epsilon"});
    if (s.has("threshold")) {
        g.threshold = static_cast<float>(s["threshold"].as_double());
        if (!(g.threshold > 0.0f && g.threshold <= 1.0f)) s["threshold"].fail("must be in (0, 1]");
    }
    if (s.has("min_steps")) g.min_steps = static_cast<std::uint64_t>(s["min_steps"].as_int(1, 100000000));
    if (s.has("max_steps")) g.max_steps = static_cast<std::uint64_t>(s["max_steps"].as_int(0, 100000000));
    if (s.has("stuck_steps")) g.stuck_steps = static_cast<std::uint64_t>(s["stuck_steps"].as_int(0, 100000000));
    if (s.has("stuck_epsilon")) g.stuck_epsilon = static_cast<float>(s["stuck_epsilon"].as_double());
    if (g.max_steps > 0 && g.max_steps < g.min_steps) s["max_steps"].fail("must not be below min_steps");
    return g;
}

// `guard:` of one agent; checked against the action space once the environment is known.
ActionGuardLimits parse_guard(const yaml::Node& g) {
    ActionGuardLimits l;
    if (!g.defined()) return l;
    g.expect_keys({"continuous", "discrete", "max_change", "max_rate", "on_violation"});
    l.enabled = true;
    if (g.has("continuous")) {
        const yaml::Node c = g["continuous"];
        const std::vector<yaml::Node> items = c.elements();
        const auto bound = [](const yaml::Node& pair) {
            const std::vector<yaml::Node> lh = pair.elements();
            if (lh.size() != 2) pair.fail("expected [low, high]");
            ActionGuardLimits::Bound b{static_cast<float>(lh[0].as_double()), static_cast<float>(lh[1].as_double())};
            if (!(std::isfinite(b.low) && std::isfinite(b.high) && b.low <= b.high)) pair.fail("needs finite low <= high");
            return b;
        };
        if (!items.empty() && items.front().is_scalar()) {
            l.continuous.push_back(bound(c));  // one [low, high] for every dimension
        } else {
            for (const yaml::Node& pair : items) l.continuous.push_back(bound(pair));
            if (l.continuous.empty()) c.fail("expected [low, high] or a list of [low, high] per dimension");
        }
    }
    if (g.has("discrete")) {
        for (const yaml::Node& d : g["discrete"].elements()) l.discrete.push_back(static_cast<std::int32_t>(d.as_int(0, INT32_MAX)));
        if (l.discrete.empty()) g["discrete"].fail("an empty allowlist would allow only the no-op: leave the key out instead");
    }
    if (g.has("max_change")) {
        const double v = g["max_change"].as_double();
        if (!(v > 0.0 && std::isfinite(v))) g["max_change"].fail("must be a positive number");
        l.max_change = static_cast<float>(v);
    }
    if (g.has("max_rate")) {
        l.max_rate = g["max_rate"].as_double();
        if (!(l.max_rate > 0.0 && std::isfinite(l.max_rate))) g["max_rate"].fail("must be a positive number (actions per second)");
    }
    if (g.has("on_violation")) {
        l.on_violation = static_cast<ActionGuardLimits::OnViolation>(g["on_violation"].as_choice({"clamp", "reject"}));
    }
    return l;
}

// The guard against the environment's action space: one bound for all dimensions is spread out.
void check_guard(ActionGuardLimits& l, const yaml::Node& g, const ActionSpace& space) {
    if (!l.enabled) return;
    if (l.continuous.size() == 1 && space.continuous > 1) l.continuous.assign(space.continuous, l.continuous.front());
    if (!l.continuous.empty() && l.continuous.size() != space.continuous) {
        g["continuous"].fail("gives " + std::to_string(l.continuous.size()) + " bound(s); the action space has " +
                             std::to_string(space.continuous) + " continuous dimension(s)");
    }
    for (std::int32_t d : l.discrete) {
        if (d >= space.discrete) {
            g["discrete"].fail("action " + std::to_string(d) + " is not in the action space (" +
                               std::to_string(space.discrete) + " discrete actions)");
        }
    }
    if (l.max_change > 0.0f && space.continuous == 0) g["max_change"].fail("the action space has no continuous part");
}

EnvironmentParams parse_params(const yaml::Node& p, int section_line) {
    std::map<std::string, EnvironmentParams::Value> values;
    if (p.defined()) {
        for (const auto& [key, node] : p.entries()) {
            EnvironmentParams::Value v;
            v.line = node.line();
            if (node.is_sequence()) {
                v.list = true;
                for (const yaml::Node& e : node.elements()) v.items.push_back(e.as_string());
            } else {
                v.items.push_back(node.as_string());
            }
            values.emplace(key, std::move(v));
        }
    }
    return EnvironmentParams(p.file(), p.defined() ? p.line() : section_line, std::move(values));
}

}  // namespace

const ScenarioAgent& Scenario::agent(const std::string& id) const {
    for (const ScenarioAgent& a : agents) {
        if (a.id == id) return a;
    }
    std::string list;
    for (const ScenarioAgent& a : agents) list += (list.empty() ? "" : ", ") + a.id;
    throw ConfigError(file, 0, "--agent", "no agent '" + id + "' in the scenario (agents: " + list + ")");
}

std::vector<std::string> Scenario::agent_ids() const {
    std::vector<std::string> out;
    for (const ScenarioAgent& a : agents) out.push_back(a.id);
    return out;
}

Scenario load_scenario(const std::string& path, const EnvironmentRegistry& registry) {
    Scenario s;
    s.file = path;
    const yaml::Node root = yaml::Node::load_file(path);
    if (!root.defined()) root.fail("empty scenario: expected a mapping with 'environment' and 'agents'");
    root.expect_scenario_sections();
    s.middleware = mw::load_middleware_config(path);
    if (root.has("name")) s.name = root["name"].as_string();
    s.run = parse_run(root["run"]);

    const yaml::Node env = root["environment"];
    if (!env.defined()) env.fail("missing: the environment to run (kind and params)");
    env.expect_keys({"kind", "params"});
    s.environment_kind = env["kind"].as_string();
    s.environment_line = env["kind"].line();
    const EnvironmentKind& kind = registry.at(s.environment_kind, path, env["kind"].line());
    s.environment.params = parse_params(env["params"], env.line());
    s.environment.seed = s.run.seed;
    s.environment.horizon = s.run.horizon;

    const yaml::Node agents = root["agents"];
    if (!agents.defined()) agents.fail("missing: the list of agents");
    std::vector<yaml::Node> entries = agents.elements();
    if (entries.empty()) agents.fail("needs at least one agent");
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const yaml::Node& a = entries[i];
        a.expect_keys({"id", "vendor", "controller", "planner", "planning", "gateway", "stop", "guard"});
        ScenarioAgent agent;
        agent.id = a["id"].as_string();
        agent.line = a.line();
        s.environment.agents.push_back(agent.id);
        if (a.has("vendor")) {
            agent.vendor = a["vendor"].as_string();
            if (!mw::has_vendor(agent.vendor)) {
                std::string list;
                for (const auto& v : mw::compiled_vendors()) list += (list.empty() ? "" : ", ") + v;
                a["vendor"].fail("unknown DDS vendor '" + agent.vendor + "' (compiled in: " + list + ")");
            }
            if (s.middleware.security.enabled() && agent.vendor != s.middleware.transport.vendor) {
                a["vendor"].fail(mw::mixed_vendor_refusal(s.middleware.transport.vendor, agent.vendor));
            }
        }
        agent.planning = a.has("planning")
                             ? static_cast<PlanningMode>(a["planning"].as_choice({"online", "offline"}))
                             : s.run.planning;
        if (a.has("gateway")) agent.remote_gateway = a["gateway"].as_choice({"local", "remote"}) == 1;
        agent.stop = parse_stop(a["stop"]);
        agent.guard = parse_guard(a["guard"]);
        const yaml::Node c = a["controller"];
        if (c.is_map() && c.has("kind") && c["kind"].as_choice({"learned", "scripted"}) == 1) {
            agent.controller = ControllerSpec::Kind::Scripted;
            if (!kind.make_controller) {
                c["kind"].fail("the " + s.environment_kind + " environment has no scripted controller");
            }
            c.expect_keys({"kind"});
        } else {
            agent.learned = controller::load_controller_config(path, agent.id);
            if (!root.has("controller") && !c.defined()) {
                a.fail("needs a controller: this agent's `controller:`, or the scenario's `controller:` section");
            }
        }
        agent.gateway = planner::load_gateway_config(path, agent.id);
        agent.gateway.planner.planning = agent.planning;
        if (agent.gateway.planner.kind == planner::PlannerKind::Environment && !kind.make_planner) {
            a["planner"]["kind"].fail("the " + s.environment_kind + " environment has no planner of its own");
        }
        s.agents.push_back(std::move(agent));
    }
    s.chat = s.agents.front().gateway.chat;

    // The environment must take this many agents; making it once now checks its params too.
    const auto probe = kind.make(s.environment);
    const EnvironmentInfo info = probe->info();
    if (info.agents != s.agents.size()) {
        agents.fail("the " + s.environment_kind + " environment takes " + std::to_string(info.agents) +
                    " agent(s) with these params; the scenario names " + std::to_string(s.agents.size()));
    }
    for (std::size_t i = 0; i < s.agents.size(); ++i) check_guard(s.agents[i].guard, entries[i]["guard"], info.actions);
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
        const ScenarioAgent& a = s.agents[i];
        if (a.controller != ControllerSpec::Kind::Learned) continue;
        const controller::HyperParams& hp = a.learned.hparams;
        const yaml::Node at = entries[i]["controller"].defined() ? entries[i]["controller"] : root["controller"];
        if (static_cast<std::size_t>(hp.obs_dim) != info.feature_dim) {
            at.fail("the controller takes " + std::to_string(hp.obs_dim) + " features; the " + s.environment_kind +
                    " environment gives " + std::to_string(info.feature_dim));
        }
        if (hp.discrete_actions != info.actions.discrete ||
            static_cast<std::uint32_t>(hp.continuous_actions) != info.actions.continuous) {
            at.fail("the controller has " + std::to_string(hp.discrete_actions) + " discrete and " +
                    std::to_string(hp.continuous_actions) + " continuous actions; the " + s.environment_kind +
                    " environment has " + std::to_string(info.actions.discrete) + " and " +
                    std::to_string(info.actions.continuous));
        }
    }
    return s;
}

namespace {

std::size_t index_of(const Scenario& s, const std::string& id) {
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
        if (s.agents[i].id == id) return i;
    }
    (void)s.agent(id);  // throws, naming the agents
    return 0;
}

}  // namespace

std::unique_ptr<planner::Planner> make_agent_planner(const Scenario& s, const EnvironmentRegistry& registry,
                                                     const std::string& id) {
    const std::size_t i = index_of(s, id);
    const ScenarioAgent& a = s.agents[i];
    if (a.gateway.planner.kind == planner::PlannerKind::Environment) {
        const EnvironmentKind& kind = registry.at(s.environment_kind, s.file, s.environment_line);
        return kind.make_planner(s.environment, i, a.gateway);
    }
    return planner::make_planner(a.gateway.planner, std::cerr);
}

AgentConfig agent_config(const Scenario& s, const EnvironmentRegistry& registry, const std::string& id,
                         bool with_gateway) {
    const std::size_t i = index_of(s, id);
    const ScenarioAgent& a = s.agents[i];
    const EnvironmentKind& kind = registry.at(s.environment_kind, s.file, s.environment_line);
    AgentConfig c;
    c.id = a.id;
    c.transport = s.middleware.transport;
    if (!a.vendor.empty()) c.transport.vendor = a.vendor;
    c.transport.security = s.middleware.security.for_participant(a.id);
    c.qos = s.middleware.qos;
    c.controller.kind = a.controller;
    if (a.controller == ControllerSpec::Kind::Learned) {
        c.controller.learned = a.learned;
    } else {
        const EnvironmentSetup setup = s.environment;
        c.controller.make_scripted = [kind, setup, i] { return kind.make_controller(setup, i); };
    }
    c.stop = a.stop;
    c.planning = a.planning;
    c.step_mode = s.run.mode;
    c.control_period = s.run.control_period;
    const EnvironmentInfo info = kind.make(s.environment)->info();
    c.noop_action = info.actions.noop;
    c.continuous_actions = info.actions.continuous;
    c.discrete_actions = info.actions.discrete;
    c.guard = a.guard;
    if (with_gateway && !a.remote_gateway) {
        c.gateway = a.gateway;
        const Scenario* scenario = &s;
        const EnvironmentRegistry* reg = &registry;
        // The scenario and registry outlive the agent's construction, which is when this is called.
        c.make_planner = [scenario, reg, id] { return make_agent_planner(*scenario, *reg, id); };
    }
    return c;
}

}  // namespace i2a::agent
