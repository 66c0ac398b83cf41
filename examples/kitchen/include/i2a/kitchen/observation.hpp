// i2a kitchen — what a chef observes: a symbolic feature vector for controllers and a short text
// state for language planners (the picture is in render.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "i2a/kitchen/rules.hpp"

namespace i2a::kitchen {

/// The feature vector, seen by one chef ("me"). Every value is a small integer stored as a float
/// (cells, counts, 0/1 flags), except `time_left`. Offsets are stable; README.md has the table.
namespace feature {
inline constexpr std::size_t self_pos = 0;   ///< x, y of my cell
inline constexpr std::size_t self_dir = 2;   ///< one-hot: up, down, right, left
inline constexpr std::size_t self_held = 6;  ///< one-hot: onion, dish, soup (all 0 = empty hands)
/// The nearest tile or item of each Target kind: (present, dx, dy), d = its cell − my cell.
/// "Nearest" = fewest steps to a floor cell next to it (chefs ignored), ties in reading order.
inline constexpr std::size_t targets = 9;
inline constexpr std::size_t target_stride = 3;
inline constexpr std::size_t target_count = 8;
/// Up to two pots in reading order: (present, dx, dy, onions, cooking, ready, ticks cooked).
inline constexpr std::size_t pots = targets + target_count * target_stride;  // 33
inline constexpr std::size_t pot_stride = 7;
inline constexpr std::size_t max_pots = 2;
/// The partner: dx, dy, one-hot facing (4), one-hot held item (3).
inline constexpr std::size_t partner = pots + max_pots * pot_stride;  // 47
/// For up, down, right, left: 1 when a step there cannot move me now (not floor, or the partner).
inline constexpr std::size_t blocked = partner + 9;  // 56
/// Steps left in the episode / horizon, 1 at the start, 0 at the end.
inline constexpr std::size_t time_left = blocked + 4;  // 60
inline constexpr std::size_t dim = time_left + 1;      // 61
}  // namespace feature

/// The kinds of feature::targets, in order.
enum class Target : std::uint8_t {
    OnionDispenser,
    DishDispenser,
    Pot,
    Serving,
    EmptyCounter,
    OnionOnCounter,
    DishOnCounter,
    SoupOnCounter,
};

/// Fills `out` (resized to feature::dim) with chef `chef`'s features. Reuses its capacity.
void write_features(const Rules& rules, const KitchenState& state, int chef, std::vector<float>& out);

/// A decoded feature vector (absolute cells).
struct FeatureView {
    struct TargetView {
        bool present = false;
        Pos tile;
    };
    struct PotView {
        bool present = false;
        Pos tile;
        int onions = 0;
        bool cooking = false;
        bool ready = false;
        int ticks = 0;
    };
    Pos pos;
    Dir dir = Dir::Up;
    Item held = Item::None;
    std::array<TargetView, feature::target_count> targets{};
    std::array<PotView, feature::max_pots> pots{};
    Pos partner_pos;
    Dir partner_dir = Dir::Up;
    Item partner_held = Item::None;
    std::array<bool, 4> blocked{};  ///< indexed by Dir
    float time_left = 0.0f;

    const TargetView& target(Target t) const noexcept { return targets[static_cast<std::size_t>(t)]; }
};

/// Decodes a feature vector; nullopt when its size is not feature::dim or a one-hot is broken.
std::optional<FeatureView> decode_features(const std::vector<float>& features) noexcept;

/// A few lines for a language planner, from chef `chef`'s point of view, e.g.
///   step 12 of 400, score 20 (1 soup served)
///   you (chef 0, blue): (1, 1) facing left, holding an onion
///   partner (chef 1, magenta): (3, 2) facing down, empty-handed
///   pot (2, 0): 2 of 3 onions
///   counters: (0, 0) dish
///   map (x right, y down; X counter, P pot, O onions, D dishes, S serving; 0 you, 1 partner):
///   XXPXX / O0  O / X  1X / XDXSX
/// The map is one row per line.
std::string text_state(const Rules& rules, const KitchenState& state, int chef);

/// The same with a line after the partner's saying what chef `chef` did during the step that led to `state`
/// (`events` are that step's events; the chef's own are listed, at most one per step):
///   your last step: onion_from_dispenser onion at (0, 1)
///   your last step: no event
/// The kind and item are rules.hpp's to_string names. This is what KitchenEnvironment::observe writes, and what
/// the training judge (training.hpp) reads back.
std::string text_state(const Rules& rules, const KitchenState& state, int chef, const std::vector<Event>& events);

}  // namespace i2a::kitchen
