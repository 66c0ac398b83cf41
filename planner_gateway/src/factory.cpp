#include "i2a/planner_gateway/factory.hpp"

#include <unistd.h>

#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/basic_planners.hpp"
#include "i2a/planner_gateway/fallback_planner.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"

namespace i2a::planner {

std::unique_ptr<Planner> make_planner(const PlannerConfig& config, std::ostream& human_out) {
    switch (config.kind) {
        case PlannerKind::OpenAi: return std::make_unique<OpenAiPlanner>(config);
        case PlannerKind::Scripted: return std::make_unique<ScriptedPlanner>(config);
        case PlannerKind::Replay: return std::make_unique<ReplayPlanner>(config);
        case PlannerKind::Human: return std::make_unique<HumanPlanner>(config, STDIN_FILENO, human_out);
        case PlannerKind::Fallback: {
            std::vector<std::unique_ptr<Planner>> chain;
            for (const PlannerConfig& member : config.chain) chain.push_back(make_planner(member, human_out));
            return std::make_unique<FallbackPlanner>(config.fallback, std::move(chain));
        }
        case PlannerKind::Environment:
            throw ConfigError(config.source_file, 0, "agents." + config.agent_id + ".planner.kind",
                              "'environment' planners are the environment's own: run the agent through the runtime "
                              "(i2a run, i2a agent, i2a planner), which knows the environment");
    }
    throw Error("unknown planner kind");
}

}  // namespace i2a::planner
