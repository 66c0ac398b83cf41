// Claims, their finality, the hub's assignment, and the chat phrases that carry them.
#include "coordination.hpp"

#include <algorithm>
#include <tuple>

#include "navigation.hpp"

namespace i2a::coop::coord {

namespace {

constexpr std::string_view claim_prefix = "claim switch ";
constexpr std::string_view assign_prefix = "assign switch: ";

// A non-negative integer of at most 6 digits spanning all of `s`.
std::optional<int> small_number(std::string_view s) {
    if (s.empty() || s.size() > 6) return std::nullopt;
    int v = 0;
    for (const char c : s) {
        if (c < '0' || c > '9') return std::nullopt;
        v = v * 10 + (c - '0');
    }
    return v;
}

std::string_view trimmed(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\n')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\n' || s.back() == '.')) s.remove_suffix(1);
    return s;
}

}  // namespace

std::vector<int> switch_distances(const CoopView& v, Cell from) {
    CoopView closed = v;
    closed.door_open = false;
    const std::vector<int> d = nav::distances(closed, {from}, nav::Blockers{});
    std::vector<int> out;
    for (const Cell s : v.layout.switches) out.push_back(d[v.layout.index(s)]);
    return out;
}

int choose_claim(const CoopView& v, const std::vector<int>& claims, std::size_t self, int current) {
    const std::size_t n = v.layout.switches.size();
    std::vector<bool> lower(n, false), anyone(n, false);
    for (std::size_t j = 0; j < claims.size(); ++j) {
        const int c = claims[j];
        if (j == self || c < 0 || static_cast<std::size_t>(c) >= n) continue;
        anyone[static_cast<std::size_t>(c)] = true;
        if (j < self) lower[static_cast<std::size_t>(c)] = true;
    }
    if (current >= 0 && static_cast<std::size_t>(current) < n && !lower[static_cast<std::size_t>(current)]) {
        return current;
    }
    const std::vector<int> dist = switch_distances(v, v.position());
    int best = -1;
    std::tuple<bool, int> best_key{true, 0};
    for (std::size_t k = 0; k < n; ++k) {
        if (lower[k] || dist[k] < 0) continue;
        const std::tuple<bool, int> key{anyone[k], dist[k]};
        if (best < 0 || key < best_key) {
            best = static_cast<int>(k);
            best_key = key;
        }
    }
    return best;
}

bool claim_final(const std::vector<int>& claims, std::size_t self, int mine) {
    if (mine < 0) return false;
    std::vector<int> taken;
    for (std::size_t j = 0; j < self && j < claims.size(); ++j) {
        const int c = claims[j];
        if (c < 0 || std::find(taken.begin(), taken.end(), c) != taken.end()) return false;
        taken.push_back(c);
    }
    return std::find(taken.begin(), taken.end(), mine) == taken.end();
}

std::vector<int> greedy_assignment(const CoopView& v) {
    const std::size_t n = v.agents.size();
    const std::size_t m = v.layout.switches.size();
    std::vector<std::tuple<int, std::size_t, std::size_t>> pairs;  // (distance, agent, switch)
    for (std::size_t i = 0; i < n; ++i) {
        const std::vector<int> d = switch_distances(v, v.agents[i]);
        for (std::size_t k = 0; k < m; ++k) {
            if (d[k] >= 0) pairs.emplace_back(d[k], i, k);
        }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<int> out(n, -1);
    std::vector<bool> used(m, false);
    for (const auto& [d, i, k] : pairs) {
        if (out[i] >= 0 || used[k]) continue;
        out[i] = static_cast<int>(k);
        used[k] = true;
    }
    return out;
}

std::string claim_text(int k) { return std::string(claim_prefix) + std::to_string(k); }

std::optional<int> read_claim(std::string_view text) {
    text = trimmed(text);
    if (text.substr(0, claim_prefix.size()) != claim_prefix) return std::nullopt;
    return small_number(text.substr(claim_prefix.size()));
}

std::vector<std::string> assignment_texts(const std::vector<std::string>& names, const std::vector<int>& switches,
                                          std::size_t max_chars) {
    std::vector<std::string> out;
    std::string current;
    for (std::size_t i = 0; i < names.size() && i < switches.size(); ++i) {
        if (switches[i] < 0) continue;
        const std::string item = names[i] + "=" + std::to_string(switches[i]);
        if (!current.empty() && current.size() + 2 + item.size() > max_chars) {
            out.push_back(std::move(current));
            current.clear();
        }
        current += current.empty() ? std::string(assign_prefix) + item : ", " + item;
    }
    if (!current.empty()) out.push_back(std::move(current));
    return out;
}

bool read_assignment(std::string_view text, const std::vector<std::string>& names, std::vector<int>& out) {
    text = trimmed(text);
    if (text.substr(0, assign_prefix.size()) != assign_prefix) return false;
    text.remove_prefix(assign_prefix.size());
    std::vector<std::pair<std::size_t, int>> read;
    while (!text.empty()) {
        const std::size_t comma = text.find(',');
        const std::string_view item = trimmed(text.substr(0, comma));
        text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
        const std::size_t eq = item.find('=');
        if (eq == std::string_view::npos) return false;
        const auto who = std::find(names.begin(), names.end(), item.substr(0, eq));
        const std::optional<int> k = small_number(item.substr(eq + 1));
        if (who == names.end() || !k) return false;
        read.emplace_back(static_cast<std::size_t>(who - names.begin()), *k);
    }
    if (read.empty()) return false;
    out.resize(names.size(), -1);
    for (const auto& [i, k] : read) out[i] = k;
    return true;
}

}  // namespace i2a::coop::coord
