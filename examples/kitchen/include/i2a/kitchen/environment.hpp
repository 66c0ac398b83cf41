// i2a kitchen — the kitchen as an i2a::agent::Environment (two chefs, agents 0 and 1).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/kitchen/render.hpp"
#include "i2a/kitchen/rules.hpp"
#include "i2a/kitchen/subtasks.hpp"

namespace i2a::kitchen {

/// What a kitchen environment is made from.
struct KitchenConfig {
    std::string layout = "cramped_room";  ///< a Layout::named() name
    std::uint64_t horizon = 400;          ///< steps per episode
    std::uint32_t image_width = 0;        ///< observation image size (RGB8); 0 x 0 = no image
    std::uint32_t image_height = 0;
    std::uint64_t seed = 0;     ///< used by random_start (the rules are deterministic)
    bool random_start = false;  ///< start cells drawn with the seed (the original's random_start_pos)
    bool random_items = false;  ///< Rules::random_items_start with the seed (cells, facings, held items, pots,
                                ///< counters); takes precedence over random_start
    bool text_state = true;     ///< observations carry text_state()
    RulesConfig rules;          ///< cook time, rewards, shaping (rules.horizon is replaced by `horizon`)
};

/// The kitchen. Observations: feature vector (observation.hpp, feature::dim floats), optional RGB8
/// image (render.hpp), text state, reward = the team's sparse reward of the last step (the same
/// for both chefs), done at the horizon. Actions: discrete, the Move indices (stay = 4 is the
/// no-op); an action without a discrete index, or with one outside 0..5, counts as stay and is
/// counted in invalid_actions(). Not thread-safe (one thread, as the Environment interface says).
class KitchenEnvironment final : public agent::Environment {
  public:
    /// Throws i2a::ConfigError (key `layout`, `horizon` or `image`) for an unknown layout, a zero
    /// horizon, or an image size that is 0 in one dimension only or too small for the layout.
    explicit KitchenEnvironment(const KitchenConfig& config);

    std::string_view kind() const noexcept override { return "kitchen"; }
    agent::EnvironmentInfo info() const override;
    /// Starts again: the standard start, or a random start drawn from `seed` when random_start.
    void reset(std::uint64_t seed) override;
    void step(const std::vector<msg::Action>& actions) override;
    void observe(std::size_t agent, msg::Observation& out) const override;
    bool done() const override;
    /// {"score", "soups_served", "shaped_score", "steps", "invalid_actions"}.
    std::vector<agent::Figure> summary() const override;

    /// Applies a joint move directly (what step() does after decoding the actions).
    StepResult step_moves(std::array<Move, 2> moves);

    const Rules& rules() const noexcept { return rules_; }
    const KitchenConfig& config() const noexcept { return config_; }
    const KitchenState& state() const noexcept { return state_; }
    /// The episode so far (states and per-chef events): what judge() reads.
    const EpisodeLog& log() const noexcept { return log_; }
    const StepResult& last_step() const noexcept { return last_; }
    /// Writes the episode so far as a PNG sheet (record_episode on log().states()). Throws like it.
    void record(const std::string& path, const RecordOptions& options = {}) const;
    std::uint64_t invalid_actions() const noexcept { return invalid_actions_; }

  private:
    KitchenConfig config_;
    Rules rules_;
    KitchenState state_;
    EpisodeLog log_;
    StepResult last_;
    std::uint64_t invalid_actions_ = 0;
};

/// The factory the runtime uses: a kitchen from its config. Throws like KitchenEnvironment.
std::unique_ptr<agent::Environment> make_kitchen_environment(const KitchenConfig& config);

}  // namespace i2a::kitchen
