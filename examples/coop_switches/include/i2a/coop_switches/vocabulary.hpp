// i2a — coop_switches: the instruction vocabulary and its parser.
//
//   command      canonical text          also understood (case, punctuation and a leading
//                                        "please"/"now"/"ok"/"then" or trailing "please"/"now" do not matter)
//   GoToSwitch   "go to switch K"        move/walk/head/run/get to [the] switch K, head for switch K,
//                                        take/occupy/reach/stand on [the] switch K, switch K, "#K" for K
//   HoldSwitch   "wait on your switch"   wait/stay/stand/remain on your/the switch, hold your/the switch,
//                                        hold [your] position, keep your switch, hold
//   GoToExit     "go to the exit"        move/walk/head/run/get to [the] exit, head for the exit, exit,
//                                        leave [the room], go through the door, reach the exit
//   Wait         "wait" / "wait N steps" stay, stay put, do nothing, pause, idle, wait for N steps,
//                                        wait N, stay N steps (N in 1..1000)
//
// Anything else is refused with a reason that lists the vocabulary; a switch without a number or
// with a bad one is refused with a reason of its own.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace i2a::coop {

struct CoopInstruction {
    enum class Command : std::uint8_t { GoToSwitch, HoldSwitch, GoToExit, Wait };
    Command command = Command::Wait;
    int switch_index = -1;         ///< GoToSwitch: the switch K (0-based, as the text state numbers them)
    std::uint32_t wait_steps = 0;  ///< Wait: N; 0 = the controller's default (CoopControllerConfig::wait_steps)
};

/// The largest N of "wait N steps".
inline constexpr std::uint32_t max_wait_steps = 1000;

/// A parse: an instruction, or why the text is refused.
struct ParsedInstruction {
    std::optional<CoopInstruction> instruction;
    std::string error;
};

/// Understands `text`; refuses an empty one or one over 300 characters. Never throws.
ParsedInstruction parse_instruction(std::string_view text);

/// The canonical text: "go to switch 3", "wait on your switch", "go to the exit", "wait",
/// "wait 2 steps". parse_instruction(to_text(i)) gives i back.
std::string to_text(const CoopInstruction& instruction);

}  // namespace i2a::coop
