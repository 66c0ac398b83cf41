// A plain-loop implementation of the controller's equations (controller/README.md), straight from the
// named tensors, in double precision. It shares no code with the library's forward pass.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "i2a/controller/hparams.hpp"
#include "i2a/controller/weights.hpp"

namespace i2a::controller::test {

class ReferenceModel {
  public:
    using Vec = std::vector<double>;

    ReferenceModel(const HyperParams& hp, const Weights& w) : hp_(hp), w_(w) { reset(); }

    void reset() {
        h_.assign(hp_.deter, 0.0);
        z_.assign(hp_.latent_dim(), 0.0);
        a_.assign(hp_.action_input_dim(), 0.0);
        e_.assign(hp_.hidden, 0.0);
    }

    struct Out {
        Vec h;
        Vec post_probs;
        Vec actor;  // raw actor outputs
        double p_stop = 0.0;
        double value = 0.0;
        int action = -1;
    };

    // One greedy step: z = mode of the posterior, discrete action = argmax, continuous = tanh(mean).
    // `embedding` is the instruction embedding (null: the learned null embedding).
    Out step(const std::vector<float>& obs, const std::vector<std::uint8_t>* image, const float* embedding) {
        const int D = hp_.deter, H = hp_.hidden, G = hp_.blocks, Dg = D / G, S = hp_.stoch, C = hp_.classes;
        Vec e(hp_.embed_dim);
        const auto& null = w_.at("lang.null").data;
        for (int i = 0; i < hp_.embed_dim; ++i) e[i] = embedding ? embedding[i] : null[i];
        const Vec ehat = linear("lang.proj", e);

        // Core.
        Vec x;
        const Vec* inputs[] = {&h_, &z_, &a_, &e_};
        for (int i = 0; i < 4; ++i) {
            const std::string n = "rssm.dynin" + std::to_string(i);
            const Vec part = norm_silu(n, linear(n, *inputs[i]));
            x.insert(x.end(), part.begin(), part.end());
        }
        const auto& hid_w = w_.at("rssm.dynhid.weight").data;
        const auto& hid_b = w_.at("rssm.dynhid.bias").data;
        const int in_g = Dg + 4 * H;
        Vec u(D);
        for (int g = 0; g < G; ++g) {
            Vec xin(h_.begin() + g * Dg, h_.begin() + (g + 1) * Dg);
            xin.insert(xin.end(), x.begin(), x.end());
            for (int o = 0; o < Dg; ++o) {
                double acc = hid_b[g * Dg + o];
                for (int i = 0; i < in_g; ++i) acc += hid_w[(static_cast<std::size_t>(g) * Dg + o) * in_g + i] * xin[i];
                u[g * Dg + o] = acc;
            }
        }
        u = norm_silu("rssm.dynhid", u);
        const auto& gru_w = w_.at("rssm.dyngru.weight").data;
        const auto& gru_b = w_.at("rssm.dyngru.bias").data;
        Vec h(D);
        for (int g = 0; g < G; ++g) {
            Vec gates(3 * Dg);
            for (int o = 0; o < 3 * Dg; ++o) {
                double acc = gru_b[g * 3 * Dg + o];
                for (int i = 0; i < Dg; ++i)
                    acc += gru_w[(static_cast<std::size_t>(g) * 3 * Dg + o) * Dg + i] * u[g * Dg + i];
                gates[o] = acc;
            }
            for (int j = 0; j < Dg; ++j) {
                const double reset = sig(gates[j]);
                const double cand = std::tanh(reset * gates[Dg + j]);
                const double update = sig(gates[2 * Dg + j] - 1.0);
                h[g * Dg + j] = update * cand + (1.0 - update) * h_[g * Dg + j];
            }
        }

        // Encoder.
        Vec tokens;
        if (hp_.obs_dim > 0) {
            Vec v(obs.size());
            for (std::size_t i = 0; i < obs.size(); ++i) v[i] = std::copysign(std::log1p(std::fabs(obs[i])), obs[i]);
            for (int l = 0; l < hp_.enc_layers; ++l) {
                const std::string n = "enc.mlp." + std::to_string(l);
                v = norm_silu(n, linear(n, v));
            }
            tokens = v;
        }
        if (hp_.has_image()) {
            int W = hp_.image_width, Hh = hp_.image_height, Cc = hp_.image_channels;
            Vec fm(image->size());
            for (std::size_t i = 0; i < fm.size(); ++i) fm[i] = (*image)[i] / 255.0 - 0.5;
            for (int l = 0; l < 4; ++l) {
                const std::string n = "enc.cnn." + std::to_string(l);
                const auto& cw = w_.at(n + ".weight");
                const auto& cb = w_.at(n + ".bias").data;
                const int co = static_cast<int>(cw.shape[0]);
                const int ow = W / 2, oh = Hh / 2;
                Vec out(static_cast<std::size_t>(ow) * oh * co);
                for (int oy = 0; oy < oh; ++oy)
                    for (int ox = 0; ox < ow; ++ox) {
                        Vec px(co);
                        for (int o = 0; o < co; ++o) {
                            double acc = cb[o];
                            for (int ci = 0; ci < Cc; ++ci)
                                for (int ky = 0; ky < 4; ++ky)
                                    for (int kx = 0; kx < 4; ++kx) {
                                        const int iy = 2 * oy - 1 + ky, ix = 2 * ox - 1 + kx;
                                        if (iy < 0 || iy >= Hh || ix < 0 || ix >= W) continue;
                                        acc += cw.data[((static_cast<std::size_t>(o) * Cc + ci) * 4 + ky) * 4 + kx] *
                                               fm[(static_cast<std::size_t>(iy) * W + ix) * Cc + ci];
                                    }
                            px[o] = acc;
                        }
                        px = norm_silu(n, px);
                        std::copy(px.begin(), px.end(), out.begin() + (static_cast<std::size_t>(oy) * ow + ox) * co);
                    }
                fm = out;
                W = ow;
                Hh = oh;
                Cc = co;
            }
            tokens.insert(tokens.end(), fm.begin(), fm.end());
        }

        // Posterior and its mode.
        Vec pin = h;
        pin.insert(pin.end(), tokens.begin(), tokens.end());
        pin.insert(pin.end(), ehat.begin(), ehat.end());
        const Vec logits = linear("rssm.post.out", norm_silu("rssm.post.0", linear("rssm.post.0", pin)));
        Out out;
        Vec z(static_cast<std::size_t>(S) * C, 0.0);
        out.post_probs.resize(z.size());
        for (int s = 0; s < S; ++s) {
            double m = -1e300, sum = 0.0;
            for (int c = 0; c < C; ++c) m = std::max(m, logits[s * C + c]);
            for (int c = 0; c < C; ++c) sum += std::exp(logits[s * C + c] - m);
            int best = 0;
            for (int c = 0; c < C; ++c) {
                const double p = (1.0 - hp_.unimix) * std::exp(logits[s * C + c] - m) / sum + hp_.unimix / C;
                out.post_probs[s * C + c] = p;
                if (p > out.post_probs[s * C + best]) best = c;
            }
            z[s * C + best] = 1.0;
        }

        // Heads on (h, z, ê).
        Vec feat = h;
        feat.insert(feat.end(), z.begin(), z.end());
        feat.insert(feat.end(), ehat.begin(), ehat.end());
        out.actor = head("actor", hp_.actor_layers, feat);
        out.p_stop = sig(head("stop", hp_.stop_layers, feat)[0]);
        const Vec vl = head("value", hp_.value_layers, feat);
        {
            double m = -1e300, sum = 0.0, ev = 0.0;
            for (double v : vl) m = std::max(m, v);
            for (double v : vl) sum += std::exp(v - m);
            for (std::size_t i = 0; i < vl.size(); ++i)
                ev += std::exp(vl[i] - m) / sum * (-20.0 + 40.0 * i / (vl.size() - 1));
            out.value = std::copysign(std::expm1(std::fabs(ev)), ev);
        }
        const int Ad = hp_.discrete_actions, Ac = hp_.continuous_actions;
        a_.assign(hp_.action_input_dim(), 0.0);
        if (Ad > 0) {
            out.action =
                static_cast<int>(std::max_element(out.actor.begin(), out.actor.begin() + Ad) - out.actor.begin());
            a_[out.action] = 1.0;
        }
        for (int i = 0; i < Ac; ++i) a_[Ad + i] = std::tanh(out.actor[Ad + i]);
        h_ = h;
        z_ = z;
        e_ = ehat;
        out.h = h;
        return out;
    }

  private:
    static double sig(double x) { return 1.0 / (1.0 + std::exp(-x)); }

    Vec linear(const std::string& n, const Vec& x) const {
        const auto& w = w_.at(n + ".weight");
        const auto& b = w_.at(n + ".bias").data;
        const std::size_t out = w.shape[0], in = w.shape[1];
        Vec y(out);
        for (std::size_t o = 0; o < out; ++o) {
            double acc = b[o];
            for (std::size_t i = 0; i < in; ++i) acc += static_cast<double>(w.data[o * in + i]) * x[i];
            y[o] = acc;
        }
        return y;
    }

    Vec norm_silu(const std::string& n, Vec x) const {
        const auto& s = w_.at(n + ".norm.scale").data;
        double ms = 0.0;
        for (double v : x) ms += v * v;
        ms /= static_cast<double>(x.size());
        const double inv = 1.0 / std::sqrt(ms + 1e-4);
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double v = x[i] * inv * s[i];
            x[i] = v / (1.0 + std::exp(-v));
        }
        return x;
    }

    Vec head(const std::string& name, int layers, const Vec& feat) const {
        Vec v = feat;
        for (int l = 0; l < layers; ++l) {
            const std::string n = name + "." + std::to_string(l);
            v = norm_silu(n, linear(n, v));
        }
        return linear(name + ".out", v);
    }

    HyperParams hp_;
    const Weights& w_;
    Vec h_, z_, a_, e_;
};

/// ||a - b|| / ||b||.
template <class A, class B>
double normalised_error(const A& a, const B& b, std::size_t n) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = static_cast<double>(a[i]) - static_cast<double>(b[i]);
        num += d * d;
        den += static_cast<double>(b[i]) * b[i];
    }
    return std::sqrt(num / std::max(den, 1e-300));
}

}  // namespace i2a::controller::test
