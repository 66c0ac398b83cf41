#include "i2a/agent/registry.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "i2a/core/error.hpp"

namespace i2a::agent {

EnvironmentParams::EnvironmentParams(std::string file, int line, std::map<std::string, Value> values)
    : file_(std::move(file)), line_(line), values_(std::move(values)) {}

void EnvironmentParams::fail(const std::string& key, const std::string& message) const {
    const auto it = key.empty() ? values_.end() : values_.find(key);
    const int line = it != values_.end() ? it->second.line : line_;
    throw ConfigError(file_, line, key.empty() ? "environment.params" : "environment.params." + key, message);
}

const EnvironmentParams::Value& EnvironmentParams::at(const std::string& key) const { return values_.at(key); }

std::int64_t EnvironmentParams::get_int(const std::string& key, std::int64_t fallback, std::int64_t min,
                                        std::int64_t max) const {
    if (!has(key)) return fallback;
    const Value& v = at(key);
    if (v.list || v.items.size() != 1) fail(key, "expected a single integer");
    const std::string& text = v.items.front();
    errno = 0;
    char* end = nullptr;
    const long long n = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end == nullptr || *end != '\0' || errno != 0) fail(key, "expected an integer, got '" + text + "'");
    if (n < min || n > max) {
        fail(key, "value " + text + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return n;
}

double EnvironmentParams::get_double(const std::string& key, double fallback, double min, double max) const {
    if (!has(key)) return fallback;
    const Value& v = at(key);
    if (v.list || v.items.size() != 1) fail(key, "expected a single number");
    const std::string& text = v.items.front();
    char* end = nullptr;
    const double d = std::strtod(text.c_str(), &end);
    if (text.empty() || end == nullptr || *end != '\0') fail(key, "expected a number, got '" + text + "'");
    if (!(d >= min && d <= max)) {
        fail(key, "value " + text + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return d;
}

bool EnvironmentParams::get_bool(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const std::string s = get_string(key, "");
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    fail(key, "expected true or false, got '" + s + "'");
}

std::string EnvironmentParams::get_string(const std::string& key, const std::string& fallback) const {
    if (!has(key)) return fallback;
    const Value& v = at(key);
    if (v.list || v.items.size() != 1) fail(key, "expected a single value, not a list");
    return v.items.front();
}

std::string EnvironmentParams::get_choice(const std::string& key, const std::string& fallback,
                                          std::initializer_list<const char*> choices) const {
    const std::string s = get_string(key, fallback);
    std::string list;
    for (const char* c : choices) {
        if (s == c) return s;
        list += (list.empty() ? "" : ", ") + std::string(c);
    }
    fail(key, "unknown value '" + s + "' (expected one of: " + list + ")");
}

std::vector<std::string> EnvironmentParams::get_list(const std::string& key) const {
    if (!has(key)) return {};
    return at(key).items;
}

void EnvironmentParams::expect_keys(std::initializer_list<const char*> known) const {
    for (const auto& entry : values_) {
        const std::string& key = entry.first;  // a structured binding cannot be captured before C++20 (clang)
        if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) != known.end()) continue;
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        fail(key, "unknown key (expected one of: " + (list.empty() ? std::string("none") : list) + ")");
    }
}

void EnvironmentRegistry::add(EnvironmentKind kind) {
    for (const auto& k : kinds_) {
        if (k.name == kind.name) throw Error("environment kind '" + kind.name + "' is registered twice");
    }
    kinds_.push_back(std::move(kind));
}

const EnvironmentKind& EnvironmentRegistry::at(const std::string& name, const std::string& file, int line,
                                               const std::string& key) const {
    for (const auto& k : kinds_) {
        if (k.name == name) return k;
    }
    std::string list;
    for (const auto& n : names()) list += (list.empty() ? "" : ", ") + n;
    throw ConfigError(file, line, key, "unknown environment '" + name + "' (known: " + list + ")");
}

std::vector<std::string> EnvironmentRegistry::names() const {
    std::vector<std::string> out;
    for (const auto& k : kinds_) out.push_back(k.name);
    return out;
}

EnvironmentRegistry EnvironmentRegistry::builtin() {
    EnvironmentRegistry r;
    r.add(point_world_kind());
    return r;
}

}  // namespace i2a::agent
