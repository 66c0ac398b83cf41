#include "context_text.hpp"

#include <cstdio>

namespace i2a::planner {

namespace {

const char* cause_text(msg::StopCause cause) {
    switch (cause) {
        case msg::StopCause::Head: return "stop head";
        case msg::StopCause::Timer: return "step budget ran out";
        case msg::StopCause::Stuck: return "no progress detected";
    }
    return "unknown cause";
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

}  // namespace

std::string feedback_text(const PlannerContext& c) {
    if (!c.last_stop) {
        if (c.instruction_id == 0) return "no instruction issued yet";
        return "executing instruction #" + std::to_string(c.instruction_id) + " since step " +
               std::to_string(c.instruction_step);
    }
    const msg::StopEvent& s = *c.last_stop;
    std::string out = "instruction #" + std::to_string(s.instruction_id);
    if (s.instruction_id == c.instruction_id && !c.instruction.empty()) out += " '" + c.instruction + "'";
    out += " finished at step " + std::to_string(s.step) + " (" + cause_text(s.cause) + ", p_stop " +
           number(s.p_stop) + ")";
    return out;
}

std::string text_state(const PlannerContext& c, std::size_t max_features, std::size_t quote_chars) {
    if (!c.observation) return "no observation yet";
    const msg::Observation& o = *c.observation;
    std::string out = "step " + std::to_string(o.step) + "; reward " + number(o.reward);
    if (o.done) out += "; episode done";
    if (!o.text_state.empty() && quote_chars == 0) out += "; " + o.text_state;
    if (max_features > 0 && !o.features.empty()) {
        out += "; features [";
        const std::size_t n = std::min(max_features, o.features.size());
        for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + number(o.features[i]);
        if (n < o.features.size()) out += ", ... (" + std::to_string(o.features.size()) + " values)";
        out += "]";
    }
    // Last, so that the block's closing line is a line of its own.
    if (!o.text_state.empty() && quote_chars > 0) {
        out += "; the environment's text:\n" + quote_untrusted("environment text", o.text_state, quote_chars);
    }
    return out;
}

std::string chat_line(const msg::ChatMessage& m, const std::string& self) {
    const std::string from = m.sender == self ? "you" : m.sender;
    const std::string to = m.recipient == self ? "you" : m.recipient;
    return "[round " + std::to_string(m.round) + "] " + from + " -> " + to + ": " + m.text;
}

std::string chat_lines(const std::deque<msg::ChatMessage>& messages, const std::string& self, const char* empty,
                       std::size_t quote_chars) {
    if (messages.empty()) return empty;
    std::string out;
    for (const auto& m : messages) {
        std::string line;
        if (quote_chars == 0) {
            line = chat_line(m, self);
        } else {
            const std::string to = m.recipient == self ? "you" : m.recipient;
            const std::string label = m.sender == self ? "you said (round " + std::to_string(m.round) + ", to " + to + ")"
                                                       : m.sender + " says (round " + std::to_string(m.round) + ", to " + to + ")";
            line = quote_untrusted(label, m.text, quote_chars);
        }
        out += (out.empty() ? "" : "\n") + line;
    }
    return out;
}

namespace {

// "<<" -> "<\<", ">>" -> ">\>", repeatedly (so "<<<" cannot leave a pair); control characters
// other than newline and tab (and, in a label, newline and tab too) -> space.
std::string defuse(const std::string& text, bool one_line) {
    std::string out;
    out.reserve(text.size() + 8);
    for (char ch : text) {
        const auto u = static_cast<unsigned char>(ch);
        if (u < 0x20 || u == 0x7f) {
            if (one_line || (ch != '\n' && ch != '\t')) ch = ' ';
        }
        if ((ch == '<' || ch == '>') && !out.empty() && out.back() == ch) out += '\\';
        out += ch;
    }
    return out;
}

}  // namespace

std::string quote_untrusted(const std::string& label, const std::string& text, std::size_t max_bytes) {
    const bool cut = text.size() > max_bytes;
    std::string body = defuse(cut_utf8(text, max_bytes), false);
    if (cut) body += " [cut]";
    return "<<" + defuse(cut_utf8(label, 80), true) + ">>\n" + body + "\n<<end>>";
}

std::string cut_utf8(const std::string& s, std::size_t n) {
    if (s.size() <= n) return s;
    std::size_t end = n;
    while (end > 0 && (static_cast<unsigned char>(s[end]) & 0xC0) == 0x80) --end;
    return s.substr(0, end);
}

}  // namespace i2a::planner
