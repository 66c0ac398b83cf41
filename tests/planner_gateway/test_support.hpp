// Helpers shared by the planner gateway tests.
#pragma once

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>
#include <memory>
#include <random>
#include <string>

#include "i2a_test/temp_dir.hpp"

#include "i2a/msg/messages.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::planner::testing {

using TempDir = ::i2a::test_support::TempDir;

/// An observation of `agent` at `step` with a small RGB image (a colour that depends on the step).
inline std::shared_ptr<const msg::Observation> observation(const std::string& agent, std::uint64_t step,
                                                           const std::string& text = "") {
    auto o = std::make_shared<msg::Observation>();
    o->agent_id = agent;
    o->step = step;
    o->image_encoding = msg::ImageEncoding::Rgb8;
    o->image_width = 16;
    o->image_height = 12;
    o->image_data.assign(16 * 12 * 3, static_cast<std::uint8_t>(step * 40));
    o->features = {0.5f, 1.5f};
    o->text_state = text;
    return o;
}

inline PlannerContext context(const std::string& agent, std::uint64_t step, const std::string& text = "") {
    PlannerContext c;
    c.agent_id = agent;
    c.step = step;
    c.observation = observation(agent, step, text);
    return c;
}

/// Polls `condition` until it holds or `timeout` passes (waits for an event; never asserts speed).
inline bool eventually(const std::function<bool()>& condition,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(20000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (condition()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return condition();
}

/// Sets an environment variable for the scope of the object.
class ScopedEnv {
public:
    ScopedEnv(std::string name, const std::string& value) : name_(std::move(name)) { ::setenv(name_.c_str(), value.c_str(), 1); }
    ~ScopedEnv() { ::unsetenv(name_.c_str()); }

private:
    std::string name_;
};

}  // namespace i2a::planner::testing
