// One batched control step: every layer runs once over all agents, so each weight is read once per step.
// Equations: controller/README.md. Nothing here allocates after the constructor.
#include "i2a/controller/controller.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "i2a/core/error.hpp"
#include "model_impl.hpp"
#include "rng.hpp"

namespace i2a::controller {

using detail::AlignedVector;

const char* to_string(StepStatus status) noexcept {
    switch (status) {
        case StepStatus::ok:
            return "ok";
        case StepStatus::wrong_agent_count:
            return "the number of agents in the step differs from the controller's";
        case StepStatus::observation_size:
            return "observation has the wrong number of features";
        case StepStatus::observation_not_finite:
            return "observation holds NaN or infinity";
        case StepStatus::image_missing:
            return "the model needs an image and the observation has none";
        case StepStatus::image_shape:
            return "image width, height or channels differ from the model's";
        case StepStatus::embedding_size:
            return "instruction embedding size differs from the model's embed_dim";
        case StepStatus::embedding_not_finite:
            return "instruction embedding holds NaN or infinity";
    }
    return "unknown status";
}

namespace {

struct Track {
    std::uint64_t id = 0;
    bool have = false;       // an instruction id has been seen (resets keep it)
    bool completed = false;  // its stop head fired
};

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

// In-place softmax of n logits (scaled by 1/temperature).
void softmax(float* p, int n, float inv_temperature) {
    Eigen::Map<Eigen::ArrayXf> v(p, n);
    const float m = v.maxCoeff();
    v = ((v - m) * inv_temperature).exp();
    v /= v.sum();
}

// The first i whose cumulative probability exceeds u (n - 1 when u is beyond the rounded total). The running sum
// never decreases, so that index is the count of sums at or below u: no branch to mispredict.
int sample(const float* probs, int n, float u) {
    float c = 0.0f;
    int k = 0;
    for (int i = 0; i + 1 < n; ++i) {
        c += probs[i];
        k += c <= u;
    }
    return k;
}

int argmax(const float* v, int n) { return static_cast<int>(std::max_element(v, v + n) - v); }

// v - v is 0 for a finite value and NaN for NaN or infinity, and a NaN survives a sum: one vectorised pass, no
// branch per value (a scalar loop with an early exit was a tenth of a small model's step).
bool all_finite(const float* v, std::size_t n) {
    const Eigen::Map<const Eigen::ArrayXf> a(v, static_cast<Eigen::Index>(n));
    return n == 0 || !std::isnan((a - a).sum());
}

}  // namespace

void detail::norm_silu_eigen(float* y, std::size_t ys, int rows, int n, const float* scale, float eps) {
    const Eigen::Map<const Eigen::ArrayXf> s(scale, n);
    for (int r = 0; r < rows; ++r) {
        Eigen::Map<Eigen::ArrayXf> v(y + r * ys, n);
        const float inv = 1.0f / std::sqrt(v.square().mean() + eps);
        v = v * inv * s;
        v = v / (1.0f + (-v).exp());
    }
}

void detail::gru_eigen(const float* gates, const float* h, float* out, int n) {
    using CMap = Eigen::Map<const Eigen::ArrayXf>;
    const CMap reset(gates, n), cand(gates + n, n), update(gates + 2 * n, n), prev(h, n);
    Eigen::Map<Eigen::ArrayXf>(out, n) =
        prev + (1.0f + (1.0f - update).exp()).inverse() * (((1.0f + (-reset).exp()).inverse() * cand).tanh() - prev);
}

void detail::symlog_eigen(const float* in, float* out, int n) {
    const Eigen::Map<const Eigen::ArrayXf> v(in, n);
    Eigen::Map<Eigen::ArrayXf>(out, n) = v.sign() * v.abs().log1p();
}

void detail::softmax_mix_eigen(float* x, int groups, int classes, float unimix) {
    for (int g = 0; g < groups; ++g) {
        Eigen::Map<Eigen::ArrayXf> v(x + static_cast<std::size_t>(g) * classes, classes);
        v = (v - v.maxCoeff()).exp();
        v = v * ((1.0f - unimix) / v.sum()) + unimix / static_cast<float>(classes);
    }
}

struct Controller::Workspace {
    std::size_t n = 0;
    // Latent state per agent. The previous projected embedding ê_{t-1} enters the core only through
    // hid_prev = instr.hid's term of it (Model::Impl::hid_term).
    AlignedVector<float> h, z, a_prev, hid_prev;
    AlignedVector<std::int32_t> z_prev;  // z_{t-1} as the column of each latent's class (-1: none, after a reset)
    std::vector<detail::Rng> rng;
    std::vector<Track> track;
    // Per agent, the terms of the conditioning embedding it used last (cond_key): valid as long as the
    // embedding's bytes are the same, whatever its instruction id. cond_null: they are the null embedding's.
    AlignedVector<float> cond_key, cond_hid, cond_post, cond_actor, cond_stop, cond_value;
    std::vector<std::uint8_t> cond_null;
    std::vector<std::uint8_t> hid_stale;  // hid_prev differs from cond_hid (after a reset or a new embedding)
    // Per-step flags.
    std::vector<std::uint8_t> valid, in_force, fresh;
    // Scratch.
    AlignedVector<std::uint32_t> words;
    AlignedVector<float> xscale;
    std::size_t words_stride = 0;
    AlignedVector<std::int32_t> z_new;  // z_t as columns
    AlignedVector<float> term_ehat, term_x3, x_sym, enc_a, enc_b, core_x, u, gates, h_new, post_in, post_h, logits,
        actor_a, actor_b, stop_a, stop_b, value_a, value_b, actor_out, stop_out, value_out;
    AlignedVector<float> fmap_a, fmap_b, im2col;

    template <class T>
    static void size(AlignedVector<T>& v, std::size_t n) {
        v.assign(n, T{});
    }

    // Rows that Eigen reduces (softmax sums) start on a 64-byte boundary for every agent: its vectorised sums
    // depend on the alignment, and an agent must get the same result in a batch as alone.
    static std::size_t padded(int width) { return (static_cast<std::size_t>(width) + 15) / 16 * 16; }

    // Agent b's slice of a per-agent array of `width` floats.
    static float* at(AlignedVector<float>& v, std::size_t b, std::size_t width) { return v.data() + b * width; }

    // Gives agent b the null embedding's terms (computed once by the model).
    void use_null_terms(const Model::Impl& m, std::size_t b) {
        auto put = [b](const AlignedVector<float>& from, AlignedVector<float>& to) {
            std::copy(from.begin(), from.end(), at(to, b, from.size()));
        };
        put(m.null_embedding, cond_key);
        put(m.null_hid, cond_hid);
        put(m.null_post, cond_post);
        put(m.null_actor, cond_actor);
        put(m.null_stop, cond_stop);
        put(m.null_value, cond_value);
        cond_null[b] = 1;
        hid_stale[b] = 1;
    }
};

Controller::Controller(std::shared_ptr<const Model> model, const ControllerOptions& options, std::size_t agents)
    : model_(std::move(model)), options_(options), ws_(std::make_unique<Workspace>()) {
    if (!model_) throw ConfigError("", 0, "controller", "no model");
    if (agents == 0 || agents > 4096) throw ConfigError("", 0, "agents", "must be in [1, 4096]");
    if (!(options.temperature > 0.0f) || !std::isfinite(options.temperature)) {
        throw ConfigError("", 0, "temperature", "must be a positive number");
    }
    if (!(options.stop_threshold > 0.0f && options.stop_threshold <= 1.0f)) {
        throw ConfigError("", 0, "stop_threshold", "must be in (0, 1]");
    }
    const HyperParams& hp = model_->hparams();
    if (hp.discrete_actions > 0 && (options.noop_action < 0 || options.noop_action >= hp.discrete_actions)) {
        throw ConfigError("", 0, "noop_action",
                          "must be a discrete action index in [0, " + std::to_string(hp.discrete_actions) + ")");
    }
    const auto& m = model_->impl();
    Workspace& w = *ws_;
    const std::size_t n = agents;
    w.n = n;
    const std::size_t D = hp.deter, H = hp.hidden, U = hp.units, T = hp.token_dim();
    Workspace::size(w.h, n * D);
    Workspace::size(w.z, n * hp.latent_dim());
    Workspace::size(w.a_prev, n * hp.action_input_dim());
    Workspace::size(w.hid_prev, n * D);
    w.z_prev.assign(n * hp.stoch, -1);
    Workspace::size(w.z_new, n * hp.stoch);
    Workspace::size(w.cond_key, n * hp.embed_dim);
    Workspace::size(w.cond_hid, n * D);
    Workspace::size(w.cond_post, n * H);
    for (auto* v : {&w.cond_actor, &w.cond_stop, &w.cond_value}) Workspace::size(*v, n * U);
    w.cond_null.assign(n, 1);
    w.hid_stale.assign(n, 1);
    for (std::size_t b = 0; b < n; ++b) {
        // Every agent starts from the null embedding's terms and the reset state.
        w.use_null_terms(m, b);
        std::copy(m.reset_hid.begin(), m.reset_hid.end(), Workspace::at(w.hid_prev, b, D));
    }
    w.rng.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t s = options.seed ^ (0x632be59bd9b4e019ULL * (i + 1));
        w.rng[i].reseed(detail::splitmix64(s));
    }
    w.track.assign(n, Track{});
    w.valid.assign(n, 0);
    w.in_force.assign(n, 0);
    w.fresh.assign(n, 0);
    w.words_stride = static_cast<std::size_t>(m.max_ksteps);
    Workspace::size(w.words, std::max(n * w.words_stride, n * m.max_conv_words));
    Workspace::size(w.xscale, n * std::max(static_cast<std::size_t>(m.max_scale_stride), m.max_conv_scales));
    Workspace::size(w.term_ehat, H);
    Workspace::size(w.term_x3, H);
    Workspace::size(w.x_sym, n * std::max(hp.obs_dim, 1));
    Workspace::size(w.enc_a, n * U);
    Workspace::size(w.enc_b, n * U);
    Workspace::size(w.core_x, n * 3 * H);
    Workspace::size(w.u, n * D);
    Workspace::size(w.gates, n * 3 * D);
    Workspace::size(w.h_new, n * D);
    Workspace::size(w.post_in, n * (D + T));
    Workspace::size(w.post_h, n * H);
    Workspace::size(w.logits, n * hp.latent_dim());
    for (auto* v : {&w.actor_a, &w.actor_b, &w.stop_a, &w.stop_b, &w.value_a, &w.value_b}) Workspace::size(*v, n * U);
    Workspace::size(w.actor_out, n * Workspace::padded(hp.actor_out_dim()));
    Workspace::size(w.stop_out, n);
    Workspace::size(w.value_out, n * Workspace::padded(hp.value_bins));
    Workspace::size(w.fmap_a, n * m.max_fmap);
    Workspace::size(w.fmap_b, n * m.max_fmap);
    Workspace::size(w.im2col, n * m.max_conv_cols);
}

Controller::~Controller() = default;

std::size_t Controller::agents() const noexcept { return ws_->n; }

const float* Controller::deter_state(std::size_t agent) const noexcept {
    return agent < ws_->n ? ws_->h.data() + agent * model_->hparams().deter : nullptr;
}

const float* Controller::latent_state(std::size_t agent) const noexcept {
    return agent < ws_->n ? ws_->z.data() + agent * model_->hparams().latent_dim() : nullptr;
}

void Controller::reset(std::size_t agent) noexcept {
    Workspace& w = *ws_;
    if (agent >= w.n) return;
    const HyperParams& hp = model_->hparams();
    auto zero = [agent](AlignedVector<float>& v, std::size_t width) {
        std::fill_n(v.begin() + static_cast<std::ptrdiff_t>(agent * width), width, 0.0f);
    };
    zero(w.h, hp.deter);
    zero(w.z, hp.latent_dim());
    std::fill_n(w.z_prev.begin() + static_cast<std::ptrdiff_t>(agent * hp.stoch), hp.stoch, -1);
    zero(w.a_prev, hp.action_input_dim());
    const auto& reset_hid = model_->impl().reset_hid;
    std::copy(reset_hid.begin(), reset_hid.end(), Workspace::at(w.hid_prev, agent, hp.deter));
    w.hid_stale[agent] = 1;
    // w.track is kept: a reset starts an episode, not an instruction. The planner answers a completed instruction
    // with a new id; until then, the completed one must not condition the new episode.
}

void Controller::reset_all() noexcept {
    for (std::size_t i = 0; i < ws_->n; ++i) reset(i);
}

StepResult Controller::step(const Observation& observation, const Setpoint& setpoint) noexcept {
    StepResult r;
    if (ws_->n != 1) {
        r.status = StepStatus::wrong_agent_count;
        return r;
    }
    (void)step_batch(&observation, &setpoint, &r, 1);
    return r;
}

namespace {

// The pieces of one step, over all agents of a workspace.
class Pass {
  public:
    Pass(const Model::Impl& m, Controller::Workspace& w, const ControllerOptions& o)
        : m_(m), hp_(m.hp), w_(w), o_(o), n_(static_cast<int>(w.n)) {}

    void dense(const detail::DenseLayer& l, const float* x, std::size_t xs, float* y, std::size_t ys) {
        prepare(l, x, xs);
        multiply(l, y, ys);
    }
    void prepare(const detail::DenseLayer& l, const float* x, std::size_t xs) {
        l.matrix.prepare(x, xs, n_, w_.words.data(), w_.words_stride, w_.xscale.data());
    }
    // Multiplies the prepared input (which must have l's width and precision), adds `add` (per agent, stride
    // `as`) when given and the one-hot columns of the latents `z` (stoch per agent), and applies norm + SiLU.
    void multiply(const detail::DenseLayer& l, float* y, std::size_t ys, const float* add = nullptr, std::size_t as = 0,
                  const std::int32_t* z = nullptr) {
        const bool matrix = l.matrix.rows() > 0;
        if (matrix) l.matrix.multiply(w_.words.data(), w_.words_stride, w_.xscale.data(), n_, y, ys, add, as);
        if (!l.onehot.empty()) {
            const std::size_t S = hp_.stoch;
            l.onehot.gather(z, S, hp_.stoch, n_, matrix ? y : l.bias.data(), matrix ? ys : 0, y, ys);
        }
        if (l.norm()) m_.norm_silu(y, ys, n_, l.rows(), l.norm_scale.data(), detail::kNormEps);
    }

    // y = blocks(own slices of x) [+ add] [+ shared(common)], then RMSNorm + SiLU when the layer has it.
    void block(const detail::BlockLayer& l, const float* x, std::size_t xs, const float* common, std::size_t cs,
               float* y, std::size_t ys, const float* add = nullptr, std::size_t as = 0) {
        for (std::size_t g = 0; g < l.blocks.size(); ++g) {
            const auto& mat = l.blocks[g];
            const std::size_t o = g * l.out_per_block;
            mat.prepare(x + g * l.in_per_block, xs, n_, w_.words.data(), w_.words_stride, w_.xscale.data());
            mat.multiply(w_.words.data(), w_.words_stride, w_.xscale.data(), n_, y + o, ys, add ? add + o : nullptr,
                         as);
        }
        const int out = static_cast<int>(l.blocks.size()) * l.out_per_block;
        if (l.shared.rows() > 0) {
            // The blocks' sums are the addend of the shared product, in place.
            l.shared.prepare(common, cs, n_, w_.words.data(), w_.words_stride, w_.xscale.data());
            l.shared.multiply(w_.words.data(), w_.words_stride, w_.xscale.data(), n_, y, ys, y, ys);
        }
        if (!l.norm_scale.empty()) {
            m_.norm_silu(y, ys, n_, out, l.norm_scale.data(), detail::kNormEps);
        }
    }

    // h_t = f(h_{t-1}, z_{t-1}, a_{t-1}, ê_{t-1}): DreamerV3's block GRU with a fourth input branch.
    void core() {
        const std::size_t D = hp_.deter, H = hp_.hidden, G = hp_.blocks, Dg = D / G;
        dense(m_.dynin[0], w_.h.data(), D, w_.core_x.data(), 3 * H);
        multiply(m_.dynin[1], w_.core_x.data() + H, 3 * H, nullptr, 0, w_.z_prev.data());  // one-hot z_{t-1}
        dense(m_.dynin[2], w_.a_prev.data(), hp_.action_input_dim(), w_.core_x.data() + 2 * H, 3 * H);
        // Block g reads [h_{t-1}[g] | x0 x1 x2 | N(dynin3(ê_{t-1}))]: its own slice of h, the branches shared by all
        // blocks, and the instruction branch, whose product (with the bias) is the cached hid_prev.
        block(m_.dynhid, w_.h.data(), D, w_.core_x.data(), 3 * H, w_.u.data(), D, w_.hid_prev.data(), D);
        block(m_.dyngru, w_.u.data(), D, nullptr, 0, w_.gates.data(), 3 * D);
        for (int b = 0; b < n_; ++b) {
            for (std::size_t g = 0; g < G; ++g) {
                m_.gru(w_.gates.data() + b * 3 * D + g * 3 * Dg, w_.h.data() + b * D + g * Dg,
                       w_.h_new.data() + b * D + g * Dg, static_cast<int>(Dg));
            }
        }
    }

    // Encoder tokens into post_in[:, D : D + T].
    void encode(const Observation* obs) {
        const std::size_t D = hp_.deter, T = hp_.token_dim(), pin = D + T;
        if (hp_.obs_dim > 0) {
            const std::size_t od = hp_.obs_dim;
            for (int b = 0; b < n_; ++b) {
                float* dst = w_.x_sym.data() + b * od;
                if (!w_.valid[b]) {
                    std::fill_n(dst, od, 0.0f);
                    continue;
                }
                m_.symlog(obs[b].features, dst, static_cast<int>(od));
            }
            const float* x = w_.x_sym.data();
            std::size_t xs = od;
            for (std::size_t i = 0; i < m_.enc.size(); ++i) {
                const bool last = i + 1 == m_.enc.size();
                float* y = last ? w_.post_in.data() + D : (i % 2 ? w_.enc_b.data() : w_.enc_a.data());
                dense(m_.enc[i], x, xs, y, last ? pin : hp_.units);
                x = y;
                xs = last ? pin : hp_.units;
            }
        }
        if (hp_.has_image()) cnn(obs, w_.post_in.data() + D + (hp_.obs_dim > 0 ? hp_.units : 0), pin);
    }

    void cnn(const Observation* obs, float* out, std::size_t out_stride) {
        const std::size_t in_pixels = static_cast<std::size_t>(hp_.image_width) * hp_.image_height;
        const std::size_t in_size = in_pixels * hp_.image_channels;
        float* in = w_.fmap_a.data();
        float* nxt = w_.fmap_b.data();
        for (int b = 0; b < n_; ++b) {
            float* dst = in + b * m_.max_fmap;
            if (!w_.valid[b]) {
                std::fill_n(dst, in_size, 0.0f);
                continue;
            }
            for (std::size_t i = 0; i < in_size; ++i) dst[i] = obs[b].image.data[i] * (1.0f / 255.0f) - 0.5f;
        }
        for (const auto& c : m_.cnn) {
            const int ow = c.out_width(), oh = c.out_height(), ci = c.in_channels, kc = ci * 16;
            const std::size_t pixels = static_cast<std::size_t>(ow) * oh;
            for (int b = 0; b < n_; ++b) {
                const float* src = in + b * m_.max_fmap;
                float* cols = w_.im2col.data() + b * pixels * kc;
                for (int oy = 0; oy < oh; ++oy) {
                    for (int ox = 0; ox < ow; ++ox) {
                        float* col = cols + (static_cast<std::size_t>(oy) * ow + ox) * kc;
                        for (int ky = 0; ky < 4; ++ky) {
                            const int iy = 2 * oy - 1 + ky;
                            for (int kx = 0; kx < 4; ++kx) {
                                const int ix = 2 * ox - 1 + kx;
                                const bool inside = iy >= 0 && iy < c.in_height && ix >= 0 && ix < c.in_width;
                                // The pixel's address only inside the image: outside, it is before the buffer (UBSan).
                                const float* px =
                                    inside ? src + (static_cast<std::size_t>(iy) * c.in_width + ix) * ci : nullptr;
                                for (int ch = 0; ch < ci; ++ch) col[ch * 16 + ky * 4 + kx] = inside ? px[ch] : 0.0f;
                            }
                        }
                    }
                }
            }
            // Every agent's pixels form one batch; feature maps stay per agent, HWC.
            const std::size_t ks = c.matrix.ksteps();
            for (int b = 0; b < n_; ++b) {
                const int rows = static_cast<int>(pixels);
                std::uint32_t* wd = w_.words.data() + b * pixels * ks;
                float* sc = w_.xscale.data() + b * pixels * c.matrix.scale_stride();
                c.matrix.prepare(w_.im2col.data() + b * pixels * kc, kc, rows, wd, ks, sc);
                float* y = nxt + b * m_.max_fmap;
                c.matrix.multiply(wd, ks, sc, rows, y, c.out_channels);
                m_.norm_silu(y, c.out_channels, static_cast<int>(pixels), c.out_channels, c.norm_scale.data(),
                             detail::kNormEps);
            }
            std::swap(in, nxt);
        }
        const std::size_t flat = static_cast<std::size_t>(hp_.cnn_out_dim());
        for (int b = 0; b < n_; ++b) std::memcpy(out + b * out_stride, in + b * m_.max_fmap, flat * sizeof(float));
    }

    // q(z_t | h_t, o_t, e_t), then z_t sampled (or its mode) into z_new.
    void posterior() {
        const std::size_t D = hp_.deter, H = hp_.hidden, T = hp_.token_dim(), pin = D + T;
        const int S = hp_.stoch, C = hp_.classes, SC = S * C;
        for (int b = 0; b < n_; ++b) {
            std::memcpy(w_.post_in.data() + b * pin, w_.h_new.data() + b * D, D * sizeof(float));
        }
        prepare(m_.post0, w_.post_in.data(), pin);
        multiply(m_.post0, w_.post_h.data(), H, w_.cond_post.data(), H);  // + the ê columns' cached term
        dense(m_.post_out, w_.post_h.data(), H, w_.logits.data(), SC);
        for (int b = 0; b < n_; ++b) {
            std::int32_t* z = w_.z_new.data() + b * S;
            float* probs = w_.logits.data() + b * SC;
            m_.softmax_mix(probs, S, C, hp_.unimix);
            for (int s = 0; s < S; ++s) {
                const float* p = probs + s * C;
                int k = 0;
                if (o_.latent_mode)
                    k = argmax(p, C);
                else if (w_.valid[b])
                    k = sample(p, C, w_.rng[b].uniform());
                z[s] = s * C + k;  // the column of latent s's class
            }
        }
    }

    // Actor, stop and (optionally) value heads on (h_t, z_t, ê_t): products with h_t, the one-hot columns of z_t,
    // and the ê columns' cached terms.
    void heads(bool with_value) {
        const std::size_t D = hp_.deter, U = hp_.units;
        const std::int32_t* z = w_.z_new.data();
        prepare(m_.actor[0], w_.h_new.data(), D);
        multiply(m_.actor[0], w_.actor_a.data(), U, w_.cond_actor.data(), U, z);
        multiply(m_.stop[0], w_.stop_a.data(), U, w_.cond_stop.data(), U, z);
        if (with_value) multiply(m_.value[0], w_.value_a.data(), U, w_.cond_value.data(), U, z);
        auto mlp = [&](const std::vector<detail::DenseLayer>& layers, const detail::DenseLayer& out, float* a, float* b,
                       float* y, std::size_t ys) {
            for (std::size_t i = 1; i < layers.size(); ++i) {
                dense(layers[i], a, U, b, U);
                std::swap(a, b);
            }
            dense(out, a, U, y, ys);
        };
        mlp(m_.actor, m_.actor_out, w_.actor_a.data(), w_.actor_b.data(), w_.actor_out.data(),
            Controller::Workspace::padded(hp_.actor_out_dim()));
        mlp(m_.stop, m_.stop_out, w_.stop_a.data(), w_.stop_b.data(), w_.stop_out.data(), 1);
        if (with_value) {
            mlp(m_.value, m_.value_out, w_.value_a.data(), w_.value_b.data(), w_.value_out.data(),
                Controller::Workspace::padded(hp_.value_bins));
        }
    }

    // The action of agent b from its actor output.
    void act(int b, Action& a) {
        const int Ad = hp_.discrete_actions, Ac = hp_.continuous_actions;
        float* out = w_.actor_out.data() + b * Controller::Workspace::padded(hp_.actor_out_dim());
        if (Ad > 0) {
            if (o_.greedy) {
                a.discrete = argmax(out, Ad);
            } else {
                softmax(out, Ad, 1.0f / o_.temperature);
                a.discrete = sample(out, Ad, w_.rng[b].uniform());
            }
        }
        a.continuous_size = static_cast<std::uint32_t>(Ac);
        for (int i = 0; i < Ac; ++i) {
            const float mean = std::tanh(out[Ad + i]);
            const float std = 0.9f * sigmoid(out[Ad + Ac + i] + 2.0f) + 0.1f;
            float v = mean;
            if (!o_.greedy) v = mean + std * static_cast<float>(w_.rng[b].normal());
            a.continuous[i] = std::clamp(v, -1.0f, 1.0f);
        }
    }

    float value(int b) {
        const int n = hp_.value_bins;
        float* p = w_.value_out.data() + b * Controller::Workspace::padded(n);
        softmax(p, n, 1.0f);
        double e = 0.0;
        for (int i = 0; i < n; ++i) e += p[i] * (-20.0 + 40.0 * i / (n - 1));
        return static_cast<float>(std::copysign(std::expm1(std::fabs(e)), e));
    }

  private:
    const Model::Impl& m_;
    const HyperParams& hp_;
    Controller::Workspace& w_;
    const ControllerOptions& o_;
    int n_;
};

// `embedding_checked`: the setpoint's embedding has the bytes of one that an earlier step accepted.
StepStatus validate(const HyperParams& hp, const Observation& o, const Setpoint& sp, bool embedding_checked) {
    if (hp.obs_dim > 0) {
        if (o.features == nullptr || o.size != static_cast<std::size_t>(hp.obs_dim))
            return StepStatus::observation_size;
        if (!all_finite(o.features, o.size)) return StepStatus::observation_not_finite;
    }
    if (hp.has_image()) {
        if (o.image.data == nullptr) return StepStatus::image_missing;
        if (o.image.width != hp.image_width || o.image.height != hp.image_height ||
            o.image.channels != hp.image_channels) {
            return StepStatus::image_shape;
        }
    }
    if (sp.active) {
        if (sp.dim != static_cast<std::uint32_t>(hp.embed_dim)) return StepStatus::embedding_size;
        if (!embedding_checked && !all_finite(sp.embedding.data(), sp.dim)) return StepStatus::embedding_not_finite;
    }
    return StepStatus::ok;
}

}  // namespace

StepStatus Controller::step_batch(const Observation* observations, const Setpoint* setpoints, StepResult* results,
                                  std::size_t count) noexcept {
    Workspace& w = *ws_;
    if (count != w.n || observations == nullptr || setpoints == nullptr || results == nullptr) {
        return StepStatus::wrong_agent_count;
    }
    const Model::Impl& m = model_->impl();
    const HyperParams& hp = m.hp;
    const std::size_t E = hp.embed_dim, H = hp.hidden, U = hp.units, D = hp.deter, SC = hp.latent_dim();
    const detail::TermScratch scratch{w.words.data(), w.xscale.data(), w.term_ehat.data(), w.term_x3.data()};
    StepStatus first = StepStatus::ok;
    for (std::size_t b = 0; b < w.n; ++b) {
        results[b] = StepResult{};
        const Setpoint& sp = setpoints[b];
        float* key = Workspace::at(w.cond_key, b, E);
        // The same bytes as the embedding the agent's terms were computed from: checked then, and still cached.
        const bool same_embedding =
            sp.active && sp.dim == E && std::memcmp(sp.embedding.data(), key, E * sizeof(float)) == 0;
        const StepStatus s = validate(hp, observations[b], sp, same_embedding);
        results[b].status = s;
        w.valid[b] = s == StepStatus::ok;
        if (s != StepStatus::ok && first == StepStatus::ok) first = s;
        const Track& t = w.track[b];
        w.fresh[b] = w.valid[b] && sp.active && (!t.have || t.id != sp.instruction_id);
        w.in_force[b] = w.valid[b] && sp.active && (w.fresh[b] || !t.completed);
        if (!w.valid[b]) continue;
        // Instruction work happens when an instruction arrives, not per step: the instruction layers
        // run only when the agent's conditioning embedding changes; the null embedding's terms are the model's.
        if (w.in_force[b] && !same_embedding) {
            std::memcpy(key, sp.embedding.data(), E * sizeof(float));
            m.instruction_terms(key, scratch,
                                {Workspace::at(w.cond_hid, b, D), Workspace::at(w.cond_post, b, H),
                                 Workspace::at(w.cond_actor, b, U), Workspace::at(w.cond_stop, b, U),
                                 options_.compute_value ? Workspace::at(w.cond_value, b, U) : nullptr});
            w.cond_null[b] = 0;
            w.hid_stale[b] = 1;
        } else if (!w.in_force[b] && !w.cond_null[b]) {
            w.use_null_terms(m, b);
        }
    }

    Pass pass(m, w, options_);
    pass.core();
    pass.encode(observations);
    pass.posterior();
    pass.heads(options_.compute_value);

    const int Ad = hp.discrete_actions, A = hp.action_input_dim();
    for (std::size_t b = 0; b < w.n; ++b) {
        if (!w.valid[b]) continue;
        StepResult& r = results[b];
        const Setpoint& sp = setpoints[b];
        Track& t = w.track[b];
        if (w.fresh[b]) t = Track{sp.instruction_id, true, false};
        r.instruction_in_force = w.in_force[b];
        r.instruction_id = w.in_force[b] ? sp.instruction_id : 0;
        pass.act(static_cast<int>(b), r.action);
        // Clamped so that the probability stays strictly inside (0, 1) even when the logit saturates.
        r.p_stop = std::clamp(sigmoid(w.stop_out[b]), std::numeric_limits<float>::min(), 1.0f - 0x1p-24f);
        if (options_.compute_value) r.value = pass.value(static_cast<int>(b));
        if (w.in_force[b] && r.p_stop >= options_.stop_threshold) {
            t.completed = true;
            r.stopped = true;
        }
        if (options_.strict && !w.in_force[b]) {
            r.noop = true;
            r.p_stop = 0.0f;
            r.action = Action{};
            if (Ad > 0) r.action.discrete = options_.noop_action;
            r.action.continuous_size = static_cast<std::uint32_t>(hp.continuous_actions);
        }
        // Commit the new latent state.
        std::memcpy(w.h.data() + b * D, w.h_new.data() + b * D, D * sizeof(float));
        const std::size_t S = hp.stoch;
        std::copy_n(w.z_new.begin() + static_cast<std::ptrdiff_t>(b * S), S,
                    w.z_prev.begin() + static_cast<std::ptrdiff_t>(b * S));
        float* z = Workspace::at(w.z, b, SC);
        std::fill_n(z, SC, 0.0f);
        for (std::size_t s = 0; s < S; ++s) z[w.z_prev[b * S + s]] = 1.0f;
        if (w.hid_stale[b]) {
            // The next step's core reads this step's ê through its term.
            std::memcpy(Workspace::at(w.hid_prev, b, D), Workspace::at(w.cond_hid, b, D), D * sizeof(float));
            w.hid_stale[b] = 0;
        }
        float* a = w.a_prev.data() + b * A;
        std::fill_n(a, A, 0.0f);
        if (Ad > 0) a[r.action.discrete] = 1.0f;
        for (int i = 0; i < hp.continuous_actions; ++i) a[Ad + i] = r.action.continuous[i];
    }
    return first;
}

}  // namespace i2a::controller
