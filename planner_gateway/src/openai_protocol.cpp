#include "openai_protocol.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

namespace i2a::planner {

using nlohmann::json;

namespace {

std::string trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) return {};
    const auto last = s.find_last_not_of(" \t\r\n");
    return s.substr(first, last - first + 1);
}

// Local models often wrap the object in a Markdown fence even when told not to.
std::string strip_fence(const std::string& content) {
    std::string s = trim(content);
    if (s.rfind("```", 0) != 0) return s;
    const auto newline = s.find('\n');
    if (newline == std::string::npos) return s;
    s = s.substr(newline + 1);
    const auto fence = s.rfind("```");
    if (fence != std::string::npos) s = s.substr(0, fence);
    return trim(s);
}

bool looks_like_refusal(const std::string& content) {
    std::string head = trim(content).substr(0, 40);
    std::transform(head.begin(), head.end(), head.begin(), [](unsigned char c) { return std::tolower(c); });
    for (const char* p : {"i'm sorry", "i am sorry", "sorry,", "i can't", "i cannot", "i won't", "i will not",
                          "as an ai"}) {
        if (head.rfind(p, 0) == 0) return true;
    }
    return false;
}

std::string cut(const std::string& s, std::size_t n) { return s.size() <= n ? s : s.substr(0, n) + "..."; }

// Text of a message `content`, which is a string or a list of {"type": "text", "text": ...} parts.
std::optional<std::string> content_text(const json& content) {
    if (content.is_string()) return content.get<std::string>();
    if (!content.is_array()) return std::nullopt;
    std::string out;
    for (const json& part : content) {
        if (part.is_object() && part.value("type", "") == "text" && part.contains("text") && part["text"].is_string()) {
            out += part["text"].get<std::string>();
        }
    }
    return out;
}

ReplyFailure fail(FailureKind kind, std::string message) { return ReplyFailure{kind, std::move(message), false}; }
ReplyFailure content_fail(FailureKind kind, std::string message) { return ReplyFailure{kind, std::move(message), true}; }

// The end of the balanced object that starts at text[begin] == '{' (one past its '}'), braces in
// JSON strings skipped; npos when it never closes.
std::size_t object_end(const std::string& text, std::size_t begin) {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = begin; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') {
                ++i;
            } else if (c == '"') {
                in_string = false;
            }
        } else if (c == '"') {
            in_string = true;
        } else if (c == '{') {
            ++depth;
        } else if (c == '}' && --depth == 0) {
            return i + 1;
        }
    }
    return std::string::npos;
}

}  // namespace

std::string build_request_body(const RequestInput& in) {
    json user_content = json::array();
    for (const ImagePart& image : in.images) {
        user_content.push_back({{"type", "image_url"}, {"image_url", {{"url", image.url}, {"detail", image.detail}}}});
    }
    user_content.push_back({{"type", "text"}, {"text", in.user_text}});
    json body = {
        {"model", in.model},
        {"messages", json::array({{{"role", "system"}, {"content", in.system_text}},
                                  {{"role", "user"}, {"content", user_content}}})},
        {"temperature", in.temperature},
        {"max_tokens", in.max_tokens},
    };
    if (in.json_object) body["response_format"] = {{"type", "json_object"}};
    return body.dump();
}

std::vector<std::string> embedded_objects(const std::string& text) {
    std::vector<std::string> out;
    for (std::size_t i = text.find('{'); i != std::string::npos; i = text.find('{', i + 1)) {
        const std::size_t end = object_end(text, i);
        if (end == std::string::npos) continue;
        std::string candidate = text.substr(i, end - i);
        const json parsed = json::parse(candidate, nullptr, false);
        if (parsed.is_discarded() || !parsed.is_object()) continue;  // a brace of the prose
        out.push_back(std::move(candidate));
        i = end - 1;
    }
    return out;
}

TokenUsage reply_usage(const std::string& body) {
    TokenUsage u;
    const json envelope = json::parse(body, nullptr, false);
    if (envelope.is_discarded() || !envelope.is_object() || !envelope.contains("usage")) return u;
    const json& usage = envelope["usage"];
    if (!usage.is_object()) return u;
    auto count = [&usage](const char* key) -> std::uint64_t {
        if (!usage.contains(key) || !usage[key].is_number_integer()) return 0;
        const auto v = usage[key].get<std::int64_t>();
        return v > 0 ? static_cast<std::uint64_t>(v) : 0;
    };
    u.prompt = count("prompt_tokens");
    u.completion = count("completion_tokens");
    return u;
}

std::string reply_content(const std::string& body) {
    const json envelope = json::parse(body, nullptr, false);
    if (envelope.is_discarded() || !envelope.is_object() || !envelope.contains("choices")) return {};
    const json& choices = envelope["choices"];
    if (!choices.is_array() || choices.empty() || !choices[0].is_object() || !choices[0].contains("message")) return {};
    const json& message = choices[0]["message"];
    if (!message.is_object() || !message.contains("content")) return {};
    return content_text(message["content"]).value_or("");
}

std::variant<PlannerReply, ReplyFailure> parse_reply(const std::string& body, bool emit_call,
                                                     const PlannerLimits& limits) {
    json envelope;
    try {
        envelope = json::parse(body);
    } catch (const json::parse_error& e) {
        if (e.byte >= body.size()) return fail(FailureKind::Truncated, "reply body ends in the middle of its JSON");
        return fail(FailureKind::MalformedJson, "reply body is not JSON: " + cut(body, 120));
    } catch (const json::exception& e) {
        // A number beyond a double (1e999) is out_of_range, not a parse_error.
        return fail(FailureKind::MalformedJson, std::string("reply body is not usable JSON (") + e.what() + "): " + cut(body, 120));
    }
    if (!envelope.is_object()) return fail(FailureKind::MalformedJson, "reply body is not a JSON object");
    if (envelope.contains("error") && !envelope.contains("choices")) {
        return fail(FailureKind::MalformedJson, "reply carries an error instead of choices: " + cut(envelope["error"].dump(), 200));
    }
    if (!envelope.contains("choices") || !envelope["choices"].is_array() || envelope["choices"].empty() ||
        !envelope["choices"][0].is_object()) {
        return fail(FailureKind::MalformedJson, "reply has no 'choices[0]'");
    }
    const json& choice = envelope["choices"][0];
    const std::string finish = choice.contains("finish_reason") && choice["finish_reason"].is_string()
                                   ? choice["finish_reason"].get<std::string>()
                                   : std::string();
    if (!choice.contains("message") || !choice["message"].is_object()) {
        return fail(FailureKind::MalformedJson, "reply has no 'choices[0].message'");
    }
    const json& message = choice["message"];
    if (message.contains("refusal") && message["refusal"].is_string() && !message["refusal"].get<std::string>().empty()) {
        return fail(FailureKind::Refusal, "the model refused: " + cut(message["refusal"].get<std::string>(), 200));
    }
    if (finish == "content_filter") return fail(FailureKind::Refusal, "the reply was stopped by a content filter");
    const auto text = message.contains("content") ? content_text(message["content"]) : std::nullopt;
    if (!text) return fail(FailureKind::MalformedJson, "reply message has no text content");

    const std::string content = strip_fence(*text);
    json fields = json::parse(content, nullptr, false);
    if (fields.is_discarded()) {
        // Prose around the object (or before it) is common without JSON mode: take the one object.
        const std::vector<std::string> objects = embedded_objects(content);
        bool ambiguous = false;
        for (const std::string& o : objects) ambiguous = ambiguous || json::parse(o) != json::parse(objects.front());
        if (ambiguous) {
            return content_fail(FailureKind::MalformedJson,
                                "reply content holds " + std::to_string(objects.size()) +
                                    " different JSON objects; which one is the answer is ambiguous: " + cut(content, 200));
        }
        if (!objects.empty()) {
            fields = json::parse(objects.front());
        } else {
            if (finish == "length") {
                return content_fail(FailureKind::Truncated, "reply was cut off at max_tokens: " + cut(content, 120));
            }
            if (looks_like_refusal(content)) {
                return content_fail(FailureKind::Refusal, "the model refused: " + cut(content, 200));
            }
            const std::size_t brace = content.find('{');
            if (brace != std::string::npos && object_end(content, brace) == std::string::npos) {
                return content_fail(FailureKind::Truncated,
                                    "reply content ends in the middle of its JSON: " + cut(content, 120));
            }
            return content_fail(FailureKind::MalformedJson,
                                "reply content holds no JSON object: " + cut(content, 120));
        }
    }
    if (!fields.is_object()) return content_fail(FailureKind::MalformedJson, "reply content is JSON but not an object");

    PlannerReply reply;
    if (!fields.contains("instruction")) return content_fail(FailureKind::MissingField, "reply lacks the field 'instruction'");
    if (!fields["instruction"].is_string()) {
        return content_fail(FailureKind::MissingField, "reply field 'instruction' must be a string");
    }
    reply.instruction = trim(fields["instruction"].get<std::string>());
    if (fields.contains("emit") && !fields["emit"].is_null()) {
        if (!fields["emit"].is_boolean()) return content_fail(FailureKind::MissingField, "reply field 'emit' must be true or false");
        reply.emit = fields["emit"].get<bool>();
    }
    if (fields.contains("plan") && !fields["plan"].is_null()) {
        if (fields["plan"].is_string()) {
            reply.plan = fields["plan"].get<std::string>();
        } else if (fields["plan"].is_array()) {
            // Some models answer a list of subgoals; keep it as numbered lines.
            std::string joined;
            int i = 1;
            for (const json& step : fields["plan"]) {
                joined += std::to_string(i++) + ". " + (step.is_string() ? step.get<std::string>() : step.dump()) + "\n";
            }
            reply.plan = trim(joined);
        } else {
            return content_fail(FailureKind::MissingField, "reply field 'plan' must be a string");
        }
    } else if (!emit_call) {
        return content_fail(FailureKind::MissingField, "reply lacks the field 'plan'");
    }
    if (fields.contains("reasoning") && !fields["reasoning"].is_null()) {
        if (!fields["reasoning"].is_string()) return content_fail(FailureKind::MissingField, "reply field 'reasoning' must be a string");
        reply.reasoning = trim(fields["reasoning"].get<std::string>());
    }
    if (fields.contains("confidence") && !fields["confidence"].is_null()) {
        if (!fields["confidence"].is_number()) {
            return content_fail(FailureKind::MissingField, "reply field 'confidence' must be a number");
        }
        reply.confidence = std::clamp(fields["confidence"].get<double>(), 0.0, 1.0);
    }
    if (fields.contains("message") && !fields["message"].is_null()) {
        const json& m = fields["message"];
        if (!m.is_object() || !m.contains("to") || !m["to"].is_string() || !m.contains("text") || !m["text"].is_string()) {
            return content_fail(FailureKind::MissingField, "reply field 'message' must be {\"to\": string, \"text\": string}");
        }
        const std::string msg_text = trim(m["text"].get<std::string>());
        if (!msg_text.empty()) reply.message = ChatOut{trim(m["to"].get<std::string>()), msg_text};
    }
    if (reply.instruction.empty() && (emit_call || reply.emit)) {
        return content_fail(FailureKind::EmptyInstruction, "reply instruction is empty");
    }
    if (reply.instruction.size() > limits.max_instruction_chars) {
        return content_fail(FailureKind::InstructionTooLong, "reply instruction has " + std::to_string(reply.instruction.size()) +
                                                         " characters, more than max_instruction_chars " +
                                                         std::to_string(limits.max_instruction_chars));
    }
    return reply;
}

}  // namespace i2a::planner
