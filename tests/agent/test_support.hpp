// Shared by the agent runtime tests: the vendor under test, per-test domains, scenario files.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "i2a_test/temp_dir.hpp"
#include <thread>

#include "i2a/agent/registry.hpp"
#include "i2a/agent/scenario.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/config.hpp"

namespace i2a::agent::testing {

using namespace std::chrono_literals;

/// $I2A_TEST_VENDOR, else the first compiled-in vendor.
inline std::string vendor() {
    if (const char* v = std::getenv("I2A_TEST_VENDOR"); v != nullptr && *v != '\0') return v;
    const auto vendors = mw::compiled_vendors();
    return vendors.empty() ? std::string("none") : vendors.front();
}

/// Both vendors, or (off CI) a skip; on CI a missing vendor is a failure.
#define I2A_REQUIRE_VENDOR()                                                                          \
    do {                                                                                              \
        if (!mw::has_vendor(::i2a::agent::testing::vendor())) {                                       \
            if (std::getenv("CI") != nullptr) FAIL() << "CI must build " << ::i2a::agent::testing::vendor(); \
            GTEST_SKIP() << "vendor not compiled in";                                                 \
        }                                                                                             \
    } while (0)

/// A domain of this test alone (10..219), so test processes running in parallel rarely meet.
inline int test_domain() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = std::string("agent.") + info->test_suite_name() + info->name() + vendor();
    return static_cast<int>(10 + std::hash<std::string>{}(name) % 200);
}

using TempDir = ::i2a::test_support::TempDir;

/// `transport: {vendor: <vendor under test>, domain: <the test's>}` for a scenario file.
inline std::string transport_yaml() {
    return "transport: {vendor: " + vendor() + ", domain: " + std::to_string(test_domain()) + "}\n";
}

/// Polls `condition` until it holds or `timeout` passes (waits for an event; never asserts speed).
inline bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout = 20s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (condition()) return true;
        std::this_thread::sleep_for(10ms);
    }
    return condition();
}

}  // namespace i2a::agent::testing
