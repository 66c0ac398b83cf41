// Checks on `i2a` processes run by a test: how they ended, the JSON report they printed, and how
// far an environment's progress lines got. Needs GoogleTest, nlohmann_json and cli_process.hpp.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "i2a_test/cli_process.hpp"

namespace i2a::test_support {

/// A process that has not ended within `timeout` fails the test (and is killed by its destructor).
inline int exit_code(CliProcess& p, const std::string& name,
                     std::chrono::milliseconds timeout = std::chrono::seconds(120)) {
    const std::optional<int> code = p.wait(timeout);
    EXPECT_TRUE(code.has_value()) << name << " did not end\n" << p.describe(name);
    return code.value_or(-1);
}

/// The JSON report a process printed on stdout (the whole of stdout must be that one object).
inline nlohmann::json report(CliProcess& p, const std::string& name) {
    try {
        return nlohmann::json::parse(p.out());
    } catch (const nlohmann::json::exception& e) {
        ADD_FAILURE() << name << ": stdout is not one JSON object: " << e.what() << "\n" << p.out() << p.describe(name);
        return nlohmann::json::object();
    }
}

/// The highest step count the environment's progress lines ("..., steps 37 (horizon 600), ...") name.
inline std::uint64_t progress_steps(const std::string& log) {
    static const std::regex steps(R"(, steps ([0-9]+))");
    std::uint64_t most = 0;
    for (std::sregex_iterator it(log.begin(), log.end(), steps), end; it != end; ++it) {
        most = std::max<std::uint64_t>(most, std::stoull((*it)[1].str()));
    }
    return most;
}

}  // namespace i2a::test_support
