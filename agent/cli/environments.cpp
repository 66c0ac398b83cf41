// How each example environment is made from a scenario's `environment.params` and agent list.
#include "environments.hpp"

#include "i2a/kitchen/kind.hpp"

namespace i2a::cli {

agent::EnvironmentRegistry environments() {
    agent::EnvironmentRegistry r = agent::EnvironmentRegistry::builtin();
    r.add(kitchen::environment_kind());
    return r;
}

}  // namespace i2a::cli
