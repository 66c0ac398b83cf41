// i2a::controller — what goes into and comes out of one control step.
//
// None of these types depend on the middleware: an observation is a view of caller-owned memory,
// and the setpoint is a fixed-size value that can be copied through a lock-free latest-value mailbox.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace i2a::controller {

/// A raw 8-bit image, row-major height x width x channels (HWC), owned by the caller.
struct ImageView {
    const std::uint8_t* data = nullptr;
    int width = 0;
    int height = 0;
    int channels = 0;
};

/// One observation: the feature vector (caller-owned, `size` floats) and an optional image.
/// Only read during the step that receives it.
struct Observation {
    const float* features = nullptr;
    std::size_t size = 0;
    ImageView image{};
};

/// The instruction in force, as the controller sees it: id, whether it is in force, and its embedding.
///
/// Fixed size and trivially copyable so that a planner thread can publish it to the controller thread through
/// a latest-value mailbox without allocating or locking. The embedding is computed once when the instruction
/// arrives (see LanguageEncoder), never per step.
struct Setpoint {
    /// Largest embedding a setpoint carries (OpenAI-compatible embedding sizes up to 1536 fit).
    static constexpr std::size_t kCapacity = 1536;

    std::uint64_t instruction_id = 0;  ///< monotonic per agent; a new id starts a new instruction.
    bool active = false;               ///< false: no instruction in force (the null embedding is used).
    std::uint32_t dim = 0;             ///< used length of `embedding`; must equal the model's embed_dim.
    std::array<float, kCapacity> embedding{};
};
static_assert(std::is_trivially_copyable_v<Setpoint>, "Setpoint crosses threads through a byte-copying mailbox");

/// The action chosen at one step: a discrete index (-1 when the action space has none) and/or a continuous
/// vector in [-1, 1].
struct Action {
    /// Largest continuous action vector.
    static constexpr std::size_t kMaxContinuous = 64;

    std::int32_t discrete = -1;
    std::uint32_t continuous_size = 0;
    std::array<float, kMaxContinuous> continuous{};
};
static_assert(std::is_trivially_copyable_v<Action>);

/// Why a step was refused. A refused step leaves that agent's latent state untouched.
enum class StepStatus : std::uint8_t {
    ok = 0,
    wrong_agent_count,       ///< step() on a multi-agent controller, or a batch of the wrong size
    observation_size,        ///< features size differs from the model's obs_dim (or null data)
    observation_not_finite,  ///< a feature is NaN or infinite
    image_missing,           ///< the model has an image encoder and no image was given
    image_shape,             ///< the image's width/height/channels differ from the model's
    embedding_size,          ///< an active setpoint whose dim differs from the model's embed_dim
    embedding_not_finite,    ///< an active setpoint whose embedding holds NaN or infinity
};

/// A short English description of a status, e.g. "observation has the wrong number of features".
const char* to_string(StepStatus status) noexcept;

/// The outcome of one agent's step.
struct [[nodiscard]] StepResult {
    StepStatus status = StepStatus::ok;
    Action action{};
    float p_stop = 0.0f;                ///< sigma(g(s_t, e_t)), in (0, 1); 0 when the strict mode held a no-op
    float value = 0.0f;                 ///< value estimate, when ControllerOptions::compute_value is set (else 0)
    std::uint64_t instruction_id = 0;   ///< the instruction that conditioned this step (0 when none)
    bool instruction_in_force = false;  ///< an active, not yet completed instruction conditioned this step
    bool stopped = false;               ///< p_stop crossed the threshold at this step: the instruction is complete
    bool noop = false;                  ///< strict mode emitted the no-op action (no instruction in force)

    bool ok() const noexcept { return status == StepStatus::ok; }
};
static_assert(std::is_trivially_copyable_v<StepResult>);

}  // namespace i2a::controller
