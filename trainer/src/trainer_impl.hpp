// The trainer's internals shared by trainer.cpp (the update), losses.cpp (the objective) and checkpoint.cpp.
#pragma once

#include <random>

#include "i2a/trainer/trainer.hpp"
#include "torch_model.hpp"

namespace i2a::trainer::detail {

/// B windows of T steps, time-major: every tensor is [T, B, ...].
struct Batch {
    torch::Tensor features;   ///< [T, B, obs_dim] raw
    torch::Tensor image;      ///< [T, B, H, W, C] uint8, or undefined
    torch::Tensor action;     ///< [T, B, A + K]: one-hot discrete, then continuous (the core's input layout)
    torch::Tensor discrete;   ///< [T, B] long (0 where there is none)
    torch::Tensor reward;     ///< [T, B]
    torch::Tensor first;      ///< [T, B] bool: the state is reset before this step
    torch::Tensor terminal;   ///< [T, B] float
    torch::Tensor labelled;   ///< [T, B] bool
    torch::Tensor complete;   ///< [T, B] float
    torch::Tensor embedding;  ///< [T, B, E] (zeros where not labelled)
    torch::Tensor mask;       ///< [T, B] float: 1 for real steps, 0 for padding after a short track
};

/// Draws B windows of T consecutive steps of one track each, tracks chosen in proportion to their length and
/// starts uniformly; a track shorter than T is padded (mask 0). The window's first step starts from the zero
/// state. With `balanced` > 0, each window instead, with that probability, holds one completed segment's last
/// step at a uniform place, the segment drawn with weight 1 / (completions of its instruction text in the store):
/// every instruction as often as any other (TrainConfig::balance_labels).
Batch sample_batch(const ReplayStore& store, const controller::HyperParams& hp, std::size_t B, std::size_t T,
                   std::mt19937_64& rng, double balanced = 0.0);

/// DreamerV3's return normaliser: EMAs of the 5th and 95th percentile of the lambda-returns.
struct ReturnNorm {
    double low = 0.0, high = 0.0;
    bool initialised = false;
    /// Updates from `returns` and gives the scale max(1, high - low).
    double update(const torch::Tensor& returns, double decay);
};

/// The whole objective on one batch: fills `terms` and returns the scalar total to differentiate.
torch::Tensor objective(const TorchModel& model, const Batch& batch, const TrainConfig& config, ReturnNorm& norm,
                        LossTerms& terms);

}  // namespace i2a::trainer::detail

namespace i2a::trainer {

struct Trainer::Impl {
    Impl(const controller::HyperParams& hp, const TrainConfig& c, std::uint64_t seed);

    controller::HyperParams hp;
    TrainConfig config;
    detail::TorchModel model;
    std::unique_ptr<torch::optim::Adam> optimizer;
    std::mt19937_64 rng;
    detail::ReturnNorm norm;
    std::uint64_t step = 0;
    std::uint64_t seed = 0;
};

}  // namespace i2a::trainer
