// i2a — the scripted controller for the warehouse fleet simulator (examples/existing_dds_app).
//
// It drives one robot from that robot's observations alone (features and map image, see the
// simulator's README) and understands a small instruction vocabulary:
//
//   dock                      drive to the robot's own charging dock ("Return to your charging dock." too)
//   go to X Y                 drive to column X, row Y ("go to (3, 6)", "go to cell 3 6")
//   move DIR [N]              N cells (default 1) north/east/south/west (or up/right/down/left)
//   wait [N]                  stay N steps (default 1)
//
// Driving plans a shortest path on the map image each step, around racks and, where it can, around
// the other robots; when every path is blocked by robots it waits for them to move on.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "i2a/agent/scripted_controller.hpp"

namespace i2a::dds_app {

/// The environment kind a scenario names for this simulator.
inline constexpr const char* fleet_environment_kind = "fleet";

/// One line per instruction form, as above (for planners' prompts and refusals).
const char* fleet_vocabulary() noexcept;

/// The scripted controller of one fleet robot. Not thread-safe; one instance per robot.
///
/// `stopped` is true on exactly one step per instruction: the step at which it is found complete
/// (the robot at its goal, the N-th cell moved or waited, or a `move` that reached a wall or rack).
/// Until the next set_instruction the robot then stays, with p_stop 1. With no instruction in
/// force it stays, with p_stop 0. Every Decision is discrete (0 stay, 1 north, 2 east, 3 south,
/// 4 west).
class FleetController final : public agent::ScriptedController {
  public:
    FleetController() = default;

    /// Parses `text` (case and punctuation do not matter). Returns "" when understood; otherwise why
    /// not, naming the vocabulary, and the previous instruction is no longer in force.
    std::string set_instruction(const std::string& text) override;
    void clear_instruction() override;
    /// A new episode: an instruction not yet complete starts over (counts from zero); a completed
    /// one stays complete, so the runtime sees one stop per instruction.
    void reset() override;
    /// One step. An observation without this simulator's 13 features gives a stay; one without a
    /// usable map image is planned on the known floor plan, with other robots seen only next to it.
    Decision step(const msg::Observation& observation) override;

    /// The instruction in force as understood ("dock", "go to 3 6", "move north 2", "wait 4"), or "".
    const std::string& instruction() const noexcept { return canonical_; }

  private:
    enum class Kind : std::uint8_t { None, Dock, GoTo, Move, Wait, Complete };

    Kind kind_ = Kind::None;
    int goal_x_ = 0;
    int goal_y_ = 0;
    std::int32_t direction_ = 0;
    int count_ = 0;     ///< cells to move or steps to wait
    int progress_ = 0;  ///< cells moved or steps waited so far
    bool have_last_ = false;
    int last_x_ = 0;
    int last_y_ = 0;
    std::string canonical_;
};

/// A new FleetController, for the runtime's scripted-controller factory.
std::unique_ptr<agent::ScriptedController> make_fleet_controller();

}  // namespace i2a::dds_app
