// i2a kitchen — the feature vector and the text state.
#include "i2a/kitchen/observation.hpp"

#include <sstream>

#include "paths.hpp"

namespace i2a::kitchen {

namespace {

// Tiles of one Target kind in reading order.
std::vector<Pos> candidates(const Layout& layout, const KitchenState& s, Target t) {
    auto counters_with = [&](Item item) {
        std::vector<Pos> out;
        for (const Pos p : layout.tiles(Tile::Counter)) {
            if (s.counter_item(layout, p) == item) out.push_back(p);
        }
        return out;
    };
    switch (t) {
        case Target::OnionDispenser:
            return layout.tiles(Tile::OnionDispenser);
        case Target::DishDispenser:
            return layout.tiles(Tile::DishDispenser);
        case Target::Pot:
            return layout.tiles(Tile::Pot);
        case Target::Serving:
            return layout.tiles(Tile::Serving);
        case Target::EmptyCounter:
            return counters_with(Item::None);
        case Target::OnionOnCounter:
            return counters_with(Item::Onion);
        case Target::DishOnCounter:
            return counters_with(Item::Dish);
        case Target::SoupOnCounter:
            return counters_with(Item::Soup);
    }
    return {};
}

void one_hot_item(Item i, float* out) {
    out[0] = i == Item::Onion ? 1.0f : 0.0f;
    out[1] = i == Item::Dish ? 1.0f : 0.0f;
    out[2] = i == Item::Soup ? 1.0f : 0.0f;
}

void one_hot_dir(Dir d, float* out) {
    for (int k = 0; k < 4; ++k) out[k] = static_cast<int>(d) == k ? 1.0f : 0.0f;
}

bool read_one_hot(const float* in, int n, int& index) {
    index = -1;
    for (int k = 0; k < n; ++k) {
        if (in[k] == 1.0f) {
            if (index >= 0) return false;
            index = k;
        } else if (in[k] != 0.0f) {
            return false;
        }
    }
    return true;
}

const char* held_phrase(Item i) {
    switch (i) {
        case Item::None:
            return "empty-handed";
        case Item::Onion:
            return "holding an onion";
        case Item::Dish:
            return "holding a dish";
        case Item::Soup:
            return "holding a soup";
    }
    return "";
}

std::string cell(Pos p) { return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")"; }

}  // namespace

void write_features(const Rules& rules, const KitchenState& s, int chef, std::vector<float>& out) {
    const Layout& layout = rules.layout();
    out.assign(feature::dim, 0.0f);
    const Chef& me = s.chefs[static_cast<std::size_t>(chef)];
    const Chef& other = s.chefs[static_cast<std::size_t>(1 - chef)];
    out[feature::self_pos] = static_cast<float>(me.pos.x);
    out[feature::self_pos + 1] = static_cast<float>(me.pos.y);
    one_hot_dir(me.dir, &out[feature::self_dir]);
    one_hot_item(me.held, &out[feature::self_held]);

    const std::vector<int> dist = paths::distances(layout, me.pos);
    for (std::size_t t = 0; t < feature::target_count; ++t) {
        int best = -1;
        Pos best_tile;
        for (const Pos tile : candidates(layout, s, static_cast<Target>(t))) {
            for (const paths::Approach& a : paths::approaches(layout, tile)) {
                const int d = dist[layout.index(a.cell)];
                if (d >= 0 && (best < 0 || d < best)) {
                    best = d;
                    best_tile = tile;
                }
            }
        }
        if (best < 0) continue;
        float* f = &out[feature::targets + t * feature::target_stride];
        f[0] = 1.0f;
        f[1] = static_cast<float>(best_tile.x - me.pos.x);
        f[2] = static_cast<float>(best_tile.y - me.pos.y);
    }

    for (std::size_t k = 0; k < s.pots.size() && k < feature::max_pots; ++k) {
        const Pot& p = s.pots[k];
        float* f = &out[feature::pots + k * feature::pot_stride];
        f[0] = 1.0f;
        f[1] = static_cast<float>(p.pos.x - me.pos.x);
        f[2] = static_cast<float>(p.pos.y - me.pos.y);
        f[3] = static_cast<float>(p.onions);
        f[4] = rules.pot_cooking(p) ? 1.0f : 0.0f;
        f[5] = rules.pot_ready(p) ? 1.0f : 0.0f;
        f[6] = static_cast<float>(p.ticks);
    }

    out[feature::partner] = static_cast<float>(other.pos.x - me.pos.x);
    out[feature::partner + 1] = static_cast<float>(other.pos.y - me.pos.y);
    one_hot_dir(other.dir, &out[feature::partner + 2]);
    one_hot_item(other.held, &out[feature::partner + 6]);

    for (int d = 0; d < 4; ++d) {
        const Pos n = neighbour(me.pos, static_cast<Dir>(d));
        out[feature::blocked + static_cast<std::size_t>(d)] = (!layout.walkable(n) || n == other.pos) ? 1.0f : 0.0f;
    }
    const double horizon = static_cast<double>(rules.config().horizon);
    const double left = s.t >= rules.config().horizon ? 0.0 : horizon - static_cast<double>(s.t);
    out[feature::time_left] = static_cast<float>(left / horizon);
}

std::optional<FeatureView> decode_features(const std::vector<float>& f) noexcept {
    if (f.size() != feature::dim) return std::nullopt;
    FeatureView v;
    auto cell_at = [&](std::size_t i) { return Pos{static_cast<int>(f[i]), static_cast<int>(f[i + 1])}; };
    v.pos = cell_at(feature::self_pos);
    int k = 0;
    if (!read_one_hot(&f[feature::self_dir], 4, k) || k < 0) return std::nullopt;
    v.dir = static_cast<Dir>(k);
    if (!read_one_hot(&f[feature::self_held], 3, k)) return std::nullopt;
    v.held = static_cast<Item>(k + 1);
    for (std::size_t t = 0; t < feature::target_count; ++t) {
        const std::size_t at = feature::targets + t * feature::target_stride;
        v.targets[t].present = f[at] == 1.0f;
        const Pos d = cell_at(at + 1);
        v.targets[t].tile = {v.pos.x + d.x, v.pos.y + d.y};
    }
    for (std::size_t p = 0; p < feature::max_pots; ++p) {
        const std::size_t at = feature::pots + p * feature::pot_stride;
        FeatureView::PotView& pv = v.pots[p];
        pv.present = f[at] == 1.0f;
        const Pos d = cell_at(at + 1);
        pv.tile = {v.pos.x + d.x, v.pos.y + d.y};
        pv.onions = static_cast<int>(f[at + 3]);
        pv.cooking = f[at + 4] == 1.0f;
        pv.ready = f[at + 5] == 1.0f;
        pv.ticks = static_cast<int>(f[at + 6]);
    }
    const Pos d = cell_at(feature::partner);
    v.partner_pos = {v.pos.x + d.x, v.pos.y + d.y};
    if (!read_one_hot(&f[feature::partner + 2], 4, k) || k < 0) return std::nullopt;
    v.partner_dir = static_cast<Dir>(k);
    if (!read_one_hot(&f[feature::partner + 6], 3, k)) return std::nullopt;
    v.partner_held = static_cast<Item>(k + 1);
    for (std::size_t b = 0; b < 4; ++b) v.blocked[b] = f[feature::blocked + b] == 1.0f;
    v.time_left = f[feature::time_left];
    return v;
}

namespace {

// The text state; with `events`, the line of what the chef did during the last step.
std::string text_state_lines(const Rules& rules, const KitchenState& s, int chef, const std::vector<Event>* events) {
    const Layout& layout = rules.layout();
    const Chef& me = s.chefs[static_cast<std::size_t>(chef)];
    const Chef& other = s.chefs[static_cast<std::size_t>(1 - chef)];
    std::ostringstream o;
    o << "step " << s.t << " of " << rules.config().horizon << ", score " << s.score << " (" << s.soups_served
      << (s.soups_served == 1 ? " soup" : " soups") << " served)\n";
    static const char* const colour[2] = {"blue", "magenta"};  // render.hpp's palette::chef
    o << "you (chef " << chef << ", " << colour[chef] << "): " << cell(me.pos) << " facing " << to_string(me.dir)
      << ", " << held_phrase(me.held) << "\n";
    o << "partner (chef " << 1 - chef << ", " << colour[1 - chef] << "): " << cell(other.pos) << " facing "
      << to_string(other.dir) << ", " << held_phrase(other.held) << "\n";
    if (events != nullptr) {
        o << "your last step: ";
        bool any = false;
        for (const Event& e : *events) {
            if (e.chef != chef) continue;
            o << (any ? "; " : "") << to_string(e.kind) << " " << to_string(e.item) << " at " << cell(e.tile);
            any = true;
        }
        o << (any ? "" : "no event") << "\n";
    }
    for (const Pot& p : s.pots) {
        o << "pot " << cell(p.pos) << ": ";
        if (rules.pot_ready(p)) {
            o << "soup ready";
        } else if (rules.pot_cooking(p)) {
            o << "cooking, " << p.ticks << " of " << rules.config().cook_time << " ticks";
        } else if (p.onions == 0) {
            o << "empty";
        } else {
            o << p.onions << " of " << rules.config().onions_per_soup << " onions";
        }
        o << "\n";
    }
    std::string items;
    for (const Pos p : layout.tiles(Tile::Counter)) {
        const Item it = s.counter_item(layout, p);
        if (it != Item::None) items += (items.empty() ? "" : ", ") + cell(p) + " " + to_string(it);
    }
    o << "counters: " << (items.empty() ? "nothing" : items) << "\n";
    o << "map (x right, y down; X counter, P pot, O onions, D dishes, S serving; " << chef << " you, " << 1 - chef
      << " partner):\n";
    for (int y = 0; y < layout.height(); ++y) {
        std::string row = layout.rows()[static_cast<std::size_t>(y)];
        for (int i = 0; i < 2; ++i) {
            const Pos p = s.chefs[static_cast<std::size_t>(i)].pos;
            if (p.y == y) row[static_cast<std::size_t>(p.x)] = static_cast<char>('0' + i);
        }
        o << row << "\n";
    }
    return o.str();
}

}  // namespace

std::string text_state(const Rules& rules, const KitchenState& s, int chef) {
    return text_state_lines(rules, s, chef, nullptr);
}

std::string text_state(const Rules& rules, const KitchenState& s, int chef, const std::vector<Event>& events) {
    return text_state_lines(rules, s, chef, &events);
}

}  // namespace i2a::kitchen
