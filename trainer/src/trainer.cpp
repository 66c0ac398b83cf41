// The update step: sample windows, evaluate the objective, clip, Adam. And the weights export.
#include <algorithm>
#include <fstream>
#include <map>
#include <string>

#include "i2a/core/error.hpp"
#include "trainer_impl.hpp"

namespace i2a::trainer {

namespace detail {

Batch sample_batch(const ReplayStore& store, const controller::HyperParams& hp, std::size_t B, std::size_t T,
                   std::mt19937_64& rng, double balanced) {
    std::vector<const Track*> tracks;
    std::vector<double> lengths;
    for (const auto& e : store.episodes()) {
        for (const auto& t : e.tracks) {
            tracks.push_back(&t);
            lengths.push_back(static_cast<double>(t.steps.size()));
        }
    }
    if (tracks.empty()) throw Error("trainer: the replay store holds no step to train on");
    const ReplayDims& d = store.dims();
    const auto Ti = static_cast<std::int64_t>(T), Bi = static_cast<std::int64_t>(B);
    const std::int64_t O = d.obs_dim, A = d.discrete_actions, K = d.continuous_actions, E = d.embed_dim;
    Batch b;
    b.features = torch::zeros({Ti, Bi, O});
    if (d.image_bytes() > 0) {
        b.image = torch::zeros({Ti, Bi, static_cast<std::int64_t>(d.image_height),
                                static_cast<std::int64_t>(d.image_width), static_cast<std::int64_t>(d.image_channels)},
                               torch::kUInt8);
    }
    b.action = torch::zeros({Ti, Bi, A + K});
    b.discrete = torch::zeros({Ti, Bi}, torch::kLong);
    b.reward = torch::zeros({Ti, Bi});
    b.first = torch::zeros({Ti, Bi}, torch::kBool);
    b.terminal = torch::zeros({Ti, Bi});
    b.labelled = torch::zeros({Ti, Bi}, torch::kBool);
    b.complete = torch::zeros({Ti, Bi});
    b.embedding = torch::zeros({Ti, Bi, E});
    b.mask = torch::zeros({Ti, Bi});
    auto f = b.features.accessor<float, 3>();
    auto act = b.action.accessor<float, 3>();
    auto dis = b.discrete.accessor<std::int64_t, 2>();
    auto rew = b.reward.accessor<float, 2>();
    auto first = b.first.accessor<bool, 2>();
    auto term = b.terminal.accessor<float, 2>();
    auto lab = b.labelled.accessor<bool, 2>();
    auto comp = b.complete.accessor<float, 2>();
    auto emb = b.embedding.accessor<float, 3>();
    auto mask = b.mask.accessor<float, 2>();
    std::discrete_distribution<std::size_t> pick(lengths.begin(), lengths.end());
    // Completed segments (track, step of the completion), weighted 1 / completions of the same instruction.
    std::vector<std::pair<const Track*, std::size_t>> completions;
    std::vector<double> weights;
    if (balanced > 0.0) {
        std::map<std::string, std::size_t> count;
        for (const Track* t : tracks) {
            for (std::size_t k = 0; k < t->steps.size(); ++k) {
                const Step& s = t->steps[k];
                if (s.labelled && s.complete) {
                    completions.emplace_back(t, k);
                    ++count[s.instruction];
                }
            }
        }
        for (const auto& [t, k] : completions) weights.push_back(1.0 / static_cast<double>(count[t->steps[k].instruction]));
    }
    std::bernoulli_distribution take_completion(completions.empty() ? 0.0 : std::min(1.0, balanced));
    std::discrete_distribution<std::size_t> pick_completion(weights.begin(), weights.end());
    const std::size_t image_bytes = d.image_bytes();
    for (std::int64_t j = 0; j < Bi; ++j) {
        const Track* chosen = nullptr;
        std::size_t start = 0;
        if (take_completion(rng)) {
            const auto& [t, at] = completions[pick_completion(rng)];
            chosen = t;
            start = at - std::uniform_int_distribution<std::size_t>(0, std::min(T - 1, at))(rng);
            if (t->steps.size() > T) start = std::min(start, t->steps.size() - T);
            else start = 0;
        } else {
            chosen = tracks[pick(rng)];
            const std::size_t len = chosen->steps.size();
            start = len > T ? std::uniform_int_distribution<std::size_t>(0, len - T)(rng) : 0;
        }
        const Track& tr = *chosen;
        const std::size_t n = tr.steps.size();
        for (std::int64_t t = 0; t < Ti && start + static_cast<std::size_t>(t) < n; ++t) {
            const Step& s = tr.steps[start + static_cast<std::size_t>(t)];
            for (std::int64_t i = 0; i < O; ++i) f[t][j][i] = s.features[static_cast<std::size_t>(i)];
            if (image_bytes > 0) std::memcpy(b.image[t][j].data_ptr<std::uint8_t>(), s.image.data(), image_bytes);
            if (A > 0) {
                act[t][j][s.discrete] = 1.0f;
                dis[t][j] = s.discrete;
            }
            for (std::int64_t i = 0; i < K; ++i) act[t][j][A + i] = s.continuous[static_cast<std::size_t>(i)];
            rew[t][j] = s.reward;
            first[t][j] = s.first;
            term[t][j] = s.terminal ? 1.0f : 0.0f;
            lab[t][j] = s.labelled;
            comp[t][j] = s.complete ? 1.0f : 0.0f;
            if (s.labelled) {
                for (std::int64_t i = 0; i < E; ++i) emb[t][j][i] = s.embedding[static_cast<std::size_t>(i)];
            }
            mask[t][j] = 1.0f;
        }
    }
    (void)hp;
    return b;
}

}  // namespace detail

Trainer::Impl::Impl(const controller::HyperParams& h, const TrainConfig& c, std::uint64_t s)
    : hp(h), config(c), model(h), rng(s), seed(s) {
    auto require = [](bool ok, const char* key, const char* msg) {
        if (!ok) throw ConfigError("", 0, key, msg);
    };
    require(c.batch >= 1, "batch", "must be at least 1");
    require(c.sequence >= 1, "sequence", "must be at least 1");
    require(c.horizon >= 1, "horizon", "must be at least 1");
    require(c.learning_rate > 0.0, "learning_rate", "must be positive");
    require(c.grad_clip > 0.0, "grad_clip", "must be positive");
    require(c.gamma > 0.0 && c.gamma <= 1.0, "gamma", "must be in (0, 1]");
    require(c.lambda >= 0.0 && c.lambda <= 1.0, "lambda", "must be in [0, 1]");
    require(c.free_nats >= 0.0, "free_nats", "must not be negative");
    require(c.threads >= 1, "threads", "must be at least 1");
    require(c.balance_labels >= 0.0 && c.balance_labels <= 1.0, "balance_labels", "must be in [0, 1]");
    torch::set_num_threads(c.threads);
    model.generator().set_current_seed(s);
    model.init(s);
    optimizer = std::make_unique<torch::optim::Adam>(
        model.parameters(), torch::optim::AdamOptions(c.learning_rate).eps(c.adam_eps));
}

Trainer::Trainer(const controller::HyperParams& hp, const TrainConfig& config, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(hp, config, seed)) {}

Trainer::~Trainer() = default;

std::uint64_t Trainer::step() const noexcept { return impl_->step; }
const controller::HyperParams& Trainer::hparams() const noexcept { return impl_->hp; }
const TrainConfig& Trainer::config() const noexcept { return impl_->config; }

LossTerms Trainer::update(const ReplayStore& store) {
    Impl& m = *impl_;
    const ReplayDims& d = store.dims();
    const controller::HyperParams& hp = m.hp;
    if (d.obs_dim != static_cast<std::uint32_t>(hp.obs_dim) ||
        d.discrete_actions != static_cast<std::uint32_t>(hp.discrete_actions) ||
        d.continuous_actions != static_cast<std::uint32_t>(hp.continuous_actions) ||
        d.embed_dim != static_cast<std::uint32_t>(hp.embed_dim) ||
        d.image_width != static_cast<std::uint32_t>(hp.image_width) ||
        d.image_height != static_cast<std::uint32_t>(hp.image_height) ||
        d.image_channels != static_cast<std::uint32_t>(hp.image_channels)) {
        throw Error("trainer: the replay store (" + to_string(d) + ") does not match the model (obs_dim " +
                    std::to_string(hp.obs_dim) + ", discrete " + std::to_string(hp.discrete_actions) +
                    ", continuous " + std::to_string(hp.continuous_actions) + ", embed_dim " +
                    std::to_string(hp.embed_dim) + ")");
    }
    torch::set_num_threads(m.config.threads);
    const detail::Batch batch = detail::sample_batch(store, hp, m.config.batch, m.config.sequence, m.rng, m.config.balance_labels);
    LossTerms terms;
    m.optimizer->zero_grad();
    torch::Tensor total = detail::objective(m.model, batch, m.config, m.norm, terms);
    total.backward();
    terms["grad_norm"] = torch::nn::utils::clip_grad_norm_(m.model.parameters(), m.config.grad_clip);
    m.optimizer->step();
    ++m.step;
    return terms;
}

controller::Weights Trainer::weights(bool trainer_tensors) const { return impl_->model.to_weights(trainer_tensors); }

void Trainer::export_weights(const std::string& path, const controller::EncoderIdentity& encoder,
                             bool trainer_tensors) const {
    controller::Weights w = weights(trainer_tensors);
    w.validate(impl_->hp, path);
    set_encoder_identity(w, encoder);
    w.metadata()["i2a.trainer.step"] = std::to_string(impl_->step);
    w.save(path);
}

void LossHistory::add(const LossTerms& terms) {
    if (names.empty()) {
        for (const auto& [k, v] : terms) names.push_back(k);
    }
    std::vector<double> row;
    for (const auto& n : names) {
        const auto it = terms.find(n);
        row.push_back(it == terms.end() ? std::nan("") : it->second);
    }
    rows.push_back(std::move(row));
}

double LossHistory::mean(const std::string& name, std::size_t begin, std::size_t end) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw Error("loss history: no term '" + name + "'");
    const auto col = static_cast<std::size_t>(it - names.begin());
    end = std::min(end, rows.size());
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = begin; i < end; ++i) {
        sum += rows[i][col];
        ++n;
    }
    return n ? sum / static_cast<double>(n) : std::nan("");
}

void LossHistory::write_csv(const std::string& path) const {
    std::ofstream out(path, std::ios::trunc);
    if (!out) throw Error(path + ": cannot open for writing");
    out.precision(17);  // reads back to the same doubles (a resumed run continues the same history)
    out << "update";
    for (const auto& n : names) out << ',' << n;
    out << '\n';
    for (std::size_t i = 0; i < rows.size(); ++i) {
        out << i + 1;
        for (double v : rows[i]) out << ',' << v;
        out << '\n';
    }
    if (!out) throw Error(path + ": write failed");
}

}  // namespace i2a::trainer
