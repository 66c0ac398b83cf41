// The instruction parser: free text to one of the four commands, or a reason for refusing it.
#include "i2a/coop_switches/vocabulary.hpp"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <vector>

namespace i2a::coop {

namespace {

using Tokens = std::vector<std::string>;
using Phrase = std::initializer_list<const char*>;

constexpr std::size_t max_chars = 300;
const char* const vocabulary =
    "say one of: 'go to switch K', 'wait on your switch', 'go to the exit', 'wait [N steps]'";

// Lower case; letters, digits, '_' and '-' make words, everything else separates them.
Tokens tokenize(std::string_view text) {
    Tokens out;
    std::string word;
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (std::isalnum(c) || ch == '_' || ch == '-') {
            word += static_cast<char>(std::tolower(c));
        } else if (!word.empty()) {
            out.push_back(std::move(word));
            word.clear();
        }
    }
    if (!word.empty()) out.push_back(std::move(word));
    return out;
}

void strip_fillers(Tokens& t) {
    const Phrase leading = {"please", "now", "ok", "okay", "then", "and", "so"};
    const Phrase trailing = {"please", "now"};
    auto in = [](const std::string& w, Phrase set) {
        return std::any_of(set.begin(), set.end(), [&](const char* s) { return w == s; });
    };
    while (!t.empty() && in(t.front(), leading)) t.erase(t.begin());
    while (!t.empty() && in(t.back(), trailing)) t.pop_back();
}

// Matches `phrase` at t[i..]; advances i on success.
bool take(const Tokens& t, std::size_t& i, Phrase phrase) {
    std::size_t j = i;
    for (const char* w : phrase) {
        if (j >= t.size() || t[j] != w) return false;
        ++j;
    }
    i = j;
    return true;
}

// The first of `phrases` that matches at t[i..] (advancing i), if any.
bool take_any(const Tokens& t, std::size_t& i, std::initializer_list<Phrase> phrases) {
    return std::any_of(phrases.begin(), phrases.end(), [&](Phrase p) { return take(t, i, p); });
}

bool is_number(const std::string& w) {
    return !w.empty() && w.size() <= 9 && std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string joined(const Tokens& t, std::size_t from, std::size_t to) {
    std::string s;
    for (std::size_t i = from; i < to && i < t.size(); ++i) s += (s.empty() ? "" : " ") + t[i];
    return s;
}

ParsedInstruction ok(CoopInstruction::Command c, int k = -1, std::uint32_t n = 0) {
    return ParsedInstruction{CoopInstruction{c, k, n}, {}};
}

ParsedInstruction refuse(std::string why) { return ParsedInstruction{std::nullopt, std::move(why)}; }

const std::initializer_list<Phrase> move_verbs = {{"go", "to"},   {"move", "to"},  {"walk", "to"},
                                                  {"head", "to"}, {"head", "for"}, {"run", "to"},
                                                  {"get", "to"},  {"make", "for"}, {"reach"}};

std::optional<ParsedInstruction> hold_rule(const Tokens& t) {
    std::size_t i = 0;
    const bool on = take_any(t, i, {{"wait", "on"}, {"stay", "on"}, {"stand", "on"}, {"remain", "on"}}) ||
                    take_any(t, i, {{"hold"}, {"keep"}});
    if (!on) return std::nullopt;
    if (i == t.size() && t[0] == "hold") return ok(CoopInstruction::Command::HoldSwitch);  // "hold"
    take_any(t, i, {{"your"}, {"the"}});
    if (take_any(t, i, {{"switch"}, {"position"}}) && i == t.size()) {
        if (t[i - 1] == "position" && t[0] != "hold") return std::nullopt;
        return ok(CoopInstruction::Command::HoldSwitch);
    }
    return std::nullopt;
}

std::optional<ParsedInstruction> switch_rule(const Tokens& t) {
    std::size_t i = 0;
    if (!take_any(t, i, move_verbs)) {
        take_any(t, i, {{"get", "on"}, {"go", "on"}, {"step", "on"}, {"stand", "on"}, {"take"}, {"occupy"}});
    }
    take(t, i, {"the"});
    if (!take(t, i, {"switch"})) return std::nullopt;
    const std::string said = joined(t, 0, i);
    take_any(t, i, {{"number"}, {"no"}});
    if (i >= t.size()) return refuse("which switch? '" + said + "' needs a number: 'go to switch K'");
    const std::string& k = t[i];
    if (!is_number(k)) return refuse("'" + k + "' is not a switch number (0, 1, 2, ...): 'go to switch K'");
    ++i;
    if (i < t.size()) {
        return refuse("one instruction at a time: '" + joined(t, i, t.size()) + "' after '" + joined(t, 0, i) + "'");
    }
    return ok(CoopInstruction::Command::GoToSwitch, std::stoi(k));
}

std::optional<ParsedInstruction> exit_rule(const Tokens& t) {
    for (Phrase p : {Phrase{"exit"}, Phrase{"leave"}, Phrase{"leave", "the", "room"},
                     Phrase{"leave", "the", "start", "room"}, Phrase{"go", "through", "the", "door"}}) {
        std::size_t j = 0;
        if (take(t, j, p) && j == t.size()) return ok(CoopInstruction::Command::GoToExit);
    }
    std::size_t i = 0;
    if (!take_any(t, i, move_verbs)) return std::nullopt;
    take(t, i, {"the"});
    if (!take(t, i, {"exit"})) return std::nullopt;
    take(t, i, {"room"});
    if (i != t.size()) return std::nullopt;
    return ok(CoopInstruction::Command::GoToExit);
}

std::optional<ParsedInstruction> wait_rule(const Tokens& t) {
    std::size_t i = 0;
    if (!take_any(t, i,
                  {{"stay", "put"}, {"stay", "here"}, {"do", "nothing"}, {"wait"}, {"stay"}, {"pause"}, {"idle"}})) {
        return std::nullopt;
    }
    const bool for_ = take(t, i, {"for"});
    if (i == t.size()) {
        if (for_) return refuse("wait for how long? say 'wait N steps'");
        return ok(CoopInstruction::Command::Wait);
    }
    if (!is_number(t[i])) return std::nullopt;
    const long n = std::stol(t[i]);
    ++i;
    take_any(t, i, {{"steps"}, {"step"}, {"turns"}, {"turn"}});
    if (i != t.size()) return std::nullopt;
    if (n < 1 || n > static_cast<long>(max_wait_steps)) {
        return refuse("wait " + std::to_string(n) + " steps: N must be 1 to " + std::to_string(max_wait_steps));
    }
    return ok(CoopInstruction::Command::Wait, -1, static_cast<std::uint32_t>(n));
}

}  // namespace

ParsedInstruction parse_instruction(std::string_view text) {
    if (text.size() > max_chars) {
        return refuse("instruction too long (" + std::to_string(text.size()) + " characters, at most " +
                      std::to_string(max_chars) + ")");
    }
    Tokens t = tokenize(text);
    strip_fillers(t);
    if (t.empty()) return refuse(std::string("empty instruction; ") + vocabulary);
    for (auto rule : {hold_rule, switch_rule, exit_rule, wait_rule}) {
        if (auto r = rule(t)) return *r;
    }
    std::string shown(text.substr(0, 60));
    if (text.size() > 60) shown += "...";
    return refuse("not an instruction of this puzzle: '" + shown + "'; " + vocabulary);
}

std::string to_text(const CoopInstruction& in) {
    switch (in.command) {
        case CoopInstruction::Command::GoToSwitch:
            return "go to switch " + std::to_string(in.switch_index);
        case CoopInstruction::Command::HoldSwitch:
            return "wait on your switch";
        case CoopInstruction::Command::GoToExit:
            return "go to the exit";
        case CoopInstruction::Command::Wait:
            if (in.wait_steps == 0) return "wait";
            return "wait " + std::to_string(in.wait_steps) + (in.wait_steps == 1 ? " step" : " steps");
    }
    return "wait";
}

}  // namespace i2a::coop
