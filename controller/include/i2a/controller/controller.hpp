// i2a::controller — the instruction-conditioned RSSM controller (paper section 3.2, appendix A).
//
// A Model holds the parameters, packed once for the chosen weight precision; it is immutable and shared by
// any number of Controllers. A Controller holds the latent state of one or more agents and steps them all
// in one batched pass, so each weight is read once per step for the whole batch (up to 8 agents per pass;
// larger batches re-read each 32-row panel from cache). Equations: controller/README.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "i2a/controller/hparams.hpp"
#include "i2a/controller/types.hpp"
#include "i2a/controller/weights.hpp"

namespace i2a::controller {

/// How the weights are stored. Accumulation is fp32 for fp32/bf16 and exact int32 for int8.
/// bf16: weights rounded to bf16, activations rounded to bf16 at each matrix product.
/// int8: weights quantised per output row (symmetric), activations per vector (symmetric, 8 bits).
enum class Precision { fp32, bf16, int8 };

/// "fp32", "bf16" or "int8".
const char* to_string(Precision precision) noexcept;
/// Parses "fp32", "bf16" or "int8"; throws i2a::ConfigError (key "precision") otherwise.
Precision parse_precision(std::string_view text);

/// Which kernels run a model's matrix products and element-wise passes.
///
/// - portable: C++ loops and Eigen, any processor;
/// - avx2: AVX2 + FMA (the vector part of x86-64-v3): bf16 weights widened to fp32 in registers, int8 through
///   VPMADDUBSW/VPMADDWD;
/// - avx512: AVX-512 F/BW/DQ/VL, plus AVX512_BF16 for bf16 weights and AVX512_VNNI for int8 weights;
/// - automatic: the I2A_SIMD environment variable when it is set, else the fastest path this processor runs.
enum class SimdPath { automatic, portable, avx2, avx512 };

/// "auto", "portable", "avx2" or "avx512".
const char* to_string(SimdPath path) noexcept;
/// Parses "auto", "portable", "avx2" or "avx512"; throws i2a::ConfigError (key "simd") otherwise.
SimdPath parse_simd_path(std::string_view text);
/// Whether this build and this processor can run `path` for weights of `precision` (automatic: always). When not,
/// `why` (if given) receives the reason, e.g. "this processor lacks avx512_vnni" or "not compiled in". Thread-safe.
bool simd_path_available(SimdPath path, Precision precision, std::string* why = nullptr);
/// The path `automatic` resolves to for `precision`: I2A_SIMD when set, else the fastest available one. Throws
/// i2a::ConfigError (key "I2A_SIMD") for an unknown value and i2a::Error naming the missing instructions when the
/// processor or the build cannot run the path it names. Never returns automatic.
SimdPath resolve_simd_path(SimdPath requested, Precision precision);
/// The instruction-set extensions of this processor that the kernels use or test for, in a fixed order (e.g.
/// "avx2", "fma", "avx512f", "avx512_vnni"); empty on a processor that is not x86-64. Thread-safe.
std::vector<std::string> cpu_simd_flags();

/// Options fixed when the weights are packed.
struct ModelOptions {
    Precision precision = Precision::fp32;
    /// The kernels to use. An explicit path the processor (or the build) cannot run makes Model::create throw:
    /// there is no silent fallback.
    SimdPath simd = SimdPath::automatic;
};

/// The parameters, packed for inference. Immutable after creation; safe to share between threads.
class Model {
  public:
    /// Validates `weights` against `hp` and packs them. Throws i2a::Error naming the tensor at fault, and the errors
    /// of resolve_simd_path(options.simd, options.precision).
    static std::shared_ptr<const Model> create(const HyperParams& hp, const Weights& weights,
                                               const ModelOptions& options = {});
    ~Model();
    Model(const Model&) = delete;
    Model& operator=(const Model&) = delete;

    const HyperParams& hparams() const noexcept;
    Precision precision() const noexcept;
    /// Name of the kernels in use, e.g. "avx512-vnni", "avx2-fma" or "portable".
    const char* kernel_name() const noexcept;
    /// The path the model runs on (never automatic).
    SimdPath simd_path() const noexcept;
    /// Bytes of packed weights one step of `batch` agents reads (encoder, core, posterior, actor, stop; plus the
    /// value head when `with_value`), including padding and quantisation scales. Not the layers that read only
    /// the conditioning embedding (they run when it changes), and of the columns fed by the one-hot latents z
    /// only the chosen ones: one per latent and agent, at most all of them.
    std::size_t step_weight_bytes(bool with_value = false, std::size_t batch = 1) const noexcept;
    /// Floating-point operations of one agent's step: 2 x multiply-adds of those layers, plus one addition per
    /// row of each chosen one-hot column.
    std::uint64_t step_flops(bool with_value = false) const noexcept;

    struct Impl;
    /// Internal to the controller library.
    const Impl& impl() const noexcept { return *impl_; }

  private:
    explicit Model(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

/// Behaviour of a Controller. Plain data.
struct ControllerOptions {
    float temperature = 0.8f;      ///< tau in softmax(logits / tau) for discrete actions
    float stop_threshold = 0.5f;   ///< p_stop at or above this completes the instruction in force
    bool strict = false;           ///< without an instruction in force, emit the no-op action
    bool greedy = false;           ///< argmax discrete actions and mean continuous actions instead of sampling
    bool latent_mode = false;      ///< each latent takes its most likely class instead of a posterior sample
    bool compute_value = false;    ///< also run the value head and fill StepResult::value
    std::int32_t noop_action = 0;  ///< discrete index of the no-op (continuous no-op is the zero vector)
    std::uint64_t seed = 1;        ///< sampling seed; each agent derives its own stream from it
};

/// Latent state and scratch memory for `agents` agents that share one Model.
///
/// Construction allocates everything; step(), step_batch() and reset() never allocate. Not thread-safe: one
/// thread steps a Controller (different Controllers may share a Model across threads). Neither copyable nor
/// movable.
class Controller {
  public:
    /// Throws i2a::ConfigError when `agents` is 0 or an option is out of range (key names it).
    Controller(std::shared_ptr<const Model> model, const ControllerOptions& options, std::size_t agents = 1);
    ~Controller();
    Controller(const Controller&) = delete;
    Controller& operator=(const Controller&) = delete;

    /// One step of a single-agent controller. Allocation-free. Refuses (status wrong_agent_count) when
    /// agents() != 1.
    StepResult step(const Observation& observation, const Setpoint& setpoint) noexcept;

    /// Steps all agents in one pass: `observations`, `setpoints` and `results` each hold agents() entries
    /// (`count` must equal agents()). An agent with bad input gets a refusal status and keeps its state; the
    /// others step normally. Returns ok, or the first refusal. Allocation-free.
    [[nodiscard]] StepStatus step_batch(const Observation* observations, const Setpoint* setpoints, StepResult* results,
                                        std::size_t count) noexcept;

    /// Starts a new episode for one agent: h, z, previous action and previous embedding are zeroed. The instruction
    /// bookkeeping is kept: an instruction whose stop head has fired stays completed, so the same id conditions
    /// nothing after the reset either (a new id is needed); one still in force stays in force. Its sampling stream
    /// continues. Allocation-free.
    void reset(std::size_t agent) noexcept;
    /// Resets every agent.
    void reset_all() noexcept;

    std::size_t agents() const noexcept;
    const Model& model() const noexcept { return *model_; }
    const ControllerOptions& options() const noexcept { return options_; }

    /// The deterministic state h_t of `agent` (deter floats), e.g. for tests and debugging.
    const float* deter_state(std::size_t agent) const noexcept;
    /// The stochastic state z_t of `agent` (stoch x classes floats, one-hot per latent), e.g. for tests.
    const float* latent_state(std::size_t agent) const noexcept;

    struct Workspace;

  private:
    std::shared_ptr<const Model> model_;
    ControllerOptions options_;
    std::unique_ptr<Workspace> ws_;
};

}  // namespace i2a::controller
