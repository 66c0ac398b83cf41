// i2a kitchen — the trainer's sub-task judge over recorded text states, the training and held-out phrasings.
#include "i2a/kitchen/training.hpp"

#include <array>
#include <cstdio>
#include <utility>

#include "i2a/core/error.hpp"
#include "i2a/kitchen/score.hpp"

namespace i2a::kitchen {

namespace {

// Five phrasings per sub-task that the documented vocabulary does not contain (evaluation only), in SubtaskId
// order. A unit test checks that each parses to its sub-task and appears among no training phrasing.
const std::array<std::vector<std::string>, subtask_count>& held_out_phrasings() {
    static const std::array<std::vector<std::string>, subtask_count> h = {{
        {"take an onion", "grab one onion from the crate", "could you fetch me an onion", "pick an onion up",
         "get yourself an onion"},
        {"put an onion into the pot", "drop the onion in the cooker", "load the pot with an onion",
         "place your onion in the stove", "add an onion to the pot"},
        {"pick up a plate", "grab a dish", "get a clean plate", "fetch a bowl from the rack", "take a plate"},
        {"pick up the cooked soup", "grab the soup", "take the soup out of the pot", "collect the soup",
         "fetch the soup from the stove"},
        {"deliver the order", "serve the meal", "take the soup to the serving window", "hand in the soup",
         "bring the soup to the pass"},
        {"put that on the table", "place it on the counter", "set it down on the counter", "leave it on the table",
         "drop it on the counter"},
        {"take the item off the counter", "pick up what is on the table", "grab the thing on the counter",
         "collect the item from the table", "fetch the item from the counter"},
        {"go to the onions", "walk over to the onion dispenser", "head to the onion supply", "move to the onion crate",
         "get to the onion dispenser"},
        {"go to the plates", "walk over to the dish dispenser", "head to the plate rack", "move to the dish rack",
         "get to the dish dispenser"},
        {"go to the stove", "walk to the pot", "head over to the pot", "move to the cooker", "approach the pot"},
        {"go to the pass", "walk over to the serving window", "head to the serving area", "move to the delivery window",
         "get to the serving window"},
        {"wait here", "stay put", "hold still", "idle", "pause here"},
    }};
    return h;
}

// Completion order when several sub-tasks complete at the same step: the most specific first.
constexpr std::array<SubtaskId, subtask_count> priority = {
    SubtaskId::ServeSoup,          SubtaskId::PickupSoup,         SubtaskId::PutOnionInPot,
    SubtaskId::PickupFromCounter,  SubtaskId::PutOnCounter,       SubtaskId::PickupDish,
    SubtaskId::PickupOnion,        SubtaskId::GotoOnionDispenser, SubtaskId::GotoDishDispenser,
    SubtaskId::GotoPot,            SubtaskId::GotoServing,        SubtaskId::Wait};

Subtask with_defaults(SubtaskId id) { return Subtask{id, id == SubtaskId::Wait ? default_wait_steps : 0}; }

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// "(x, y)" at the start of `s`; the rest after it in `rest`.
bool read_cell(std::string_view s, Pos& p, std::string_view& rest) {
    int x = 0, y = 0, n = 0;
    const std::string copy(s.substr(0, std::min<std::size_t>(s.size(), 32)));
    if (std::sscanf(copy.c_str(), "(%d, %d)%n", &x, &y, &n) != 2 || n <= 0) return false;
    p = {x, y};
    rest = s.substr(static_cast<std::size_t>(n));
    return true;
}

template <typename Enum, int Count>
bool read_name(std::string_view word, Enum& out) {
    for (int k = 0; k < Count; ++k) {
        if (word == to_string(static_cast<Enum>(k))) {
            out = static_cast<Enum>(k);
            return true;
        }
    }
    return false;
}

// "you (chef 0, blue): (1, 2) facing down, holding a dish"
bool read_you(std::string_view line, StepText& st) {
    if (line.size() < 12 || !(line[10] == '0' || line[10] == '1')) return false;
    st.chef = line[10] - '0';
    const std::size_t colon = line.find("): ");
    if (colon == std::string_view::npos) return false;
    std::string_view rest;
    if (!read_cell(line.substr(colon + 3), st.me.pos, rest) || !starts_with(rest, " facing ")) return false;
    rest.remove_prefix(8);
    const std::size_t comma = rest.find(", ");
    if (comma == std::string_view::npos || !read_name<Dir, 4>(rest.substr(0, comma), st.me.dir)) return false;
    const std::string_view held = rest.substr(comma + 2);
    if (held == "empty-handed") {
        st.me.held = Item::None;
    } else if (held == "holding an onion") {
        st.me.held = Item::Onion;
    } else if (held == "holding a dish") {
        st.me.held = Item::Dish;
    } else if (held == "holding a soup") {
        st.me.held = Item::Soup;
    } else {
        return false;
    }
    return true;
}

// "onion_from_dispenser onion at (0, 1)" (several joined by "; ") or "no event"
bool read_events(std::string_view rest, StepText& st) {
    if (rest == "no event") return true;
    while (!rest.empty()) {
        const std::size_t sp = rest.find(' ');
        if (sp == std::string_view::npos) return false;
        Event e;
        e.chef = st.chef;
        if (!read_name<EventKind, 7>(rest.substr(0, sp), e.kind)) return false;
        rest.remove_prefix(sp + 1);
        const std::size_t at = rest.find(" at ");
        if (at == std::string_view::npos || !read_name<Item, 4>(rest.substr(0, at), e.item)) return false;
        if (!read_cell(rest.substr(at + 4), e.tile, rest)) return false;
        st.events.push_back(e);
        if (rest.empty()) break;
        if (!starts_with(rest, "; ")) return false;
        rest.remove_prefix(2);
    }
    return true;
}

class KitchenJudge final : public trainer::SubtaskJudge {
  public:
    explicit KitchenJudge(const std::string& layout) : rules_(Layout::named(layout)) {}

    std::vector<trainer::Subtask> vocabulary() const override { return training_vocabulary(); }

    std::int32_t completed_at_end(const trainer::Step* steps, std::size_t count) const override {
        if (count < 2) return trainer::kNoSubtask;
        const auto [log, chef] = rebuild(steps, count);
        for (const SubtaskId id : priority) {
            if (at_end(log, chef, id)) return static_cast<std::int32_t>(id);
        }
        return trainer::kNoSubtask;
    }

    bool applicable(const trainer::Step& first, std::int32_t subtask) const override {
        std::string why;
        const std::optional<StepText> st = parse_step_text(first.text, &why);
        if (!st) throw Error("kitchen judge: the first step: " + why);
        const Item held = st->me.held;
        KitchenState s = rules_.start();
        s.chefs[static_cast<std::size_t>(st->chef)] = st->me;
        const auto counters = static_cast<int>(rules_.layout().tiles(Tile::Counter).size());
        switch (static_cast<SubtaskId>(subtask)) {
            case SubtaskId::PickupOnion:
            case SubtaskId::PickupDish:
                return held == Item::None;
            case SubtaskId::PutOnionInPot:
                return held == Item::Onion && st->pot_room;
            case SubtaskId::PickupSoup:
                return (held == Item::Dish && st->pot_ready) || (held == Item::None && st->soup_on_counter);
            case SubtaskId::ServeSoup:
                return held == Item::Soup;
            case SubtaskId::PutOnCounter:
                return held != Item::None && st->counter_items < counters;
            case SubtaskId::PickupFromCounter:
                return held == Item::None && st->counter_items > 0;
            case SubtaskId::GotoOnionDispenser:
                return !facing_tile(rules_, s, st->chef, Tile::OnionDispenser);
            case SubtaskId::GotoDishDispenser:
                return !facing_tile(rules_, s, st->chef, Tile::DishDispenser);
            case SubtaskId::GotoPot:
                return !facing_tile(rules_, s, st->chef, Tile::Pot);
            case SubtaskId::GotoServing:
                return !facing_tile(rules_, s, st->chef, Tile::Serving);
            case SubtaskId::Wait:
                return true;
        }
        return false;
    }

    bool completes(const trainer::Step* steps, std::size_t count, std::int32_t subtask) const override {
        if (count < 2 || subtask < 0 || subtask >= static_cast<std::int32_t>(subtask_count)) return false;
        const auto [log, chef] = rebuild(steps, count);
        return at_end(log, chef, static_cast<SubtaskId>(subtask));
    }

  private:
    bool at_end(const EpisodeLog& log, int chef, SubtaskId id) const {
        const Judgement j = judge(rules_, with_defaults(id), chef, log, 1, log.steps());
        return j.completed && j.step == log.steps();
    }

    // The steps as an EpisodeLog of the recorded chef (the partner, pots and counters are not needed by judge()).
    std::pair<EpisodeLog, int> rebuild(const trainer::Step* steps, std::size_t count) const {
        KitchenState s = rules_.start();
        EpisodeLog log(s);
        int chef = 0;
        for (std::size_t i = 0; i < count; ++i) {
            std::string why;
            const std::optional<StepText> st = parse_step_text(steps[i].text, &why);
            if (!st) throw Error("kitchen judge: step " + std::to_string(i) + " of the segment: " + why);
            if (i == 0) chef = st->chef;
            if (st->chef != chef) {
                throw Error("kitchen judge: step " + std::to_string(i) + " of the segment is chef " +
                            std::to_string(st->chef) + "'s, the segment began with chef " + std::to_string(chef) +
                            "'s");
            }
            s.chefs[static_cast<std::size_t>(chef)] = st->me;
            if (i == 0) {
                log.reset(s);
                continue;
            }
            s.t = i;
            StepResult r;
            r.events = st->events;
            for (Event& e : r.events) e.step = i;
            log.record(r, s);
        }
        return {std::move(log), chef};
    }

    Rules rules_;
};

}  // namespace

std::vector<trainer::Subtask> training_vocabulary() {
    std::vector<trainer::Subtask> out;
    for (std::size_t k = 0; k < subtask_count; ++k) {
        const SubtaskId id = static_cast<SubtaskId>(k);
        trainer::Subtask t;
        t.id = static_cast<std::int32_t>(k);
        t.name = to_string(id);
        for (const VocabularyEntry& e : vocabulary()) {
            if (e.id != id) continue;
            for (const std::string& p : e.phrasings) {
                const ParsedInstruction parsed = parse_instruction(p);
                if (parsed.subtask && *parsed.subtask == with_defaults(id)) t.phrasings.push_back(p);
            }
        }
        t.held_out = held_out_phrasings()[k];
        out.push_back(std::move(t));
    }
    return out;
}

std::optional<StepText> parse_step_text(std::string_view text, std::string* error) {
    StepText st;
    bool you = false, last = false;
    auto fail = [error](const std::string& why) {
        if (error != nullptr) *error = why;
        return std::nullopt;
    };
    while (!text.empty()) {
        const std::size_t nl = text.find('\n');
        const std::string_view line = text.substr(0, nl);
        text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
        if (starts_with(line, "you (chef ")) {
            if (!read_you(line, st)) return fail("malformed line '" + std::string(line) + "'");
            you = true;
        } else if (starts_with(line, "pot (")) {
            const std::size_t colon = line.find("): ");
            if (colon == std::string_view::npos) return fail("malformed line '" + std::string(line) + "'");
            const std::string_view what = line.substr(colon + 3);
            st.pot_ready = st.pot_ready || what == "soup ready";
            st.pot_room = st.pot_room || what == "empty" || what.find(" onions") != std::string_view::npos;
        } else if (starts_with(line, "counters: ")) {
            const std::string_view what = line.substr(10);
            if (what != "nothing") {
                for (std::size_t at = 0; (at = what.find('(', at)) != std::string_view::npos; ++at) ++st.counter_items;
                st.soup_on_counter = what.find(") soup") != std::string_view::npos;
            }
        } else if (starts_with(line, "your last step: ")) {
            if (!you) return fail("'your last step' before the 'you' line");
            if (!read_events(line.substr(16), st)) return fail("malformed line '" + std::string(line) + "'");
            last = true;
        }
    }
    if (!you) return fail("the text state has no 'you (chef N, ...)' line (was it recorded with text_state on?)");
    if (!last) return fail("the text state has no 'your last step' line (the kitchen's observations write it)");
    return st;
}

std::unique_ptr<trainer::SubtaskJudge> make_kitchen_judge(const std::string& layout) {
    return std::make_unique<KitchenJudge>(layout);
}

KitchenConfig training_config() {
    KitchenConfig c;
    c.random_items = true;
    c.text_state = true;
    return c;
}

std::vector<std::string> action_names() {
    std::vector<std::string> names;
    for (int m = 0; m < move_count; ++m) names.emplace_back(to_string(static_cast<Move>(m)));
    return names;
}

trainer::CommandInputs KitchenTraining::inputs(controller::LanguageEncoder* encoder) const {
    trainer::CommandInputs in;
    in.environment = environment.get();
    in.judge = judge.get();
    in.encoder = encoder;
    in.action_names = action_names();
    in.score = score_inputs(environment->config().layout);
    return in;
}

KitchenTraining make_kitchen_training(const KitchenConfig& config) {
    KitchenTraining t;
    t.environment = std::make_unique<KitchenEnvironment>(config);
    t.judge = make_kitchen_judge(config.layout);
    return t;
}

}  // namespace i2a::kitchen
