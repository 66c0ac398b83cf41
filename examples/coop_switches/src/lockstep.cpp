// The lock-step run: environment, planner engines and controllers of every agent in one process.
#include "i2a/coop_switches/lockstep.hpp"

#include <condition_variable>
#include <memory>
#include <optional>
#include <utility>

#include "i2a/coop_switches/controller.hpp"
#include "i2a/coop_switches/environment.hpp"
#include "i2a/coop_switches/planner.hpp"
#include "i2a/core/error.hpp"

namespace i2a::coop {

namespace {

using Clock = std::chrono::steady_clock;

// Counts the advance calls that returned, and wakes the step loop; everything else is forwarded.
class CountedPlanner final : public planner::Planner {
  public:
    CountedPlanner(std::unique_ptr<planner::Planner> inner, std::mutex& mutex, std::condition_variable& changed)
        : inner_(std::move(inner)), mutex_(mutex), changed_(changed) {}
    std::string_view kind() const noexcept override { return inner_->kind(); }
    planner::AdvanceResult advance(const planner::PlannerContext& c) override {
        planner::AdvanceResult r = inner_->advance(c);
        {
            std::lock_guard<std::mutex> lock(mutex_);
            ++advances_;
        }
        changed_.notify_all();
        return r;
    }
    planner::EmitResult emit(const planner::PlannerContext& c) override { return inner_->emit(c); }
    planner::PlannerMetrics metrics() const override { return inner_->metrics(); }
    planner::PlannerState state() const override { return inner_->state(); }
    void interrupt() noexcept override { inner_->interrupt(); }
    std::string last_failure() const override { return inner_->last_failure(); }
    std::uint64_t advances() const { return advances_; }  // mutex_ held

  private:
    std::unique_ptr<planner::Planner> inner_;
    std::mutex& mutex_;
    std::condition_variable& changed_;
    std::uint64_t advances_ = 0;
};

struct Agent {
    std::string id;
    std::unique_ptr<agent::ScriptedController> controller;
    std::unique_ptr<planner::PlannerEngine> engine;
    CountedPlanner* counted = nullptr;      // owned by the engine
    std::optional<msg::Instruction> inbox;  // issued during the last step (mutex)
    std::optional<msg::Instruction> in_force;
    std::uint64_t expected_instructions = 1;  // the first observation asks for one
    std::uint64_t refusals = 0;
    std::uint64_t stops = 0;
};

class Run {
  public:
    explicit Run(const LockstepConfig& config)
        : config_(config), env_(config.environment), router_(config.chat, env_.names()) {
        check_config(config.controller);
        const std::vector<std::string>& ids = env_.names();
        std::string hub = config.chat.hub.empty() ? ids.front() : config.chat.hub;
        agents_.resize(ids.size());
        for (std::size_t i = 0; i < ids.size(); ++i) {
            Agent& a = agents_[i];
            a.id = ids[i];
            a.controller = make_coop_controller(config.controller);
            CoopPlannerConfig pc;
            pc.agent_id = ids[i];
            pc.agent_index = i;
            pc.agents = ids;
            pc.chat = config.chat.mode;
            pc.hub = hub;
            pc.wait_steps = config.planner_wait_steps;
            std::unique_ptr<planner::Planner> made =
                config.make_planner ? config.make_planner(pc) : make_coop_planner(pc);
            if (!made) throw ConfigError("", 0, "make_planner", "made no planner for " + ids[i]);
            auto counted = std::make_unique<CountedPlanner>(std::move(made), mutex_, changed_);
            a.counted = counted.get();
            planner::EngineOptions o;
            o.agent_id = ids[i];
            o.planner_name = "coop_switches";
            o.epoch = i + 1;  // fixed, so that runs are reproducible to the byte
            router_.configure(i, o);
            a.engine = std::make_unique<planner::PlannerEngine>(
                std::move(counted), std::move(o),
                [this, i](const msg::Instruction& in) {
                    {
                        std::lock_guard<std::mutex> lock(mutex_);
                        agents_[i].inbox = in;
                    }
                    changed_.notify_all();
                    return true;
                },
                router_.sink(i));
            router_.attach(i, *a.engine);
        }
    }

    ~Run() {
        for (Agent& a : agents_) a.engine->stop();
    }

    LockstepResult run() {
        for (Agent& a : agents_) a.engine->start();
        std::vector<msg::Action> actions(agents_.size());
        std::vector<msg::Observation> obs(agents_.size());
        std::vector<std::optional<msg::Instruction>> due(agents_.size());
        for (std::uint64_t t = 0; !env_.done(); ++t) {
            // The step boundary: what the engines issued until now is for this step; anything
            // issued from here on (answers to this step's observations) is for the next one.
            {
                std::lock_guard<std::mutex> lock(mutex_);
                for (std::size_t i = 0; i < agents_.size(); ++i) due[i] = std::exchange(agents_[i].inbox, std::nullopt);
            }
            for (std::size_t i = 0; i < agents_.size(); ++i) {
                env_.observe(i, obs[i]);
                obs[i].agent_id = agents_[i].id;
                obs[i].episode = 0;
                obs[i].step = t;
                agents_[i].engine->post_observation(obs[i]);
            }
            for (std::size_t i = 0; i < agents_.size(); ++i) actions[i] = act(agents_[i], due[i], obs[i], t);
            for (std::size_t i = 0; i < agents_.size(); ++i) settle(agents_[i], t);
            env_.step(actions);
        }
        for (Agent& a : agents_) a.engine->stop();
        return result();
    }

  private:
    void stop_event(Agent& a, std::uint64_t t, msg::StopCause cause, float p_stop) {
        msg::StopEvent s;
        s.agent_id = a.id;
        s.epoch = a.in_force->epoch;
        s.instruction_id = a.in_force->instruction_id;
        s.step = t;
        s.p_stop = p_stop;
        s.cause = cause;
        a.in_force.reset();
        ++a.stops;
        ++a.expected_instructions;
        a.engine->post_stop_event(s);
    }

    msg::Action act(Agent& a, std::optional<msg::Instruction>& next, const msg::Observation& o, std::uint64_t t) {
        if (next) {
            a.in_force = std::move(next);
            next.reset();
            const std::string refused = a.controller->set_instruction(a.in_force->text);
            if (!refused.empty()) {
                ++a.refusals;
                stop_event(a, t, msg::StopCause::Stuck, 0.0f);
            }
        }
        const agent::ScriptedController::Decision d = a.controller->step(o);
        msg::Action action;
        action.agent_id = a.id;
        action.step = t;
        action.has_discrete = d.has_discrete;
        action.discrete = d.discrete;
        action.p_stop = d.p_stop;
        action.instruction_id = a.in_force ? a.in_force->instruction_id : 0;
        if (d.stopped && a.in_force) {
            stop_event(a, t, msg::StopCause::Head, d.p_stop);
            a.controller->clear_instruction();
        }
        return action;
    }

    // Waits until the engine advanced on observation t and issued every instruction asked for.
    void settle(Agent& a, std::uint64_t t) {
        const auto deadline = Clock::now() + config_.step_timeout;
        auto fail = [&](const char* what) {
            throw Error("coop_switches lock-step: step " + std::to_string(t) + ": " + a.id + "'s planner engine " +
                        what + " within " + std::to_string(config_.step_timeout.count()) + " ms");
        };
        {
            std::unique_lock<std::mutex> lock(mutex_);
            if (!changed_.wait_until(lock, deadline, [&] { return a.counted->advances() > t; })) {
                fail("did not advance on the step's observation");
            }
        }
        // The engine sends the advance's chat message after advance returns: wait for its count.
        while (a.engine->metrics().advance_ms.count <= t) {
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait_for(lock, std::chrono::microseconds(200));
            if (Clock::now() > deadline) fail("did not finish its advance");
        }
        if (!a.engine->wait_for_instructions(a.expected_instructions, deadline - Clock::now())) {
            fail("did not issue the instruction a stop event asked for");
        }
    }

    LockstepResult result() const {
        LockstepResult r;
        r.summary = env_.summary();
        r.solved = env_.solved();
        for (const auto& [name, value] : r.summary) {
            if (name == "steps_to_open") r.steps_to_open = static_cast<std::int64_t>(value);
            if (name == "steps_to_solve") r.steps_to_solve = static_cast<std::int64_t>(value);
        }
        r.steps = env_.steps();
        r.chat_delivered = router_.delivered();
        r.chat_refused = router_.refused();
        r.chat = router_.transcript();
        for (const Agent& a : agents_) {
            r.engines.push_back(a.engine->metrics());
            r.chat_sent += r.engines.back().chat_sent;
            r.instructions += r.engines.back().instructions_issued;
            r.refusals += a.refusals;
            r.stops += a.stops;
        }
        return r;
    }

    LockstepConfig config_;
    CoopSwitches env_;
    ChatRouter router_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<Agent> agents_;
};

}  // namespace

LockstepResult run_lockstep(const LockstepConfig& config) {
    Run run(config);
    return run.run();
}

}  // namespace i2a::coop
