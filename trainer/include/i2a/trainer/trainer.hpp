// i2a::trainer — the controller's training loop on libtorch (paper section 3.4, appendix A).
//
// One update samples B windows of T steps from the replay store and minimises
//   L = L_model + L_value + L_actor + L_BC + L_stop
// (world model: symlog reconstruction, two-hot reward, continuation, KL balancing with free nats; actor and value
// on H-step imagined rollouts with lambda-returns and DreamerV3's return normalisation; behaviour cloning on the
// annotated segments; the stop head's binary cross-entropy), with Adam and global-norm gradient clipping. The
// model is the controller's exact architecture plus the trainer-only heads; export() writes safetensors that
// i2a::controller::Weights::load reads. This header needs no libtorch; the library does (target i2a::trainer,
// built when CMake finds libtorch and I2A_WITH_TORCH is ON).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "i2a/controller/hparams.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/controller/weights.hpp"
#include "i2a/trainer/replay.hpp"

namespace i2a::trainer {

/// Loss weights and optimiser settings. Defaults are the paper's (appendix A) where it gives them, DreamerV3's
/// otherwise; trainer/README.md lists each with its source.
struct TrainConfig {
    std::size_t batch = 16;        ///< B windows per update
    std::size_t sequence = 32;     ///< T steps per window
    std::size_t horizon = 15;      ///< H imagined steps
    std::size_t imagine_starts = 256;  ///< posterior states imagination starts from, drawn at random (0: all B x T)
    double learning_rate = 3e-4;   ///< Adam (paper)
    double adam_eps = 1e-8;
    double grad_clip = 40.0;       ///< global gradient norm (paper: clip 40)
    double gamma = 0.997;          ///< discount (DreamerV3: 1 - 1/333)
    double lambda = 0.95;          ///< lambda-return
    double kl_scale = 1.0;         ///< beta (paper)
    double free_nats = 1.5;        ///< per-step KL floor (paper; DreamerV3 uses 1)
    double kl_dyn = 0.5;           ///< KL balancing: dynamics share (DreamerV3)
    double kl_rep = 0.1;           ///< KL balancing: representation share (DreamerV3)
    double reward_scale = 1.0;     ///< lambda_r (paper)
    double cont_scale = 1.0;       ///< lambda_c (paper)
    double actor_scale = 1.0;      ///< lambda_A
    double value_scale = 1.0;      ///< lambda_V
    double bc_scale = 1.0;         ///< lambda_BC
    /// Also clone the action of a segment's last step (complete = 1), which is taken after the instruction was
    /// already complete: step t holds o_t, the result of a_{t-1}. Off by default.
    bool bc_last_step = false;
    double stop_scale = 1.0;
    /// Share of windows drawn around a completed segment, every instruction text equally often, instead of
    /// uniformly over steps (0: the paper's uniform windows). Rare labels (the soup's steps) get as many
    /// behaviour-cloning and stop-head targets as common ones.
    double balance_labels = 0.0;
    double entropy = 3e-4;         ///< actor entropy scale eta (DreamerV3)
    double return_decay = 0.99;    ///< EMA of the 5th-95th return percentile range (DreamerV3)
    int threads = 1;               ///< intra-op threads of libtorch
};

/// The mean of each loss term over one update, by name: "recon", "image", "reward", "cont", "dyn", "rep" (the
/// raw KL, before free nats), "kl" (the clipped, weighted term), "actor", "value", "bc", "stop", "return" (mean
/// imagined lambda-return), "entropy", "grad_norm", "total".
using LossTerms = std::map<std::string, double>;

/// The trainer state: model, optimiser, step counter and random streams. Not thread-safe.
class Trainer {
  public:
    /// A fresh model of sizes `hp` initialised from `seed`. Throws i2a::ConfigError for a bad config.
    Trainer(const controller::HyperParams& hp, const TrainConfig& config, std::uint64_t seed);
    ~Trainer();
    Trainer(const Trainer&) = delete;
    Trainer& operator=(const Trainer&) = delete;

    /// One gradient update on windows sampled from `store` (which must have the model's dims). Returns the loss
    /// terms. Throws i2a::Error when the store has no step or mismatched dims.
    LossTerms update(const ReplayStore& store);

    /// Writes the weights the Eigen controller loads (the inference tensors; with `trainer_tensors` also the
    /// trainer-only ones) with the sizes, forward-pass settings and `encoder`'s identity in `__metadata__`.
    void export_weights(const std::string& path, const controller::EncoderIdentity& encoder,
                        bool trainer_tensors = false) const;
    /// The current parameters as Weights (inference tensors, plus trainer-only ones when asked).
    controller::Weights weights(bool trainer_tensors = false) const;

    /// Saves model, optimiser, step, random streams and the return normaliser to the directory `dir` (created
    /// if absent; files are replaced atomically). Throws i2a::Error naming the file.
    void save_checkpoint(const std::string& dir) const;
    /// Restores a checkpoint saved by save_checkpoint with the same sizes; the next update continues where the
    /// saved run stopped. Throws i2a::Error naming the file and what does not match.
    void load_checkpoint(const std::string& dir);

    std::uint64_t step() const noexcept;
    const controller::HyperParams& hparams() const noexcept;
    const TrainConfig& config() const noexcept;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

/// A per-loss history for curves and the smoke test: one row per update.
struct LossHistory {
    std::vector<std::string> names;
    std::vector<std::vector<double>> rows;
    void add(const LossTerms& terms);
    /// Mean of term `name` over rows [begin, end).
    double mean(const std::string& name, std::size_t begin, std::size_t end) const;
    /// Writes CSV (header, then one row per update). Throws i2a::Error naming the file.
    void write_csv(const std::string& path) const;
};

/// Draws one panel per loss term (log-scale y where every value is positive) into a PNG. Throws i2a::Error
/// naming the file.
void write_loss_curves_png(const LossHistory& history, const std::string& path);

}  // namespace i2a::trainer
