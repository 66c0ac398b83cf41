// The kitchen's trainer judge over recorded text states: its vocabulary, and agreement with judge() on the
// environment's own episode log over real episodes (scripted play and random play from random mid-episode starts).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "i2a/core/error.hpp"
#include "i2a/kitchen/episode.hpp"
#include "i2a/kitchen/observation.hpp"
#include "i2a/kitchen/training.hpp"
#include "i2a/controller/language_encoder.hpp"

namespace {

using namespace i2a::kitchen;
namespace tr = i2a::trainer;

// One recorded episode: the environment (its log) and each chef's steps as the collector records them.
struct Recorded {
    std::unique_ptr<KitchenEnvironment> env;
    std::array<std::vector<tr::Step>, 2> steps;
};

Recorded play(const KitchenConfig& config, const std::vector<JointMove>& moves) {
    Recorded r;
    r.env = std::make_unique<KitchenEnvironment>(config);
    r.env->reset(config.seed);
    i2a::msg::Observation o;
    auto observe = [&] {
        for (std::size_t c = 0; c < 2; ++c) {
            r.env->observe(c, o);
            tr::Step s;
            s.features = o.features;
            s.text = o.text_state;
            r.steps[c].push_back(std::move(s));
        }
    };
    observe();
    for (const JointMove& m : moves) {
        r.env->step_moves(m);
        observe();
    }
    return r;
}

std::vector<Recorded> real_episodes() {
    std::vector<Recorded> out;
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {  // scripted play: soups cooked and served
        ScriptedEpisodeConfig sc;
        sc.kitchen.horizon = 250;
        sc.kitchen.seed = seed;
        sc.seed = seed;
        out.push_back(play(sc.kitchen, run_scripted_episode(sc).actions));
    }
    std::mt19937_64 rng(7);
    for (std::uint64_t seed = 10; seed < 16; ++seed) {  // random play from random mid-episode starts
        KitchenConfig kc = training_config();
        kc.horizon = 200;
        kc.seed = seed;
        std::vector<JointMove> moves(kc.horizon);
        for (JointMove& m : moves) {
            for (Move& x : m) x = static_cast<Move>(rng() % 3 == 0 ? 5 : rng() % 6);  // interact-heavy
        }
        out.push_back(play(kc, moves));
    }
    return out;
}

TEST(KitchenTraining, VocabularyPhrasingsParseToTheirEntryAndHeldOutOnesAreNeverTrainingOnes) {
    const std::vector<tr::Subtask> v = training_vocabulary();
    ASSERT_EQ(v.size(), subtask_count);
    std::set<std::string> training;
    for (const tr::Subtask& t : v) {
        for (const std::string& p : t.phrasings) training.insert(p);
    }
    for (std::size_t k = 0; k < v.size(); ++k) {
        const SubtaskId id = static_cast<SubtaskId>(k);
        EXPECT_EQ(v[k].id, static_cast<std::int32_t>(k));
        EXPECT_EQ(v[k].name, to_string(id));
        EXPECT_FALSE(v[k].phrasings.empty()) << v[k].name;
        EXPECT_EQ(v[k].held_out.size(), 5u) << v[k].name;
        std::vector<std::string> all = v[k].phrasings;
        all.insert(all.end(), v[k].held_out.begin(), v[k].held_out.end());
        for (const std::string& p : all) {
            const ParsedInstruction parsed = parse_instruction(p);
            ASSERT_TRUE(parsed.subtask) << p << ": " << parsed.refusal;
            EXPECT_EQ(parsed.subtask->id, id) << p;
            if (id == SubtaskId::Wait) {
                EXPECT_EQ(parsed.subtask->steps, default_wait_steps) << p;
            }
        }
        for (const std::string& p : v[k].held_out) EXPECT_EQ(training.count(p), 0u) << p;
    }
    // "wait 5 steps" is in the documented vocabulary but not a training phrasing: the judge checks 3 steps.
    const auto& wait = v[static_cast<std::size_t>(SubtaskId::Wait)].phrasings;
    EXPECT_EQ(std::count(wait.begin(), wait.end(), "wait 5 steps"), 0);
    EXPECT_EQ(std::count(wait.begin(), wait.end(), "wait"), 1);
}

TEST(KitchenTraining, TextStateCarriesTheChefsEventsAndParsesBack) {
    KitchenConfig kc;
    KitchenEnvironment env(kc);
    env.reset(0);
    // Chef 0 from (1, 2): up to (1, 1), turn left to the onion dispenser at (0, 1), take an onion.
    env.step_moves({Move::Up, Move::Stay});
    env.step_moves({Move::Left, Move::Stay});
    env.step_moves({Move::Interact, Move::Stay});
    i2a::msg::Observation o;
    env.observe(0, o);
    EXPECT_NE(o.text_state.find("your last step: onion_from_dispenser onion at (0, 1)\n"), std::string::npos)
        << o.text_state;
    std::string why;
    const auto st = parse_step_text(o.text_state, &why);
    ASSERT_TRUE(st) << why;
    EXPECT_EQ(st->chef, 0);
    EXPECT_EQ(st->me.pos, (Pos{1, 1}));
    EXPECT_EQ(st->me.dir, Dir::Left);
    EXPECT_EQ(st->me.held, Item::Onion);
    ASSERT_EQ(st->events.size(), 1u);
    EXPECT_EQ(st->events[0].kind, EventKind::OnionFromDispenser);
    EXPECT_EQ(st->events[0].tile, (Pos{0, 1}));
    env.observe(1, o);
    EXPECT_NE(o.text_state.find("your last step: no event\n"), std::string::npos) << o.text_state;
    const auto partner = parse_step_text(o.text_state);
    ASSERT_TRUE(partner);
    EXPECT_EQ(partner->chef, 1);
    EXPECT_TRUE(partner->events.empty());

    // The planner's text without the events line is refused with the reason, and the judge names the step.
    EXPECT_FALSE(parse_step_text(text_state(env.rules(), env.state(), 0), &why));
    EXPECT_NE(why.find("your last step"), std::string::npos) << why;
    std::vector<tr::Step> steps(3);
    steps[0].text = steps[1].text = o.text_state;
    steps[2].text = "garbage";
    const auto judge = make_kitchen_judge();
    try {
        (void)judge->completed_at_end(steps.data(), steps.size());
        FAIL() << "no error";
    } catch (const i2a::Error& e) {
        EXPECT_NE(std::string(e.what()).find("step 2 of the segment"), std::string::npos) << e.what();
    }
}

TEST(KitchenTraining, JudgeOverRecordedStepsAgreesWithJudgeOnTheEpisodeLog) {
    const auto judge = make_kitchen_judge();
    std::array<std::size_t, subtask_count> positives{};
    std::size_t checked = 0;
    for (const Recorded& r : real_episodes()) {
        const EpisodeLog& log = r.env->log();
        for (int chef = 0; chef < 2; ++chef) {
            const auto& steps = r.steps[static_cast<std::size_t>(chef)];
            ASSERT_EQ(steps.size(), log.steps() + 1);
            for (std::size_t e = 1; e < steps.size(); ++e) {
                for (const std::size_t len : {2u, 4u, 20u}) {
                    if (e + 1 < len) continue;
                    const std::size_t b = e + 1 - len;
                    std::vector<std::int32_t> completing;
                    for (std::size_t k = 0; k < subtask_count; ++k) {
                        const SubtaskId id = static_cast<SubtaskId>(k);
                        const Subtask s{id, id == SubtaskId::Wait ? default_wait_steps : 0};
                        const Judgement j = i2a::kitchen::judge(r.env->rules(), s, chef, log, b + 1, e);
                        const bool want = j.completed && j.step == e;
                        ASSERT_EQ(judge->completes(steps.data() + b, len, static_cast<std::int32_t>(k)), want)
                            << to_string(id) << " chef " << chef << " steps " << b << ".." << e;
                        if (want) {
                            completing.push_back(static_cast<std::int32_t>(k));
                            ++positives[k];
                        }
                        ++checked;
                    }
                    const std::int32_t got = judge->completed_at_end(steps.data() + b, len);
                    if (completing.empty()) {
                        EXPECT_EQ(got, tr::kNoSubtask);
                    } else {
                        EXPECT_NE(std::find(completing.begin(), completing.end(), got), completing.end());
                    }
                }
            }
        }
    }
    EXPECT_GT(checked, 100000u);
    for (std::size_t k = 0; k < subtask_count; ++k) {
        EXPECT_GT(positives[k], 0u) << "no completion of " << to_string(static_cast<SubtaskId>(k)) << " was seen";
    }
}

TEST(KitchenTraining, CompletedAtEndPrefersTheMoreSpecificSubtask) {
    // Taking an onion off a counter completes pickup_from_counter and pickup_onion at the same step.
    KitchenConfig kc;
    std::vector<JointMove> moves = {{Move::Up, Move::Stay},      {Move::Left, Move::Stay},
                                    {Move::Interact, Move::Stay}, {Move::Up, Move::Stay},
                                    {Move::Interact, Move::Stay}, {Move::Right, Move::Stay},
                                    {Move::Left, Move::Stay},     {Move::Up, Move::Stay},
                                    {Move::Interact, Move::Stay}};
    // (1, 1) facing up puts the onion on counter (1, 0); then turn away and back, and take it again.
    const Recorded r = play(kc, moves);
    const auto judge = make_kitchen_judge();
    const auto& steps = r.steps[0];
    EXPECT_EQ(judge->completed_at_end(steps.data() + 7, 3), static_cast<std::int32_t>(SubtaskId::PickupFromCounter));
    EXPECT_TRUE(judge->completes(steps.data() + 7, 3, static_cast<std::int32_t>(SubtaskId::PickupOnion)));
    EXPECT_EQ(judge->completed_at_end(steps.data() + 3, 3), static_cast<std::int32_t>(SubtaskId::PutOnCounter));
}

TEST(KitchenTraining, ApplicableSaysWhereAnInstructionMakesSense) {
    const auto judge = make_kitchen_judge();
    KitchenEnvironment env(KitchenConfig{});
    env.reset(0);
    i2a::msg::Observation o;
    auto first = [&] {
        env.observe(0, o);
        tr::Step s;
        s.text = o.text_state;
        return s;
    };
    auto ok = [&](SubtaskId id) { return judge->applicable(first(), static_cast<std::int32_t>(id)); };
    // The standard start: empty hands, an empty pot, nothing on the counters, facing up at (1, 2).
    EXPECT_TRUE(ok(SubtaskId::PickupOnion));
    EXPECT_TRUE(ok(SubtaskId::PickupDish));
    EXPECT_TRUE(ok(SubtaskId::GotoPot));
    EXPECT_TRUE(ok(SubtaskId::Wait));
    EXPECT_FALSE(ok(SubtaskId::PutOnionInPot));
    EXPECT_FALSE(ok(SubtaskId::ServeSoup));
    EXPECT_FALSE(ok(SubtaskId::PickupSoup));
    EXPECT_FALSE(ok(SubtaskId::PutOnCounter));
    EXPECT_FALSE(ok(SubtaskId::PickupFromCounter));
    // With an onion in hand, facing the onion dispenser from (1, 1).
    env.step_moves({Move::Up, Move::Stay});
    env.step_moves({Move::Left, Move::Stay});
    env.step_moves({Move::Interact, Move::Stay});
    EXPECT_TRUE(ok(SubtaskId::PutOnionInPot));
    EXPECT_TRUE(ok(SubtaskId::PutOnCounter));
    EXPECT_FALSE(ok(SubtaskId::PickupOnion));
    EXPECT_FALSE(ok(SubtaskId::GotoOnionDispenser));
    EXPECT_TRUE(ok(SubtaskId::GotoDishDispenser));
    // The onion put down on counter (1, 0): something to pick up from a counter again.
    env.step_moves({Move::Up, Move::Stay});
    env.step_moves({Move::Interact, Move::Stay});
    EXPECT_TRUE(ok(SubtaskId::PickupFromCounter));
    EXPECT_FALSE(ok(SubtaskId::PickupSoup));
}

TEST(KitchenTraining, RandomItemsStartsAreSeededAndCoverHeldItemsPotsAndCounters) {
    const Rules rules(Layout::named("cramped_room"));
    std::size_t held_soup = 0, ready = 0, partial = 0, on_counters = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
        const KitchenState s = rules.random_items_start(seed);
        const KitchenState again = rules.random_items_start(seed);
        ASSERT_EQ(s.chefs[0].pos, again.chefs[0].pos);
        ASSERT_EQ(s.counter_items, again.counter_items);
        EXPECT_NE(s.chefs[0].pos, s.chefs[1].pos);
        EXPECT_TRUE(rules.layout().walkable(s.chefs[0].pos) && rules.layout().walkable(s.chefs[1].pos));
        EXPECT_EQ(s.t, 0u);
        for (const Chef& c : s.chefs) held_soup += c.held == Item::Soup ? 1 : 0;
        for (const Pot& p : s.pots) {
            ready += rules.pot_ready(p) ? 1 : 0;
            partial += p.onions > 0 && p.onions < 3 ? 1 : 0;
            EXPECT_TRUE(p.onions < 3 ? p.ticks == 0 : p.ticks >= 1 && p.ticks <= 20);
        }
        for (std::size_t i = 0; i < s.counter_items.size(); ++i) {
            if (s.counter_items[i] == Item::None) continue;
            ++on_counters;
            EXPECT_EQ(rules.layout().tile({static_cast<int>(i) % 5, static_cast<int>(i) / 5}), Tile::Counter);
        }
    }
    EXPECT_GT(held_soup, 40u);  // 20 % of 400 chefs
    EXPECT_GT(ready, 20u);      // 20 % of 200 pots
    EXPECT_GT(partial, 40u);
    EXPECT_GT(on_counters, 150u);  // 15 % of 9 counters x 200
    KitchenConfig kc = training_config();
    kc.seed = 3;
    KitchenEnvironment env(kc);
    EXPECT_EQ(env.state().chefs[1].held, rules.random_items_start(3).chefs[1].held);
}

TEST(KitchenTraining, EnvAnnotatorLabelsKitchenSegmentsWithTheSubtaskTheyComplete) {
    const auto judge = make_kitchen_judge();
    tr::ReplayDims dims;
    dims.obs_dim = feature::dim;
    dims.discrete_actions = move_count;
    dims.embed_dim = 64;
    tr::ReplayStore store(dims);
    for (const Recorded& r : real_episodes()) {
        tr::Episode e;
        for (std::uint32_t c = 0; c < 2; ++c) {
            tr::Track t;
            t.agent = c;
            t.steps = r.steps[c];
            for (std::size_t i = 0; i < t.steps.size(); ++i) {
                t.steps[i].discrete = 4;
                t.steps[i].first = i == 0;
                t.steps[i].last = i + 1 == t.steps.size();
            }
            e.tracks.push_back(std::move(t));
        }
        store.add(std::move(e));
    }
    tr::EnvAnnotator annotator(*judge);
    i2a::controller::HashingEncoder encoder(64);
    tr::AnnotateOptions ao;
    ao.placement = tr::Placement::events;
    const tr::AnnotateStats stats = tr::annotate(store, annotator, encoder, ao);
    EXPECT_GT(stats.segments, 100u);
    const auto vocab = training_vocabulary();
    std::size_t ends = 0;
    for (const auto& ep : store.episodes()) {
        for (const auto& t : ep.tracks) {
            std::size_t begin = 0;
            for (std::size_t i = 0; i < t.steps.size(); ++i) {
                if (!t.steps[i].labelled) {
                    begin = i + 1;
                    continue;
                }
                if (i > 0 && (!t.steps[i - 1].labelled || t.steps[i - 1].complete)) begin = i;
                if (!t.steps[i].complete) continue;
                ++ends;
                const std::int32_t id = t.steps[i].subtask;
                ASSERT_GE(id, 0);
                EXPECT_EQ(judge->completed_at_end(t.steps.data() + begin, i - begin + 1), id);
                const auto& ph = vocab[static_cast<std::size_t>(id)].phrasings;
                EXPECT_NE(std::find(ph.begin(), ph.end(), t.steps[i].instruction), ph.end()) << t.steps[i].instruction;
            }
        }
    }
    EXPECT_EQ(ends, stats.segments);
}

}  // namespace
