// The middleware's reading of the scenario's `security:` section (private to i2a_middleware).
#pragma once

#include "i2a/middleware/security.hpp"
#include "yaml_node.hpp"

namespace i2a::mw {

/// Reads `security:` (disabled when absent). Relative paths resolve against the file's folder;
/// each file must exist. Throws i2a::ConfigError naming the file, the line and the key (and the
/// missing path).
SecurityConfig parse_security(const yaml::Node& section);

}  // namespace i2a::mw
