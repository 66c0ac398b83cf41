#include "yaml_node.hpp"

#include <algorithm>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace i2a::yaml {

namespace {

std::string join(std::initializer_list<const char*> items) {
    std::string out;
    for (const char* s : items) {
        if (!out.empty()) out += ", ";
        out += s;
    }
    return out;
}

int line_of(const YAML::Node& node, int fallback) {
    if (!node.IsDefined()) return fallback;
    const YAML::Mark mark = node.Mark();
    return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string child_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
}

Node parse(const std::string& text, const std::string& name) {
    try {
        YAML::Node root = YAML::Load(text);
        return Node(std::make_shared<const std::string>(name), root, "", 1);
    } catch (const YAML::Exception& e) {
        throw ConfigError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
    }
}

// A mapping key as text. YAML allows any node as a key (`? [a, b]: 1`, `{[x]: 1}`, an empty
// key); yaml-cpp throws its own exception converting those to a string, so they are refused here
// with the file, line and path of the mapping.
std::string key_text(const std::string& file, const YAML::Node& key, int fallback_line, const std::string& path) {
    if (!key.IsScalar()) {
        throw ConfigError(file, line_of(key, fallback_line), path,
                          "a key must be a plain name, not a sequence, a mapping or empty");
    }
    return key.Scalar();
}

}  // namespace

Node Node::load_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path, 0, "", "cannot open file");
    std::ostringstream text;
    text << in.rdbuf();
    return parse(text.str(), path);
}

Node Node::load_string(const std::string& text, const std::string& name) { return parse(text, name); }

Node::Node(std::shared_ptr<const std::string> file, YAML::Node node, std::string path, int line)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)), line_(line_of(node_, line)) {}

bool Node::has(const std::string& key) const {
    if (!node_.IsDefined() || !node_.IsMap()) return false;
    const YAML::Node child = node_[key];
    return child.IsDefined() && !child.IsNull();
}

Node Node::operator[](const std::string& key) const {
    if (defined() && !node_.IsMap()) fail("expected a mapping with key '" + key + "'");
    // A missing key yields yaml-cpp's "invalid" node, which throws on most calls: use a plain
    // undefined node instead so that chains like a["b"]["c"] stay safe.
    YAML::Node child(YAML::NodeType::Undefined);
    if (node_.IsDefined() && node_.IsMap()) {
        const YAML::Node found = node_[key];
        if (found.IsDefined()) child = found;
    }
    return Node(file_, child, child_path(path_, key), line_);
}

std::vector<Node> Node::elements() const {
    if (!node_.IsDefined() || !node_.IsSequence()) fail("expected a list");
    std::vector<Node> out;
    std::size_t i = 0;
    for (const YAML::Node& child : node_) {
        out.emplace_back(file_, child, path_ + "[" + std::to_string(i++) + "]", line_);
    }
    return out;
}

std::vector<std::pair<std::string, Node>> Node::entries() const {
    expect_map();
    std::vector<std::pair<std::string, Node>> out;
    for (const auto& kv : node_) {
        const std::string key = key_text(*file_, kv.first, line_, path_);
        out.emplace_back(key, Node(file_, kv.second, child_path(path_, key), line_of(kv.first, line_)));
    }
    return out;
}

void Node::expect_map() const {
    if (!node_.IsDefined() || !node_.IsMap()) fail("expected a mapping");
}

void Node::expect_keys(std::initializer_list<const char*> allowed) const {
    expect_map();
    for (const auto& kv : node_) {
        const std::string key = key_text(*file_, kv.first, line_, path_);
        bool known = false;
        for (const char* a : allowed) known = known || key == a;
        if (!known) {
            throw ConfigError(*file_, line_of(kv.first, line_), child_path(path_, key),
                              "unknown key (expected one of: " + join(allowed) + ")");
        }
    }
}

const std::vector<const char*>& scenario_sections() {
    static const std::vector<const char*> sections = {"name",  "description", "transport", "qos",     "environment",
                                                      "agents", "controller", "chat",      "run",     "security"};
    return sections;
}

void Node::expect_scenario_sections() const {
    expect_map();
    const auto& allowed = scenario_sections();
    for (const auto& kv : node_) {
        const std::string key = key_text(*file_, kv.first, line_, path_);
        if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) != allowed.end()) {
            continue;
        }
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw ConfigError(*file_, line_of(kv.first, line_), child_path(path_, key),
                          "unknown section (a scenario has: " + list + ")");
    }
}

std::string Node::scalar() const {
    if (!node_.IsDefined() || node_.IsNull()) fail("missing value");
    if (!node_.IsScalar()) fail("expected a single value, not a list or mapping");
    return node_.Scalar();
}

std::string Node::as_string() const { return scalar(); }

bool Node::as_bool() const {
    const std::string s = scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    fail("expected true or false, got '" + s + "'");
}

std::int64_t Node::as_int(std::int64_t min, std::int64_t max) const {
    const std::string s = scalar();
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno == ERANGE) fail("expected an integer, got '" + s + "'");
    if (v < min || v > max) {
        fail("value " + s + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return v;
}

double Node::as_double() const {
    const std::string s = scalar();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail("expected a number, got '" + s + "'");
    return v;
}

std::vector<std::string> Node::as_string_list() const {
    if (node_.IsScalar()) return {scalar()};
    std::vector<std::string> out;
    for (const Node& e : elements()) out.push_back(e.as_string());
    return out;
}

std::optional<std::chrono::nanoseconds> Node::as_duration() const {
    const std::string s = scalar();
    if (s == "infinite" || s == "inf") return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    const std::string unit(end);
    double scale = 0;
    if (unit == "ns") scale = 1;
    else if (unit == "us") scale = 1e3;
    else if (unit == "ms") scale = 1e6;
    else if (unit == "s") scale = 1e9;
    else if (unit == "min") scale = 60e9;
    if (end == s.c_str() || scale == 0 || !std::isfinite(v) || v < 0) {
        fail("expected a duration such as 250ms, 2s, 100us or 'infinite', got '" + s + "'");
    }
    // Nanoseconds in 64 bits reach 292 years; beyond, llround's result is unspecified (it wrapped
    // to a negative duration).
    if (v * scale >= 9.2e18) fail("duration '" + s + "' is too long (at most 292 years; or write 'infinite')");
    return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(v * scale)));
}

std::uint64_t Node::as_bytes() const {
    const std::string s = scalar();
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    const std::string unit(end);
    std::uint64_t scale = 0;
    if (unit.empty() || unit == "B") scale = 1;
    else if (unit == "KiB") scale = 1ull << 10;
    else if (unit == "MiB") scale = 1ull << 20;
    else if (unit == "GiB") scale = 1ull << 30;
    // Digits first: strtoull skips blanks and negates a '-', so " -5" would wrap to a huge count.
    if (end == s.c_str() || scale == 0 || errno == ERANGE || !std::isdigit(static_cast<unsigned char>(s[0]))) {
        fail("expected a byte count such as 65536, 150KiB or 4MiB, got '" + s + "'");
    }
    if (v > std::numeric_limits<std::uint64_t>::max() / scale) fail("byte count '" + s + "' does not fit in 64 bits");
    return v * scale;
}

std::size_t Node::as_choice(std::initializer_list<const char*> choices) const {
    const std::string s = scalar();
    std::size_t i = 0;
    for (const char* c : choices) {
        if (s == c) return i;
        ++i;
    }
    fail("unknown value '" + s + "' (expected one of: " + join(choices) + ")");
}

void Node::fail(const std::string& message) const { throw ConfigError(*file_, line_, path_, message); }

}  // namespace i2a::yaml
