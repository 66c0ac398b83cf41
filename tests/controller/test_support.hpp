// What the controller tests share: model sizes, perturbed weights and observation streams.
#pragma once

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "i2a/controller/controller.hpp"
#include "i2a/controller/hparams.hpp"
#include "i2a/controller/weights.hpp"

namespace i2a::controller::test {

/// A preset with a vector observation and both action kinds (image optional).
inline HyperParams sizes(const std::string& preset, int obs_dim = 24, int discrete = 6, int continuous = 2,
                         bool image = false) {
    HyperParams hp = hparams_preset(preset);
    hp.obs_dim = obs_dim;
    hp.discrete_actions = discrete;
    hp.continuous_actions = continuous;
    if (image) {
        hp.image_width = 32;
        hp.image_height = 16;
        hp.image_channels = 3;
        hp.cnn_depth = 4;
    }
    return hp;
}

/// Seeded weights whose biases and norm scales are also random, so every term of the equations is exercised.
inline Weights perturbed_weights(const HyperParams& hp, std::uint64_t seed) {
    Weights w = Weights::random(hp, seed);
    std::mt19937_64 gen(seed * 7 + 1);
    std::normal_distribution<float> nd(0.0f, 0.1f);
    for (auto& [name, t] : w.tensors()) {
        const bool bias = name.size() > 5 && name.compare(name.size() - 5, 5, ".bias") == 0;
        const bool scale = name.find(".norm.scale") != std::string::npos;
        if (bias)
            for (auto& v : t.data) v = nd(gen);
        if (scale)
            for (auto& v : t.data) v = 1.0f + nd(gen);
    }
    return w;
}

/// `n` observations of `dim` features with a few large values (symlog matters).
inline std::vector<std::vector<float>> observations(int dim, int n, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    std::normal_distribution<float> nd(0.0f, 2.0f);
    std::vector<std::vector<float>> out(n, std::vector<float>(dim));
    for (auto& o : out)
        for (auto& v : o) v = nd(gen) * (gen() % 8 == 0 ? 20.0f : 1.0f);
    return out;
}

inline std::vector<std::uint8_t> image(const HyperParams& hp, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    std::vector<std::uint8_t> img(static_cast<std::size_t>(hp.image_width) * hp.image_height * hp.image_channels);
    for (auto& v : img) v = static_cast<std::uint8_t>(gen() & 0xff);
    return img;
}

inline Observation view(const std::vector<float>& features, const std::vector<std::uint8_t>* img = nullptr,
                        const HyperParams* hp = nullptr) {
    Observation o;
    o.features = features.data();
    o.size = features.size();
    if (img && hp) o.image = ImageView{img->data(), hp->image_width, hp->image_height, hp->image_channels};
    return o;
}

/// An active setpoint with a deterministic unit-norm embedding.
inline Setpoint instruction(std::uint64_t id, int dim, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    Setpoint sp;
    sp.instruction_id = id;
    sp.active = true;
    sp.dim = static_cast<std::uint32_t>(dim);
    double n = 0.0;
    for (int i = 0; i < dim; ++i) n += (sp.embedding[i] = nd(gen)) * sp.embedding[i];
    for (int i = 0; i < dim; ++i) sp.embedding[i] = static_cast<float>(sp.embedding[i] / std::sqrt(n));
    return sp;
}

/// A fresh directory under the system temp dir, removed with the object.
class TempDir {
  public:
    explicit TempDir(const std::string& tag) {
        path_ = std::filesystem::temp_directory_path() /
                ("i2a-controller-" + tag + "-" + std::to_string(std::random_device{}()));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

  private:
    std::filesystem::path path_;
};

}  // namespace i2a::controller::test
