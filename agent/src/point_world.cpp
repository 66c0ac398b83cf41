// The built-in point world (the first environment of the runtime; see registry.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "i2a/agent/registry.hpp"
#include "i2a/core/error.hpp"

namespace i2a::agent {

namespace {

constexpr float step_size = 0.05f;
constexpr float reach = 0.1f;

struct Point {
    float x = 0, y = 0, gx = 0.6f, gy = -0.4f;
    float reward = 0;
    std::uint64_t reached = 0;
};

class PointWorld final : public Environment {
public:
    PointWorld(std::size_t agents, std::uint64_t horizon, std::chrono::nanoseconds step_work)
        : points_(agents), horizon_(horizon), step_work_(step_work) {}

    std::string_view kind() const noexcept override { return "point"; }
    EnvironmentInfo info() const override {
        EnvironmentInfo i;
        i.agents = points_.size();
        i.feature_dim = 4;
        i.actions.discrete = 5;
        i.actions.noop = 0;
        i.actions.names = {"stay", "+x", "-x", "+y", "-y"};
        i.horizon = horizon_;
        return i;
    }
    void reset(std::uint64_t seed) override {
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<float> goal(-0.8f, 0.8f);
        for (Point& p : points_) {
            p = Point{};
            p.gx = goal(rng);
            p.gy = goal(rng);
        }
        steps_ = 0;
    }
    void step(const std::vector<msg::Action>& actions) override {
        if (step_work_.count() > 0) std::this_thread::sleep_for(step_work_);
        for (std::size_t i = 0; i < points_.size(); ++i) {
            Point& p = points_[i];
            const int a = actions[i].has_discrete ? actions[i].discrete : 0;
            p.x = std::clamp(p.x + (a == 1 ? step_size : a == 2 ? -step_size : 0.0f), -1.0f, 1.0f);
            p.y = std::clamp(p.y + (a == 3 ? step_size : a == 4 ? -step_size : 0.0f), -1.0f, 1.0f);
            p.reward = 0;
            if (std::hypot(p.gx - p.x, p.gy - p.y) < reach) {
                p.reward = 1;
                ++p.reached;
                const float t = p.gx;
                p.gx = -p.gy;
                p.gy = t;
            }
        }
        ++steps_;
    }
    void observe(std::size_t agent, msg::Observation& out) const override {
        const Point& p = points_.at(agent);
        out.features.assign({p.x, p.y, p.gx - p.x, p.gy - p.y});
        char text[96];
        std::snprintf(text, sizeof text, "at (%.2f, %.2f), goal (%.2f, %.2f)", p.x, p.y, p.gx, p.gy);
        out.text_state = text;
        out.reward = p.reward;
        out.done = done();
        out.image_encoding = msg::ImageEncoding::None;
        out.image_data.clear();
    }
    bool done() const override { return horizon_ > 0 && steps_ >= horizon_; }
    std::vector<Figure> summary() const override {
        double reached = 0;
        for (const Point& p : points_) reached += static_cast<double>(p.reached);
        return {{"score", reached}, {"goals_reached", reached}, {"steps", static_cast<double>(steps_)}};
    }

private:
    std::vector<Point> points_;
    std::uint64_t horizon_;
    std::chrono::nanoseconds step_work_;
    std::uint64_t steps_ = 0;
};

// Moves along the larger offset to the goal; "go right/left/up/down" move that way for `steps`.
class PointController final : public ScriptedController {
public:
    std::string set_instruction(const std::string& text) override {
        std::string t = text;
        std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
        mode_ = Mode::None;
        for (const auto& [word, mode] : {std::pair<const char*, Mode>{"goal", Mode::Goal}, {"right", Mode::Right},
                                         {"left", Mode::Left}, {"up", Mode::Up}, {"down", Mode::Down},
                                         {"wait", Mode::Wait}, {"stay", Mode::Wait}}) {
            if (t.find(word) != std::string::npos) {
                mode_ = mode;
                break;
            }
        }
        steps_ = 0;
        return mode_ == Mode::None ? "the point world understands: go to the goal, go right/left/up/down, wait" : "";
    }
    void clear_instruction() override { mode_ = Mode::None; }
    void reset() override { steps_ = 0; }
    Decision step(const msg::Observation& o) override {
        Decision d;
        d.discrete = 0;
        if (o.features.size() < 4) return d;
        const float dx = o.features[2], dy = o.features[3];
        ++steps_;
        switch (mode_) {
            case Mode::Goal:
                // Reaching the goal moves it (reward 1 on that step): done either way.
                if (o.reward > 0.0f || std::hypot(dx, dy) < reach) {
                    d.stopped = true;
                    d.p_stop = 1.0f;
                } else if (std::fabs(dx) >= std::fabs(dy)) {
                    d.discrete = dx > 0 ? 1 : 2;
                } else {
                    d.discrete = dy > 0 ? 3 : 4;
                }
                break;
            case Mode::Right: d.discrete = 1; break;
            case Mode::Left: d.discrete = 2; break;
            case Mode::Up: d.discrete = 3; break;
            case Mode::Down: d.discrete = 4; break;
            case Mode::Wait:
            case Mode::None: break;
        }
        if (mode_ != Mode::Goal && mode_ != Mode::None && steps_ >= 10) {
            d.stopped = true;  // a direction or a wait lasts ten steps
            d.p_stop = 1.0f;
        }
        return d;
    }

private:
    enum class Mode { None, Goal, Right, Left, Up, Down, Wait } mode_ = Mode::None;
    std::uint64_t steps_ = 0;
};

}  // namespace

EnvironmentKind point_world_kind() {
    EnvironmentKind k;
    k.name = "point";
    k.description = "a 2-D point per agent that moves towards a goal (4 features, 5 discrete actions)";
    k.make = [](const EnvironmentSetup& s) -> std::unique_ptr<Environment> {
        s.params.expect_keys({"horizon", "step_ms"});
        const auto horizon = static_cast<std::uint64_t>(s.params.get_int("horizon", 200, 1, 100000000));
        // The time a simulator's step would take, spent (slept) inside step(): after the joint
        // action is in and before the next observations go out, as algorithm 2's P.step.
        const double step_ms = s.params.get_double("step_ms", 0.0, 0.0, 60000.0);
        const auto work = std::chrono::nanoseconds(static_cast<std::int64_t>(step_ms * 1e6));
        return std::make_unique<PointWorld>(s.agents.size(), s.horizon > 0 ? s.horizon : horizon, work);
    };
    k.make_controller = [](const EnvironmentSetup&, std::size_t) -> std::unique_ptr<ScriptedController> {
        return std::make_unique<PointController>();
    };
    return k;
}

}  // namespace i2a::agent
