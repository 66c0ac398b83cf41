// The planners' coordination rules and chat phrases, as pure functions. Private to i2a_coop_switches.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "i2a/coop_switches/view.hpp"

namespace i2a::coop::coord {

/// Path lengths (walls and the closed door only) from `from` to every switch; -1 unreachable.
std::vector<int> switch_distances(const CoopView& v, Cell from);

/// Decentralised: the claim of agent `self` given the latest known claims of every agent
/// (`claims[j]`, -1 unknown; claims[self] is ignored) and its current claim `current` (-1: none).
/// It keeps `current` unless a lower-index agent claims it; otherwise it takes the nearest switch
/// no lower-index agent claims, preferring one nobody claims (ties: the lower switch index).
int choose_claim(const CoopView& v, const std::vector<int>& claims, std::size_t self, int current);

/// Decentralised: whether `mine` is final for `self`: every lower-index claim is known and no
/// lower-index agent claims a switch an even lower one claims, nor `mine`.
bool claim_final(const std::vector<int>& claims, std::size_t self, int mine);

/// Centralised and off: a switch for every agent, closest agent-switch pairs first (ties: lower
/// agent index, then lower switch index).
std::vector<int> greedy_assignment(const CoopView& v);

/// "claim switch K" and its reader.
std::string claim_text(int k);
std::optional<int> read_claim(std::string_view text);

/// The hub's assignment as messages "assign switch: NAME=K, NAME=K, ..." of at most `max_chars`.
std::vector<std::string> assignment_texts(const std::vector<std::string>& names, const std::vector<int>& switches,
                                          std::size_t max_chars);
/// Reads one assignment message into `out` (indexed like `names`). False when `text` is not one.
bool read_assignment(std::string_view text, const std::vector<std::string>& names, std::vector<int>& out);

}  // namespace i2a::coop::coord
