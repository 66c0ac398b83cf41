// Draws of a simulated call latency (the replay planner's stand-in for a slow model). Private.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>

#include "i2a/planner_gateway/config.hpp"

namespace i2a::planner {

// Draws of a LatencyModel. A log-normal with mean m and 95th percentile q has sigma solving
// ln(q / m) = 1.645 sigma - sigma^2 / 2 (the smaller root) and mu = ln(m) - sigma^2 / 2.
//
// The draws are stratified: each block of kStrata draws takes one from each of the kStrata equal
// bands of probability, in random order, at a uniform point inside its band (Latin hypercube
// sampling). Every draw still follows the log-normal, but the mean of 56 draws of the paper's
// model misses the model's by 1.5 % (standard deviation) rather than the 4.7 % of independent
// draws, so a benchmark of a few dozen instructions measures the runtime more than the luck of
// its draws. Small blocks keep a run that ends inside a block close to balanced.
class LatencySampler {
public:
    static constexpr std::size_t kStrata = 8;

    LatencySampler(const LatencyModel& model, std::uint64_t seed) : model_(model), rng_(seed) {
        if (model.p95 > model.mean && model.mean.count() > 0) {
            const double r = std::log(static_cast<double>(model.p95.count()) / static_cast<double>(model.mean.count()));
            const double z = 1.6448536269514722;
            sigma_ = z - std::sqrt(std::max(0.0, z * z - 2.0 * r));
            mu_ = std::log(static_cast<double>(model.mean.count())) - sigma_ * sigma_ / 2.0;
        }
        std::iota(order_.begin(), order_.end(), std::size_t{0});
    }
    std::chrono::milliseconds next() {
        if (sigma_ <= 0.0) return model_.mean;
        if (drawn_ == kStrata) drawn_ = 0;
        if (drawn_ == 0) std::shuffle(order_.begin(), order_.end(), rng_);
        std::uniform_real_distribution<double> inside(0.0, 1.0);
        const double p = (static_cast<double>(order_[drawn_++]) + inside(rng_)) / static_cast<double>(kStrata);
        const double ms = std::exp(mu_ + sigma_ * standard_normal_quantile(p));
        return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(ms)));
    }

    // The x with Phi(x) = p, by bisection on Phi(x) = erfc(-x / sqrt 2) / 2 (to 1e-12; p in (0, 1),
    // clamped to +-12 at the ends).
    static double standard_normal_quantile(double p) {
        double lo = -12.0, hi = 12.0;
        for (int i = 0; i < 64 && hi - lo > 1e-12; ++i) {
            const double mid = 0.5 * (lo + hi);
            (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
    }

private:
    LatencyModel model_;
    std::mt19937_64 rng_;
    double mu_ = 0.0;
    double sigma_ = 0.0;
    std::array<std::size_t, kStrata> order_{};
    std::size_t drawn_ = 0;
};

}  // namespace i2a::planner
