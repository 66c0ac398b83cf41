// i2a — making the planner a configuration names.
#pragma once

#include <memory>
#include <ostream>

#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::planner {

/// Makes the planner `config.kind` names. A human planner reads standard input and writes to
/// `human_out`, which must outlive it. Throws what the planner's constructor throws
/// (i2a::ConfigError for a bad configuration).
std::unique_ptr<Planner> make_planner(const PlannerConfig& config, std::ostream& human_out);

}  // namespace i2a::planner
