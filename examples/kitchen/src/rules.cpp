// i2a kitchen — one step of the 2019 Overcooked-AI dynamics (see README.md for the source of each rule).
#include "i2a/kitchen/rules.hpp"

#include <random>

#include "i2a/core/error.hpp"

namespace i2a::kitchen {

const char* to_string(EventKind k) noexcept {
    switch (k) {
        case EventKind::OnionFromDispenser:
            return "onion_from_dispenser";
        case EventKind::DishFromDispenser:
            return "dish_from_dispenser";
        case EventKind::PickupFromCounter:
            return "pickup_from_counter";
        case EventKind::PutOnCounter:
            return "put_on_counter";
        case EventKind::OnionIntoPot:
            return "onion_into_pot";
        case EventKind::SoupFromPot:
            return "soup_from_pot";
        case EventKind::SoupServed:
            return "soup_served";
    }
    return "unknown";
}

const Pot* KitchenState::pot_at(Pos p) const noexcept {
    for (const Pot& pot : pots) {
        if (pot.pos == p) return &pot;
    }
    return nullptr;
}

Rules::Rules(Layout layout, RulesConfig config) : layout_(std::move(layout)), config_(config) {
    if (config_.onions_per_soup <= 0) throw ConfigError("", 0, "rules.onions_per_soup", "must be positive");
    if (config_.cook_time <= 0) throw ConfigError("", 0, "rules.cook_time", "must be positive");
    if (config_.horizon == 0) throw ConfigError("", 0, "rules.horizon", "must be positive");
}

KitchenState Rules::start() const {
    KitchenState s;
    for (std::size_t i = 0; i < 2; ++i) s.chefs[i] = Chef{layout_.starts()[i], Dir::Up, Item::None};
    for (const Pos p : layout_.tiles(Tile::Pot)) s.pots.push_back(Pot{p, 0, 0});
    s.counter_items.assign(static_cast<std::size_t>(layout_.width() * layout_.height()), Item::None);
    return s;
}

KitchenState Rules::random_start(std::uint64_t seed) const {
    KitchenState s = start();
    const std::vector<Pos>& floor = layout_.tiles(Tile::Floor);
    const std::uint64_t n = floor.size();
    std::mt19937_64 rng(seed);
    // Ordered pairs of distinct cells, like the original's product of valid positions minus collisions.
    const std::uint64_t pick = rng() % (n * (n - 1));
    const std::uint64_t first = pick / (n - 1);
    std::uint64_t second = pick % (n - 1);
    if (second >= first) ++second;
    s.chefs[0].pos = floor[first];
    s.chefs[1].pos = floor[second];
    return s;
}

KitchenState Rules::random_items_start(std::uint64_t seed) const {
    KitchenState s = random_start(seed);
    std::mt19937_64 rng(seed ^ 0x5bd1e9955bd1e995ULL);
    auto uniform = [&rng](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
    auto item = [&uniform]() { return static_cast<Item>(1 + uniform(3)); };
    for (Chef& c : s.chefs) {
        c.dir = static_cast<Dir>(uniform(4));
        c.held = uniform(5) < 2 ? Item::None : item();
    }
    for (Pot& p : s.pots) {
        if (uniform(5) < 3) {
            p.onions = uniform(config_.onions_per_soup);
        } else {
            p.onions = config_.onions_per_soup;
            p.ticks = uniform(2) == 0 || config_.cook_time < 2 ? config_.cook_time : 1 + uniform(config_.cook_time - 1);
        }
    }
    for (const Pos p : layout_.tiles(Tile::Counter)) {
        if (uniform(20) < 3) s.counter_items[layout_.index(p)] = item();
    }
    return s;
}

void Rules::interact(KitchenState& s, int chef, int pots_in_use, StepResult& result) const {
    Chef& c = s.chefs[static_cast<std::size_t>(chef)];
    const Pos target = neighbour(c.pos, c.dir);
    auto log = [&](EventKind kind, Item item) { result.events.push_back(Event{s.t + 1, chef, kind, item, target}); };
    int& shaped = result.shaped_reward[static_cast<std::size_t>(chef)];
    switch (layout_.tile(target)) {
        case Tile::Floor:
            return;
        case Tile::Counter: {
            Item& on_counter = s.counter_items[layout_.index(target)];
            if (c.held != Item::None && on_counter == Item::None) {
                log(EventKind::PutOnCounter, c.held);
                on_counter = c.held;
                c.held = Item::None;
            } else if (c.held == Item::None && on_counter != Item::None) {
                log(EventKind::PickupFromCounter, on_counter);
                c.held = on_counter;
                on_counter = Item::None;
            }
            return;
        }
        case Tile::OnionDispenser:
            if (c.held == Item::None) {
                log(EventKind::OnionFromDispenser, Item::Onion);
                c.held = Item::Onion;
            }
            return;
        case Tile::DishDispenser: {
            if (c.held != Item::None) return;
            // Shaping only while a dish is needed: more pots in use (at the start of the step) than
            // dishes in hands, and no dish waiting on a counter.
            int dishes_held = 0;
            for (const Chef& other : s.chefs) dishes_held += other.held == Item::Dish ? 1 : 0;
            int dishes_on_counters = 0;
            for (const Item it : s.counter_items) dishes_on_counters += it == Item::Dish ? 1 : 0;
            log(EventKind::DishFromDispenser, Item::Dish);
            c.held = Item::Dish;
            if (pots_in_use > dishes_held && dishes_on_counters == 0) shaped += config_.shaped.dish_pickup;
            return;
        }
        case Tile::Pot: {
            Pot* pot = nullptr;
            for (Pot& p : s.pots) {
                if (p.pos == target) pot = &p;
            }
            if (pot == nullptr) return;
            if (c.held == Item::Dish && pot_ready(*pot)) {
                log(EventKind::SoupFromPot, Item::Soup);
                c.held = Item::Soup;
                pot->onions = 0;
                pot->ticks = 0;
                shaped += config_.shaped.soup_pickup;
            } else if (c.held == Item::Onion && pot->onions < config_.onions_per_soup) {
                log(EventKind::OnionIntoPot, Item::Onion);
                c.held = Item::None;
                ++pot->onions;
                shaped += config_.shaped.placement_in_pot;
            }
            return;
        }
        case Tile::Serving:
            if (c.held == Item::Soup) {
                log(EventKind::SoupServed, Item::Soup);
                c.held = Item::None;
                result.sparse_reward += config_.soup_reward;
            }
            return;
    }
}

StepResult Rules::step(KitchenState& s, std::array<Move, 2> moves) const {
    StepResult result;
    if (done(s)) return result;

    // Interactions first, chef 0 before chef 1, from the cells and facings before anyone moves.
    int pots_in_use = 0;
    for (const Pot& p : s.pots) pots_in_use += p.onions > 0 ? 1 : 0;
    for (int i = 0; i < 2; ++i) {
        if (moves[static_cast<std::size_t>(i)] == Move::Interact) interact(s, i, pots_in_use, result);
    }

    // Movement: a direction always turns the chef; it moves only onto floor. If both would end on
    // the same cell or swap cells, neither moves (both still turn).
    std::array<Pos, 2> target{};
    for (std::size_t i = 0; i < 2; ++i) {
        Chef& c = s.chefs[i];
        target[i] = c.pos;
        Dir d{};
        if (move_direction(moves[i], d)) {
            c.dir = d;
            const Pos next = neighbour(c.pos, d);
            if (layout_.walkable(next)) target[i] = next;
        }
    }
    const std::array<Pos, 2> old = {s.chefs[0].pos, s.chefs[1].pos};
    const bool collision = target[0] == target[1] || (target[0] == old[1] && target[1] == old[0]);
    if (!collision) {
        s.chefs[0].pos = target[0];
        s.chefs[1].pos = target[1];
    }

    // Environment: a full pot cooks one tick per step, the step it filled included.
    for (Pot& p : s.pots) {
        if (pot_cooking(p)) ++p.ticks;
    }

    ++s.t;
    s.score += result.sparse_reward;
    s.shaped_score += result.shaped_total();
    for (const Event& e : result.events) s.soups_served += e.kind == EventKind::SoupServed ? 1 : 0;
    return result;
}

}  // namespace i2a::kitchen
