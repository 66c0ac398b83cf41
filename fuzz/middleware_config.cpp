// Fuzzes the QoS and transport loader (middleware/src/config_yaml.cpp) with arbitrary YAML text:
// a configuration, or an i2a::Error naming the key at fault. What it accepts must also pass
// validate() (an error escaping from there is a finding), and hold no negative duration (a value
// too large for nanoseconds that wrapped).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

#include "fuzz_input.hpp"
#include "i2a/middleware/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::optional<i2a::mw::MiddlewareConfig> config;
    i2a::fuzz::expect_error_or_value([&] { config = i2a::mw::parse_middleware_config(text, "fuzz.yaml"); });
    if (!config) return 0;
    i2a::mw::validate(config->transport, config->qos, "fuzz.yaml");
    const auto non_negative = [](const i2a::mw::OptionalDuration& d) { return !d || d->count() >= 0; };
    for (const auto& [name, q] : config->qos.profiles) {
        if (!non_negative(q.deadline) || !non_negative(q.lifespan) || !non_negative(q.lease)) std::abort();
    }
    return 0;
}
