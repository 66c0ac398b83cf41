// One controller thread for the agents of a process that share a controller: it wakes on their
// observations, reads each agent's mailbox at the step boundary, steps them in one batched pass
// (learned) or one by one (scripted), and writes actions and stop events. Private to i2a::agent.
#pragma once

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "crew.hpp"

namespace i2a::agent {

class ControlGroup {
public:
    /// Learned: one Model and one Controller for `members` (whose learned configurations are equal).
    /// Scripted: each member's own ScriptedController. Throws i2a::Error for a bad controller config.
    explicit ControlGroup(std::vector<Member*> members);
    ~ControlGroup();
    ControlGroup(const ControlGroup&) = delete;
    ControlGroup& operator=(const ControlGroup&) = delete;

    void start();
    void stop();
    const std::vector<Member*>& members() const noexcept { return members_; }
    /// "learned tiny fp32 (avx512-vnni)" or "scripted".
    std::string describe() const;

    /// Makes the controller thread look at its agents again (a waiting agent's instruction came).
    void wake() noexcept;

private:
    void run();
    void drain(const std::vector<std::size_t>& ready);
    /// Waits for observations; fills `stepping` with the members that step now. False on a timeout.
    bool gather(std::vector<std::size_t>& stepping);
    /// Prepares member i for the step on its fresh observation; false when it does not step.
    bool prepare(std::size_t i);
    void consume_instruction(Member& m, std::size_t i);
    void step_learned(const std::vector<std::size_t>& stepping);
    void step_scripted(const std::vector<std::size_t>& stepping);
    /// Writes the action; with `gate`, applies the stop gating to the instruction in force.
    void finish(Member& m, std::size_t i, std::int32_t discrete, const float* continuous,
                std::uint32_t continuous_size, float p_stop, bool scripted_stop, bool gate);
    void publish_stop(Member& m, std::size_t i, float p_stop, msg::StopCause cause);
    void start_waiting(Member& m, std::uint64_t step);

    std::vector<Member*> members_;
    bool learned_ = false;
    std::shared_ptr<const controller::Model> model_;
    std::unique_ptr<controller::Controller> controller_;
    std::vector<controller::Observation> views_;
    std::vector<controller::Setpoint> setpoints_;
    std::vector<controller::StepResult> results_;
    mw::WaitSet waitset_;
    std::vector<std::size_t> ready_;
    msg::Observation incoming_;
    std::atomic<bool> stopping_{false};
    std::thread thread_;
};

/// The equality under which agents share a controller pass.
bool same_learned_controller(const controller::ControllerConfig& a, const controller::ControllerConfig& b);

}  // namespace i2a::agent
