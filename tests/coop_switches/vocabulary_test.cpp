// The instruction vocabulary: phrasings that are understood and texts that are refused, with why.
#include "i2a/coop_switches/vocabulary.hpp"

#include <gtest/gtest.h>

namespace i2a::coop {
namespace {

using Command = CoopInstruction::Command;

struct Case {
    const char* text;
    Command command;
    int switch_index;
    std::uint32_t wait_steps;
};

class Understood : public ::testing::TestWithParam<Case> {};

TEST_P(Understood, AsTheCommand) {
    const Case c = GetParam();
    const ParsedInstruction p = parse_instruction(c.text);
    ASSERT_TRUE(p.instruction) << c.text << ": " << p.error;
    EXPECT_EQ(p.instruction->command, c.command) << c.text;
    EXPECT_EQ(p.instruction->switch_index, c.switch_index) << c.text;
    EXPECT_EQ(p.instruction->wait_steps, c.wait_steps) << c.text;
    EXPECT_TRUE(p.error.empty());
}

INSTANTIATE_TEST_SUITE_P(
    CoopSwitchesPhrasings, Understood,
    ::testing::Values(
        Case{"go to switch 3", Command::GoToSwitch, 3, 0}, Case{"Go to switch 3.", Command::GoToSwitch, 3, 0},
        Case{"  please GO TO THE SWITCH 12 now ", Command::GoToSwitch, 12, 0},
        Case{"move to switch #0", Command::GoToSwitch, 0, 0},
        Case{"walk to switch number 4", Command::GoToSwitch, 4, 0},
        Case{"head for switch 7!", Command::GoToSwitch, 7, 0}, Case{"Stand on switch 2", Command::GoToSwitch, 2, 0},
        Case{"take switch 5", Command::GoToSwitch, 5, 0}, Case{"switch 1", Command::GoToSwitch, 1, 0},
        Case{"OK, then reach switch 31.", Command::GoToSwitch, 31, 0},
        Case{"wait on your switch", Command::HoldSwitch, -1, 0},
        Case{"Stay on the switch.", Command::HoldSwitch, -1, 0}, Case{"hold your switch", Command::HoldSwitch, -1, 0},
        Case{"hold position", Command::HoldSwitch, -1, 0}, Case{"Hold.", Command::HoldSwitch, -1, 0},
        Case{"keep your switch", Command::HoldSwitch, -1, 0}, Case{"go to the exit", Command::GoToExit, -1, 0},
        Case{"Head for the exit!", Command::GoToExit, -1, 0}, Case{"go to exit room", Command::GoToExit, -1, 0},
        Case{"exit", Command::GoToExit, -1, 0}, Case{"leave the room", Command::GoToExit, -1, 0},
        Case{"go through the door", Command::GoToExit, -1, 0}, Case{"wait", Command::Wait, -1, 0},
        Case{"Wait.", Command::Wait, -1, 0}, Case{"stay put", Command::Wait, -1, 0},
        Case{"do nothing", Command::Wait, -1, 0}, Case{"wait 3 steps", Command::Wait, -1, 3},
        Case{"wait for 1 step", Command::Wait, -1, 1}, Case{"pause 10", Command::Wait, -1, 10},
        Case{"stay 1000 turns", Command::Wait, -1, 1000}));

TEST(CoopSwitchesVocabulary, RefusesWithAReason) {
    auto error_of = [](const std::string& text) {
        const ParsedInstruction p = parse_instruction(text);
        EXPECT_FALSE(p.instruction) << text;
        return p.error;
    };
    EXPECT_NE(error_of("").find("empty instruction"), std::string::npos);
    EXPECT_NE(error_of(" please ").find("empty instruction"), std::string::npos);
    EXPECT_NE(error_of("go to switch").find("which switch?"), std::string::npos);
    EXPECT_NE(error_of("go to switch three").find("'three' is not a switch number"), std::string::npos);
    EXPECT_NE(error_of("go to switch -1").find("'-1' is not a switch number"), std::string::npos);
    EXPECT_NE(error_of("go to switch 2 and then go to the exit").find("one instruction at a time"), std::string::npos);
    EXPECT_NE(error_of("wait 0 steps").find("N must be 1 to 1000"), std::string::npos);
    EXPECT_NE(error_of("wait 1001 steps").find("N must be 1 to 1000"), std::string::npos);
    EXPECT_NE(error_of("wait for").find("how long"), std::string::npos);
    const std::string unknown = error_of("jump over the wall");
    EXPECT_NE(unknown.find("not an instruction of this puzzle: 'jump over the wall'"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("'go to switch K', 'wait on your switch', 'go to the exit', 'wait [N steps]'"),
              std::string::npos);
    EXPECT_NE(error_of("go to the kitchen").find("not an instruction"), std::string::npos);
    EXPECT_NE(error_of("wait on your position").find("not an instruction"), std::string::npos);
    EXPECT_NE(error_of(std::string(301, 'a')).find("too long (301 characters"), std::string::npos);
}

TEST(CoopSwitchesVocabulary, CanonicalTextsParseBack) {
    for (const CoopInstruction in :
         {CoopInstruction{Command::GoToSwitch, 9, 0}, CoopInstruction{Command::HoldSwitch, -1, 0},
          CoopInstruction{Command::GoToExit, -1, 0}, CoopInstruction{Command::Wait, -1, 0},
          CoopInstruction{Command::Wait, -1, 1}, CoopInstruction{Command::Wait, -1, 7}}) {
        const std::string text = to_text(in);
        const ParsedInstruction p = parse_instruction(text);
        ASSERT_TRUE(p.instruction) << text;
        EXPECT_EQ(p.instruction->command, in.command) << text;
        EXPECT_EQ(p.instruction->switch_index, in.switch_index) << text;
        EXPECT_EQ(p.instruction->wait_steps, in.wait_steps) << text;
    }
    EXPECT_EQ(to_text({Command::GoToSwitch, 3, 0}), "go to switch 3");
    EXPECT_EQ(to_text({Command::HoldSwitch, -1, 0}), "wait on your switch");
    EXPECT_EQ(to_text({Command::GoToExit, -1, 0}), "go to the exit");
    EXPECT_EQ(to_text({Command::Wait, -1, 2}), "wait 2 steps");
}

}  // namespace
}  // namespace i2a::coop
