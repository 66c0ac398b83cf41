#pragma once

namespace i2a {

/// The library version, "major.minor.patch".
inline constexpr const char* version_string = "0.1.0";

}  // namespace i2a
