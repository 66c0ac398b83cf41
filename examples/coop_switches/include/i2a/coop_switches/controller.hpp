// i2a — coop_switches: the scripted controller. It executes the vocabulary (vocabulary.hpp) from
// the observation's text state alone, so it can run in any process that sees the observations.
//
//   instruction            acts                                        stopped = true when
//   go to switch K         shortest path to switch K around the others  it stands on switch K
//   wait on your switch    stays                                        the door is open (or after hold_steps)
//   go to the exit         to the deepest free cell of the exit room    it is in the exit room and no free cell
//                                                                       there lies deeper (farther from the door)
//   wait [N steps]         stays                                        N steps passed (wait_steps without N:
//                                                                       the step it is set counts as the first),
//                                                                       or the door opened during the wait
//
// A move that makes no progress for `patience` steps gives up and reports stopped too, so that
// the planner can decide again; "go to switch K" for a K the puzzle does not have stops at once.
// Right of way: an agent plans its path around every agent with a lower index and every agent
// that has not moved for two steps (it may be parked for good); it plans through the others and
// waits when one of them is in its next cell, expecting it to make way (that one plans around it).
// So of two agents that meet, exactly one goes around, and they cannot mirror each other forever.
// With no path at all it waits, and after `sidestep_after` blocked steps it steps aside (agents
// prefer different directions by index).
// After a stop it drops the instruction and stays until it gets a new one; p_stop is 1 on the
// stopping step and 0 otherwise.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "i2a/agent/scripted_controller.hpp"
#include "i2a/coop_switches/config.hpp"
#include "i2a/coop_switches/view.hpp"
#include "i2a/coop_switches/vocabulary.hpp"

namespace i2a::coop {

/// Not thread-safe: one controller loop calls it.
class CoopController final : public agent::ScriptedController {
  public:
    /// Throws i2a::ConfigError (check_config).
    explicit CoopController(const CoopControllerConfig& config = {});

    /// Returns "" when `text` is understood, else the parser's reason (or, once an observation has
    /// been seen, that switch K does not exist). A refused text leaves no instruction in force.
    std::string set_instruction(const std::string& text) override;
    void clear_instruction() override;
    void reset() override;
    /// Never throws: an observation whose text state does not parse gives a stay (counted in
    /// bad_observations, the reason in last_error).
    Decision step(const msg::Observation& observation) override;

    /// The instruction in force, if any.
    const std::optional<CoopInstruction>& instruction() const noexcept { return instruction_; }
    std::uint64_t bad_observations() const noexcept { return bad_observations_; }
    std::uint64_t gave_up() const noexcept { return gave_up_; }
    const std::string& last_error() const noexcept { return last_error_; }

  private:
    Decision finish(Decision d);
    void track_movement(const CoopView& v);

    CoopControllerConfig config_;
    std::optional<CoopInstruction> instruction_;
    std::uint64_t steps_in_force_ = 0;
    bool door_was_open_ = false;
    long best_progress_ = 0;
    std::uint64_t steps_without_progress_ = 0;
    std::uint64_t blocked_steps_ = 0;
    std::size_t switches_seen_ = 0;     // 0 until an observation was seen
    std::vector<Cell> last_agents_;     // everyone's cell at the previous observation
    std::vector<std::uint32_t> still_;  // steps each agent has not moved
    std::uint64_t bad_observations_ = 0;
    std::uint64_t gave_up_ = 0;
    std::string last_error_;
};

/// The controller the runtime makes from configuration. Throws i2a::ConfigError.
std::unique_ptr<agent::ScriptedController> make_coop_controller(const CoopControllerConfig& config = {});

}  // namespace i2a::coop
