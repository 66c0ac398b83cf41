// Fuzzes the scenario loader (agent/src/scenario_yaml.cpp) with arbitrary file contents: a
// scenario, or an i2a::Error naming what is wrong; never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "i2a/agent/scenario.hpp"
#include "i2a/kitchen/kind.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The built-in kinds and the kitchen (coop_switches is the command line's own).
    static const i2a::agent::EnvironmentRegistry registry = [] {
        i2a::agent::EnvironmentRegistry r = i2a::agent::EnvironmentRegistry::builtin();
        r.add(i2a::kitchen::environment_kind());
        return r;
    }();
    static const i2a::fuzz::InputFile file("scenario.yaml");
    const std::string& path = file.write(data, size);
    i2a::fuzz::expect_error_or_value([&] {
        const i2a::agent::Scenario s = i2a::agent::load_scenario(path, registry);
        for (const std::string& id : s.agent_ids()) (void)s.agent(id);
    });
    return 0;
}
