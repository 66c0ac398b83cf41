// i2a kitchen — the task score's environment, planner and scripted actor.
#include "i2a/kitchen/score.hpp"

#include <optional>

#include "i2a/kitchen/environment.hpp"

namespace i2a::kitchen {

KitchenRole score_role(std::size_t chef) noexcept { return chef == 0 ? KitchenRole::Cook : KitchenRole::Server; }

namespace {

std::string chef_id(std::size_t chef) { return "chef_" + std::to_string(chef); }

KitchenPlannerConfig planner_config(const std::string& layout, std::size_t chef, KitchenRole role) {
    KitchenPlannerConfig pc;
    pc.layout = layout;
    pc.chat = ChatMode::Decentralised;
    pc.self = chef_id(chef);
    pc.partner = chef_id(1 - chef);
    pc.role = role;
    return pc;
}

}  // namespace

struct ScriptedChef::Impl {
    std::string id;
    KitchenPlanner planner;
    KitchenController controller;
    bool has_instruction = false;
    bool stopped = false;
    std::uint64_t instruction_id = 0;
    std::string instruction;
    std::uint64_t instruction_step = 0;
    std::optional<msg::StopEvent> last_stop;
    float p_stop = 0.0f;

    Impl(const std::string& layout, std::size_t chef, KitchenRole role, std::uint64_t seed)
        : id(chef_id(chef)),
          planner(planner_config(layout, chef, role)),
          controller(KitchenControllerConfig{layout, seed + chef, KitchenControllerConfig{}.patience}) {}

    void plan(const msg::Observation& observation) {
        planner::PlannerContext ctx;
        ctx.agent_id = id;
        ctx.step = observation.step;
        ctx.observation = std::make_shared<msg::Observation>(observation);
        ctx.p_stop = p_stop;
        ctx.last_stop = last_stop;
        ctx.instruction_id = has_instruction ? instruction_id : 0;
        ctx.instruction = has_instruction ? instruction : std::string();
        ctx.instruction_step = instruction_step;
        ctx.multi_agent = true;
        const planner::AdvanceResult adv = planner.advance(ctx);
        if (stopped || !has_instruction) {
            ctx.reason = stopped || instruction_id != 0 ? planner::EmitReason::Stop : planner::EmitReason::First;
        } else if (adv.wants_emit) {
            ctx.reason = planner::EmitReason::Proactive;
        } else {
            return;
        }
        const planner::EmitResult e = planner.emit(ctx);
        stopped = false;
        if (!e.instruction) return;
        instruction = *e.instruction;
        instruction_id += 1;
        instruction_step = observation.step;
        has_instruction = controller.set_instruction(instruction).empty();
        stopped = !has_instruction;  // refused: ask again at the next call
    }
};

ScriptedChef::ScriptedChef(const std::string& layout, std::size_t chef, KitchenRole role, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(layout, chef, role, seed)) {}
ScriptedChef::~ScriptedChef() = default;
ScriptedChef::ScriptedChef(ScriptedChef&&) noexcept = default;
ScriptedChef& ScriptedChef::operator=(ScriptedChef&&) noexcept = default;

msg::Action ScriptedChef::act(const msg::Observation& observation) {
    Impl& s = *impl_;
    s.plan(observation);
    const agent::ScriptedController::Decision d = s.controller.step(observation);
    msg::Action a;
    a.agent_id = s.id;
    a.step = observation.step;
    a.has_discrete = d.has_discrete;
    a.discrete = d.discrete;
    a.continuous = d.continuous;
    a.instruction_id = s.has_instruction ? s.instruction_id : 0;
    a.p_stop = d.p_stop;
    s.p_stop = d.p_stop;
    if (d.stopped && s.has_instruction) {
        msg::StopEvent stop;
        stop.agent_id = s.id;
        stop.instruction_id = s.instruction_id;
        stop.step = observation.step + 1;
        stop.p_stop = d.p_stop;
        stop.cause = msg::StopCause::Head;
        s.last_stop = stop;
        s.controller.clear_instruction();
        s.has_instruction = false;
        s.stopped = true;
    }
    return a;
}

trainer::ScoreInputs score_inputs(const std::string& layout) {
    (void)Layout::named(layout);  // throws for an unknown layout now, not at the first episode
    trainer::ScoreInputs in;
    in.environment = [layout](std::uint64_t horizon) -> std::unique_ptr<agent::Environment> {
        KitchenConfig c;
        c.layout = layout;
        c.horizon = horizon;
        c.random_start = true;
        c.text_state = false;
        return std::make_unique<KitchenEnvironment>(c);
    };
    in.planner = [layout](std::size_t agent, std::uint64_t) -> std::unique_ptr<planner::Planner> {
        return std::make_unique<KitchenPlanner>(planner_config(layout, agent, score_role(agent)));
    };
    in.actor = [layout](std::size_t agent, std::uint64_t seed) -> trainer::ScriptedActor {
        auto chef = std::make_shared<ScriptedChef>(layout, agent, score_role(agent), seed);
        return [chef](const msg::Observation& o) { return chef->act(o); };
    };
    return in;
}

}  // namespace i2a::kitchen
