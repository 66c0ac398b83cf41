// i2a kitchen — the rules of Overcooked-AI's cramped room with the dynamics of the 2019 study.
//
// Pure logic, no I/O: a Layout (the fixed grid), a KitchenState (what changes) and Rules, whose
// step() applies one joint action exactly as the original does (interactions of chef 0, then of
// chef 1, on the positions before the move; then both moves with the original's collision rule;
// then the pots cook). examples/kitchen/README.md says which original function each rule follows.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace i2a::kitchen {

/// A grid cell: x is the column, y the row, both counted from the top-left corner.
struct Pos {
    int x = 0;
    int y = 0;
    friend bool operator==(Pos a, Pos b) noexcept { return a.x == b.x && a.y == b.y; }
    friend bool operator!=(Pos a, Pos b) noexcept { return !(a == b); }
};

/// Where a chef faces. The order is the original's (north, south, east, west).
enum class Dir : std::uint8_t { Up = 0, Down = 1, Right = 2, Left = 3 };

/// One chef's action. The values are the original's action indices, so they are also the
/// discrete action indices of the environment (Stay is the no-op).
enum class Move : std::uint8_t { Up = 0, Down = 1, Right = 2, Left = 3, Stay = 4, Interact = 5 };
inline constexpr int move_count = 6;

/// What a chef holds or what lies on a counter.
enum class Item : std::uint8_t { None = 0, Onion = 1, Dish = 2, Soup = 3 };

/// Terrain. Chefs walk on Floor only; everything else is interacted with from a neighbouring cell.
enum class Tile : std::uint8_t { Floor, Counter, Pot, OnionDispenser, DishDispenser, Serving };

/// "up", "down", "right", "left"; "up", ..., "stay", "interact"; "onion", "dish", "soup" ("none");
/// "floor", "counter", "pot", "onion_dispenser", "dish_dispenser", "serving".
const char* to_string(Dir d) noexcept;
const char* to_string(Move m) noexcept;
const char* to_string(Item i) noexcept;
const char* to_string(Tile t) noexcept;

/// The cell one step from `p` towards `d`.
Pos neighbour(Pos p, Dir d) noexcept;
/// The direction of a movement action (Up..Left); Stay and Interact have none.
bool move_direction(Move m, Dir& out) noexcept;

/// The fixed part of a kitchen: terrain and the chefs' start cells. Immutable once built.
class Layout {
  public:
    /// A layout from Overcooked-AI's grid notation, one string per row: X counter, P pot,
    /// O onion dispenser, D dish dispenser, S serving, ' ' floor, 1 and 2 the chefs' start cells
    /// (floor). Throws i2a::ConfigError (key `layout`) for a ragged grid, an unknown character, a
    /// walkable border, or a grid without exactly chefs 1 and 2, a pot, an onion dispenser, a dish
    /// dispenser and a serving tile.
    static Layout from_grid(std::string name, const std::vector<std::string>& rows);
    /// A built-in layout by name. Throws i2a::ConfigError (key `layout`) for an unknown name,
    /// listing the known ones.
    static Layout named(std::string_view name);
    /// Names accepted by named(): "cramped_room".
    static std::vector<std::string> names();

    const std::string& name() const noexcept { return name_; }
    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    bool inside(Pos p) const noexcept { return p.x >= 0 && p.y >= 0 && p.x < width_ && p.y < height_; }
    /// Terrain at `p` (Counter outside the grid).
    Tile tile(Pos p) const noexcept;
    bool walkable(Pos p) const noexcept { return tile(p) == Tile::Floor; }
    /// Row-major cell index of `p` (p must be inside).
    std::size_t index(Pos p) const noexcept { return static_cast<std::size_t>(p.y * width_ + p.x); }
    /// Every tile of a kind, in reading order (row by row, left to right).
    const std::vector<Pos>& tiles(Tile kind) const noexcept;
    /// Start cells of chefs 0 and 1 (the grid's 1 and 2).
    const std::array<Pos, 2>& starts() const noexcept { return starts_; }
    /// The grid in the original notation (without the chefs).
    const std::vector<std::string>& rows() const noexcept { return rows_; }

  private:
    Layout() = default;
    std::string name_;
    int width_ = 0;
    int height_ = 0;
    std::vector<Tile> cells_;
    std::vector<std::string> rows_;
    std::array<std::vector<Pos>, 6> by_kind_;
    std::array<Pos, 2> starts_{};
};

/// The original's reward shaping (BASE_REW_SHAPING_PARAMS), reported apart from the sparse score.
struct ShapedRewards {
    int placement_in_pot = 3;  ///< an onion goes into a pot
    int dish_pickup = 3;       ///< a dish is taken from the dispenser while one is needed (see README)
    int soup_pickup = 5;       ///< a cooked soup is taken from a pot
};

/// The rule parameters of the 2019 study.
struct RulesConfig {
    int onions_per_soup = 3;      ///< a pot starts cooking by itself when it holds this many
    int cook_time = 20;           ///< ticks until the soup is ready
    int soup_reward = 20;         ///< sparse reward of one served soup
    std::uint64_t horizon = 400;  ///< steps per episode
    ShapedRewards shaped;
};

struct Chef {
    Pos pos;
    Dir dir = Dir::Up;
    Item held = Item::None;
};

/// One pot. `ticks` counts the cooking ticks (0 until the pot is full); the soup is ready at
/// cook_time ticks.
struct Pot {
    Pos pos;
    int onions = 0;
    int ticks = 0;
};

/// Everything that changes during an episode. A plain value: copy it to look ahead.
struct KitchenState {
    std::uint64_t t = 0;  ///< steps taken
    std::array<Chef, 2> chefs;
    std::vector<Pot> pots;            ///< one per pot tile, in reading order
    std::vector<Item> counter_items;  ///< per cell (Layout::index); None where nothing lies
    int score = 0;                    ///< cumulative sparse reward
    int shaped_score = 0;             ///< cumulative shaped reward (both chefs)
    int soups_served = 0;

    Item counter_item(const Layout& layout, Pos p) const noexcept { return counter_items[layout.index(p)]; }
    /// The pot at `p`, or null.
    const Pot* pot_at(Pos p) const noexcept;
};

/// What a chef did during one step; the event log that the instruction judge reads.
enum class EventKind : std::uint8_t {
    OnionFromDispenser,  ///< picked an onion from a dispenser
    DishFromDispenser,   ///< picked a dish from the dispenser
    PickupFromCounter,   ///< took `item` from a counter
    PutOnCounter,        ///< put `item` down on an empty counter
    OnionIntoPot,        ///< added an onion to a pot
    SoupFromPot,         ///< took a cooked soup from a pot with a dish
    SoupServed,          ///< delivered a soup at a serving tile
};

/// "onion_from_dispenser", "dish_from_dispenser", "pickup_from_counter", "put_on_counter",
/// "onion_into_pot", "soup_from_pot", "soup_served".
const char* to_string(EventKind k) noexcept;

struct Event {
    std::uint64_t step = 0;  ///< the step (1-based) during which it happened
    int chef = 0;
    EventKind kind = EventKind::OnionFromDispenser;
    Item item = Item::None;  ///< the item moved
    Pos tile;                ///< the tile interacted with
};

struct StepResult {
    int sparse_reward = 0;               ///< this step, both chefs
    std::array<int, 2> shaped_reward{};  ///< this step, per chef
    std::vector<Event> events;           ///< in the order they happened (chef 0's first)
    int shaped_total() const noexcept { return shaped_reward[0] + shaped_reward[1]; }
};

/// The rules bound to one layout. Stateless and thread-safe: every call works on a state passed in.
class Rules {
  public:
    /// Throws i2a::ConfigError (key `rules.*`) for a non-positive cook time, onion count or horizon.
    Rules(Layout layout, RulesConfig config = {});

    const Layout& layout() const noexcept { return layout_; }
    const RulesConfig& config() const noexcept { return config_; }

    /// The original's standard start: chefs on the grid's 1 and 2, both facing up, empty-handed,
    /// empty pots and counters, t = 0.
    KitchenState start() const;
    /// The original's random start (random_start_pos): both chefs on distinct floor cells drawn
    /// uniformly from all such pairs with `seed`, facing up; nothing else differs from start().
    KitchenState random_start(std::uint64_t seed) const;
    /// A random mid-episode state drawn with `seed` (ours, not the original's; for training and evaluating
    /// controllers on every sub-task): random_start's cells, a uniform facing, each chef holding nothing (40 %),
    /// an onion, a dish or a soup (20 % each); each pot with 0, 1 or 2 onions (60 %) or full (40 %: ready half
    /// the time, else 1..cook_time-1 ticks cooked); each counter holding an onion, a dish or a soup (15 %). t = 0.
    KitchenState random_items_start(std::uint64_t seed) const;
    /// Applies one joint action. Precondition: !done(state) (otherwise the state is unchanged and
    /// the result empty).
    StepResult step(KitchenState& state, std::array<Move, 2> moves) const;
    bool done(const KitchenState& state) const noexcept { return state.t >= config_.horizon; }

    bool pot_full(const Pot& pot) const noexcept { return pot.onions >= config_.onions_per_soup; }
    bool pot_cooking(const Pot& pot) const noexcept { return pot_full(pot) && pot.ticks < config_.cook_time; }
    bool pot_ready(const Pot& pot) const noexcept { return pot_full(pot) && pot.ticks >= config_.cook_time; }

  private:
    void interact(KitchenState& state, int chef, int pots_in_use, StepResult& result) const;

    Layout layout_;
    RulesConfig config_;
};

}  // namespace i2a::kitchen
