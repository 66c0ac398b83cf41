// i2a kitchen — the Environment implementation over Rules.
#include "i2a/kitchen/environment.hpp"

#include "i2a/core/error.hpp"
#include "i2a/kitchen/observation.hpp"
#include "i2a/kitchen/render.hpp"

namespace i2a::kitchen {

namespace {

Rules make_rules(const KitchenConfig& c) {
    if (c.horizon == 0) throw ConfigError("", 0, "horizon", "must be at least 1 step");
    if ((c.image_width == 0) != (c.image_height == 0)) {
        throw ConfigError("", 0, "image",
                          "width and height must both be 0 (no image) or both be set, got " +
                              std::to_string(c.image_width) + "x" + std::to_string(c.image_height));
    }
    RulesConfig rc = c.rules;
    rc.horizon = c.horizon;
    Rules rules(Layout::named(c.layout), rc);
    if (c.image_width != 0)
        (void)render_geometry(rules.layout(), c.image_width, c.image_height);  // throws if too small
    return rules;
}

}  // namespace

KitchenEnvironment::KitchenEnvironment(const KitchenConfig& config)
    : config_(config), rules_(make_rules(config)), state_(rules_.start()), log_(state_) {
    reset(config_.seed);
}

agent::EnvironmentInfo KitchenEnvironment::info() const {
    agent::EnvironmentInfo i;
    i.agents = 2;
    i.feature_dim = feature::dim;
    i.actions.discrete = move_count;
    i.actions.noop = static_cast<std::int32_t>(Move::Stay);
    for (int m = 0; m < move_count; ++m) i.actions.names.emplace_back(to_string(static_cast<Move>(m)));
    i.image_width = config_.image_width;
    i.image_height = config_.image_height;
    i.horizon = config_.horizon;
    return i;
}

void KitchenEnvironment::reset(std::uint64_t seed) {
    state_ = config_.random_items ? rules_.random_items_start(seed)
             : config_.random_start ? rules_.random_start(seed)
                                    : rules_.start();
    log_.reset(state_);
    last_ = StepResult{};
    invalid_actions_ = 0;
}

StepResult KitchenEnvironment::step_moves(std::array<Move, 2> moves) {
    if (rules_.done(state_)) return {};
    last_ = rules_.step(state_, moves);
    log_.record(last_, state_);
    return last_;
}

void KitchenEnvironment::step(const std::vector<msg::Action>& actions) {
    if (actions.size() != 2) {
        throw Error("kitchen: step needs 2 actions (one per chef), got " + std::to_string(actions.size()));
    }
    std::array<Move, 2> moves{Move::Stay, Move::Stay};
    for (std::size_t i = 0; i < 2; ++i) {
        const msg::Action& a = actions[i];
        if (a.has_discrete && a.discrete >= 0 && a.discrete < move_count) {
            moves[i] = static_cast<Move>(a.discrete);
        } else {
            ++invalid_actions_;
        }
    }
    step_moves(moves);
}

void KitchenEnvironment::observe(std::size_t agent, msg::Observation& out) const {
    if (agent > 1) throw Error("kitchen: no agent " + std::to_string(agent) + " (chefs are 0 and 1)");
    const int chef = static_cast<int>(agent);
    write_features(rules_, state_, chef, out.features);
    if (config_.image_width != 0) {
        render_rgb(rules_, state_, config_.image_width, config_.image_height, out.image_data);
        out.image_encoding = msg::ImageEncoding::Rgb8;
        out.image_width = config_.image_width;
        out.image_height = config_.image_height;
    } else {
        out.image_encoding = msg::ImageEncoding::None;
        out.image_width = out.image_height = 0;
        out.image_data.clear();
    }
    if (config_.text_state) {
        out.text_state = text_state(rules_, state_, chef, last_.events);
    } else {
        out.text_state.clear();
    }
    out.reward = static_cast<float>(last_.sparse_reward);
    out.done = done();
}

bool KitchenEnvironment::done() const { return rules_.done(state_); }

void KitchenEnvironment::record(const std::string& path, const RecordOptions& options) const {
    record_episode(rules_, log_.states(), path, options);
}

std::vector<agent::Figure> KitchenEnvironment::summary() const {
    return {{"score", state_.score},
            {"soups_served", state_.soups_served},
            {"shaped_score", state_.shaped_score},
            {"steps", static_cast<double>(state_.t)},
            {"invalid_actions", static_cast<double>(invalid_actions_)}};
}

std::unique_ptr<agent::Environment> make_kitchen_environment(const KitchenConfig& config) {
    return std::make_unique<KitchenEnvironment>(config);
}

}  // namespace i2a::kitchen
