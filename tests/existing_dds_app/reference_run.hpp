// The fleet world and its scripted controllers stepped in one process, without DDS: what a run of
// fleet_sim driven over DDS must reproduce exactly, since both sides are deterministic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fleet_world.hpp"
#include "i2a/dds_app/fleet_controller.hpp"
#include "i2a/msg/messages.hpp"

namespace fleet_test {

/// Robot k's observation as fleet_sim puts it on the wire (agent id, episode and step included).
inline void observe(const fleet::FleetWorld& world, std::size_t k, std::uint64_t episode, std::uint64_t step,
                    i2a::msg::Observation& out) {
    world.observe(k, out.features, out.image_data, out.text_state);
    out.agent_id = world.id(k);
    out.episode = episode;
    out.step = step;
    out.image_encoding = i2a::msg::ImageEncoding::Gray8;
    out.image_width = fleet::floor_width;
    out.image_height = fleet::floor_height;
    out.reward = step == 0 ? 0.0f : world.robot(k).reward;
    out.done = world.done();
}

struct ReferenceRun {
    std::vector<std::uint64_t> episode_steps;  ///< lock-step rounds per episode (moves + 1)
    std::uint64_t solved = 0;
    std::uint64_t docked = 0;
    std::uint64_t stops = 0;  ///< instructions the controllers declared complete
    double score = 0.0;
};

/// Every robot told "dock" at the start of each episode, as the DDS tests' agents do: the
/// controllers answer every observation (the last one of an episode too) and drop an instruction
/// once they declare it complete.
inline ReferenceRun reference_run(const std::vector<std::string>& ids, std::uint64_t episodes, std::uint64_t horizon,
                                  std::uint64_t seed) {
    fleet::FleetWorld world({ids, horizon, seed});
    std::vector<i2a::dds_app::FleetController> controllers(ids.size());
    ReferenceRun r;
    i2a::msg::Observation obs;
    std::vector<std::int32_t> moves(ids.size());
    for (std::uint64_t e = 0; e < episodes; ++e) {
        world.reset(e);
        for (auto& c : controllers) {
            c.reset();
            c.set_instruction("dock");
        }
        for (std::uint64_t t = 0;; ++t) {
            for (std::size_t k = 0; k < ids.size(); ++k) {
                observe(world, k, e, t, obs);
                const auto d = controllers[k].step(obs);
                moves[k] = d.discrete;
                if (d.stopped) {
                    ++r.stops;
                    controllers[k].clear_instruction();
                }
            }
            if (world.done()) break;
            world.step(moves);
        }
        r.episode_steps.push_back(world.moves() + 1);
        r.solved += world.solved() ? 1 : 0;
        r.docked += world.docked_count();
        r.score += world.score();
    }
    return r;
}

}  // namespace fleet_test
