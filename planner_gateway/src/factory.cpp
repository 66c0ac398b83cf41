#include "i2a/planner_gateway/factory.hpp"

#include <unistd.h>

#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/basic_planners.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"

namespace i2a::planner {

std::unique_ptr<Planner> make_planner(const PlannerConfig& config, std::ostream& human_out) {
    switch (config.kind) {
        case PlannerKind::OpenAi: return std::make_unique<OpenAiPlanner>(config);
        case PlannerKind::Scripted: return std::make_unique<ScriptedPlanner>(config);
        case PlannerKind::Replay: return std::make_unique<ReplayPlanner>(config);
        case PlannerKind::Human: return std::make_unique<HumanPlanner>(config, STDIN_FILENO, human_out);
    }
    throw Error("unknown planner kind");
}

}  // namespace i2a::planner
