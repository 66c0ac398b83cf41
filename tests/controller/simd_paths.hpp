// The kernel paths the controller tests run on, and what a test does on a path this machine cannot run.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <string>
#include <vector>

#include "i2a/controller/controller.hpp"
#include "kernels.hpp"

namespace i2a::controller {
/// GoogleTest prints parameters with this (by argument-dependent lookup).
inline void PrintTo(SimdPath path, std::ostream* os) { *os << to_string(path); }
}  // namespace i2a::controller

namespace i2a::controller::test {

/// Every explicit path; tests are instantiated for each.
inline std::vector<SimdPath> all_paths() { return {SimdPath::portable, SimdPath::avx2, SimdPath::avx512}; }

inline std::string path_name(const ::testing::TestParamInfo<SimdPath>& info) { return to_string(info.param); }

/// Why `path` cannot run `precision` here ("" when it can), and whether that must fail the test: a path whose
/// instructions the processor has, but which this build lacks, fails under CI=true (CI must exercise every path
/// its processor supports); a path the processor lacks is reported and skipped.
struct PathCheck {
    std::string why;
    bool fail = false;
    bool runs() const { return why.empty(); }
};

inline PathCheck check_path(SimdPath path, Precision precision) {
    PathCheck c;
    if (simd_path_available(path, precision, &c.why)) return c;
    const bool cpu_has = detail::missing_instructions(path, precision, detail::cpu_features()).empty();
    const char* ci = std::getenv("CI");
    c.fail = cpu_has && ci != nullptr && std::string(ci) == "true";
    c.why = std::string(to_string(path)) + " path, " + to_string(precision) + " weights: " + c.why;
    if (c.fail) c.why += " (this processor supports it; under CI=true every path it supports must run)";
    return c;
}

/// For a test that loops over precisions: true when `path` runs `precision` here; otherwise records why (a failure
/// under the CI rule above, else a note in the test's output) and returns false.
inline bool runs_here(SimdPath path, Precision precision) {
    const PathCheck c = check_path(path, precision);
    if (c.fail) {
        ADD_FAILURE() << c.why;
    } else if (!c.runs()) {
        std::printf("not run: %s\n", c.why.c_str());
    }
    return c.runs();
}

}  // namespace i2a::controller::test

/// In a test body: fails or skips the test (see check_path) unless `path` runs `precision` here.
#define I2A_REQUIRE_PATH(path, precision)                             \
    do {                                                              \
        const ::i2a::controller::test::PathCheck i2a_check_ =         \
            ::i2a::controller::test::check_path((path), (precision)); \
        if (i2a_check_.fail) FAIL() << i2a_check_.why;                \
        if (!i2a_check_.runs()) GTEST_SKIP() << i2a_check_.why;       \
    } while (false)
