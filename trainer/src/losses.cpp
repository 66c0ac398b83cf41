// The training objective: world model, imagined actor-critic, behaviour cloning and the stop head (paper
// section 3.4 and appendix A; DreamerV3 where the paper defers to it).
#include <cmath>

#include "trainer_impl.hpp"

namespace i2a::trainer::detail {

namespace {

double item(const torch::Tensor& t) { return t.detach().item<double>(); }

// KL(p || q) summed over latents, for log-probabilities [.., S, C].
torch::Tensor kl(const torch::Tensor& logp, const torch::Tensor& logq) {
    return (logp.exp() * (logp - logq)).sum({-2, -1});
}

// Mean of `x` weighted by `w` (same shape).
torch::Tensor wmean(const torch::Tensor& x, const torch::Tensor& w) { return (x * w).sum() / w.sum().clamp_min(1.0); }

struct Policy {
    torch::Tensor logits;  // [.., A] (undefined without discrete actions)
    torch::Tensor mean;    // [.., K] tanh(mean)
    torch::Tensor std;     // [.., K]
};

Policy policy(const TorchModel& m, const torch::Tensor& f) {
    const auto& hp = m.hp();
    const torch::Tensor out = m.actor(f);
    Policy p;
    const std::int64_t A = hp.discrete_actions, K = hp.continuous_actions;
    if (A > 0) p.logits = out.narrow(-1, 0, A);
    if (K > 0) {
        p.mean = torch::tanh(out.narrow(-1, A, K));
        p.std = 0.9 * torch::sigmoid(out.narrow(-1, A + K, K) + 2.0) + 0.1;
    }
    return p;
}

// log pi(action) for an action in the core's layout (one-hot discrete, then continuous; `discrete` indices).
torch::Tensor log_prob(const Policy& p, const torch::Tensor& discrete, const torch::Tensor& continuous) {
    torch::Tensor lp;
    if (p.logits.defined()) lp = torch::log_softmax(p.logits, -1).gather(-1, discrete.unsqueeze(-1)).squeeze(-1);
    if (p.mean.defined()) {
        const torch::Tensor z = (continuous - p.mean) / p.std;
        const torch::Tensor c = (-0.5 * z.square() - torch::log(p.std) - 0.5 * std::log(2.0 * M_PI)).sum(-1);
        lp = lp.defined() ? lp + c : c;
    }
    return lp;
}

torch::Tensor entropy(const Policy& p) {
    torch::Tensor h;
    if (p.logits.defined()) {
        const torch::Tensor lp = torch::log_softmax(p.logits, -1);
        h = -(lp.exp() * lp).sum(-1);
    }
    if (p.mean.defined()) {
        const torch::Tensor c = (torch::log(p.std) + 0.5 * std::log(2.0 * M_PI * M_E)).sum(-1);
        h = h.defined() ? h + c : c;
    }
    return h;
}

// Samples an action from the policy: (core input [.., A + K], discrete indices, raw continuous sample).
struct Sampled {
    torch::Tensor input, discrete, continuous;
};

Sampled sample(const TorchModel& m, const Policy& p, std::int64_t rows) {
    const auto& hp = m.hp();
    Sampled s;
    std::vector<torch::Tensor> parts;
    if (p.logits.defined()) {
        s.discrete = torch::multinomial(torch::softmax(p.logits, -1), 1, false, m.generator()).squeeze(-1);
        parts.push_back(scatter_one_hot(s.discrete, hp.discrete_actions));
    } else {
        s.discrete = torch::zeros({rows}, torch::kLong);
    }
    if (p.mean.defined()) {
        s.continuous = p.mean + p.std * torch::randn(p.mean.sizes(), m.generator());
        parts.push_back(s.continuous.clamp(-1.0, 1.0));
    }
    s.input = parts.size() == 1 ? parts[0] : torch::cat(parts, -1);
    return s;
}

}  // namespace

double ReturnNorm::update(const torch::Tensor& returns, double decay) {
    const torch::Tensor flat = returns.detach().flatten();
    const double lo = torch::quantile(flat, 0.05).item<double>();
    const double hi = torch::quantile(flat, 0.95).item<double>();
    if (!initialised) {
        low = lo;
        high = hi;
        initialised = true;
    } else {
        low = decay * low + (1.0 - decay) * lo;
        high = decay * high + (1.0 - decay) * hi;
    }
    return std::max(1.0, high - low);
}

torch::Tensor objective(const TorchModel& m, const Batch& b, const TrainConfig& c, ReturnNorm& norm,
                        LossTerms& terms) {
    const auto& hp = m.hp();
    const std::int64_t T = b.mask.size(0), B = b.mask.size(1);
    const std::int64_t A = hp.discrete_actions, K = hp.continuous_actions;

    // Posterior pass over the windows (the controller's step, teacher-forced on the recorded actions).
    const torch::Tensor ehat_all = m.project(m.embedding_or_null(b.embedding, b.labelled));  // [T, B, H]
    RssmState prev = m.initial(B);
    std::vector<torch::Tensor> hs, zs, posts, priors;
    for (std::int64_t t = 0; t < T; ++t) {
        if (t > 0) {
            const torch::Tensor keep = (~b.first[t]).to(torch::kFloat32).unsqueeze(-1);
            prev = {prev.h * keep, prev.z * keep, b.action[t - 1] * keep, prev.ehat * keep};
        } else {
            prev = m.initial(B);
        }
        const torch::Tensor image = b.image.defined() ? b.image[t] : torch::Tensor();
        PostStep s = m.observe_step(prev, b.features[t], image, ehat_all[t], false);
        hs.push_back(s.state.h);
        zs.push_back(s.state.z);
        posts.push_back(s.post_logits);
        priors.push_back(s.prior_logits);
        prev = s.state;
    }
    const torch::Tensor h = torch::stack(hs), z = torch::stack(zs);  // [T, B, *]
    const torch::Tensor post = torch::stack(posts), pri = torch::stack(priors);
    const torch::Tensor hz = torch::cat({h, z}, -1);
    const torch::Tensor mask = b.mask;

    // World model: reconstruction, reward, continuation, KL balancing with free nats.
    torch::Tensor total = torch::zeros({});
    if (hp.obs_dim > 0) {
        const torch::Tensor recon = (m.decode_features(hz) - symlog(b.features)).square().sum(-1);
        const torch::Tensor l = wmean(recon, mask);
        terms["recon"] = item(l);
        total = total + l;
    }
    if (hp.has_image()) {
        const torch::Tensor target = b.image.to(torch::kFloat32) / 255.0 - 0.5;
        const torch::Tensor pred = m.decode_image(hz.flatten(0, 1)).view(target.sizes());
        const torch::Tensor l = wmean((pred - target).square().sum({-3, -2, -1}), mask);
        terms["image"] = item(l);
        total = total + l;
    }
    const torch::Tensor rew_logits = m.reward_logits(hz);
    const torch::Tensor rew_loss =
        wmean(-(twohot(symlog(b.reward), kRewardBins) * torch::log_softmax(rew_logits, -1)).sum(-1), mask);
    const torch::Tensor con_loss = wmean(
        torch::binary_cross_entropy_with_logits(m.cont_logit(hz), 1.0 - b.terminal, {}, {}, at::Reduction::None),
        mask);
    const torch::Tensor dyn = kl(post.detach(), pri), rep = kl(post, pri.detach());  // [T, B]
    const torch::Tensor kl_loss =
        c.kl_scale * (c.kl_dyn * wmean(dyn.clamp_min(c.free_nats), mask) + c.kl_rep * wmean(rep.clamp_min(c.free_nats), mask));
    terms["reward"] = item(rew_loss);
    terms["cont"] = item(con_loss);
    terms["dyn"] = item(wmean(dyn, mask));
    terms["rep"] = item(wmean(rep, mask));
    terms["kl"] = item(kl_loss);
    total = total + c.reward_scale * rew_loss + c.cont_scale * con_loss + kl_loss;

    // Behaviour cloning on the annotated steps and the stop head on every step; gradients reach the world model
    // and the language projection through (h, z, ê).
    const torch::Tensor f = torch::cat({h, z, ehat_all}, -1);
    const Policy pol = policy(m, f);
    const torch::Tensor cont_actions = K > 0 ? b.action.narrow(-1, A, K) : torch::Tensor();
    // The action taken on a segment's last step comes after its instruction was complete (step t shows the result
    // of a_{t-1}), so by default it is not cloned.
    const torch::Tensor bc_w =
        b.labelled.to(torch::kFloat32) * mask * (c.bc_last_step ? torch::ones_like(b.complete) : 1.0 - b.complete);
    const torch::Tensor bc = wmean(-log_prob(pol, b.discrete, cont_actions), bc_w);
    const torch::Tensor stop = wmean(
        torch::binary_cross_entropy_with_logits(m.stop_logit(f), b.complete, {}, {}, at::Reduction::None), mask);
    terms["bc"] = item(bc);
    terms["stop"] = item(stop);
    total = total + c.bc_scale * bc + c.stop_scale * stop;

    // Imagination from every posterior state, conditioned on that step's instruction (or the null embedding):
    // the dynamics run without gradients (REINFORCE for the actor), the heads then see the detached states.
    // A random subset of the states when imagine_starts asks for fewer than all (the cost is linear in them).
    const std::int64_t all = T * B, Hn = static_cast<std::int64_t>(c.horizon);
    torch::Tensor pick;
    if (c.imagine_starts > 0 && static_cast<std::int64_t>(c.imagine_starts) < all) {
        pick = torch::randperm(all, m.generator(), torch::kLong).narrow(0, 0, static_cast<std::int64_t>(c.imagine_starts));
    }
    auto starts = [&pick, all](const torch::Tensor& x) {
        const torch::Tensor flat = x.detach().reshape({all, -1});
        return pick.defined() ? flat.index_select(0, pick) : flat;
    };
    const std::int64_t N = pick.defined() ? pick.size(0) : all;
    const torch::Tensor start_mask = starts(mask).reshape({N});
    const torch::Tensor start_terminal = starts(b.terminal).reshape({N});
    std::vector<torch::Tensor> feats, acts_d, acts_c;
    torch::Tensor rewards, conts, values;
    {
        torch::NoGradGuard ng;
        RssmState s{starts(h), starts(z), torch::Tensor(), starts(ehat_all)};
        std::vector<torch::Tensor> hzs;
        for (std::int64_t k = 0; k <= Hn; ++k) {
            const torch::Tensor fk = torch::cat({s.h, s.z, s.ehat}, -1);
            feats.push_back(fk);
            hzs.push_back(torch::cat({s.h, s.z}, -1));
            if (k == Hn) break;
            const Sampled a = sample(m, policy(m, fk), N);
            acts_d.push_back(a.discrete);
            if (K > 0) acts_c.push_back(a.continuous);
            RssmState in{s.h, s.z, a.input, s.ehat};
            const torch::Tensor hn = m.core(in);
            s = {hn, m.sample_latent(m.prior(hn), false), a.input, s.ehat};
        }
        const torch::Tensor hz_im = torch::stack(hzs);  // [H+1, N, D+SC]
        rewards = twohot_mean(m.reward_logits(hz_im));
        conts = torch::sigmoid(m.cont_logit(hz_im));
        values = twohot_mean(m.value_logits(torch::stack(feats)));
        // The first state is real: its continuation is the recorded one.
        conts[0] = 1.0 - start_terminal;
    }
    torch::Tensor returns, weights;
    {
        torch::NoGradGuard ng;
        std::vector<torch::Tensor> R(static_cast<std::size_t>(Hn));
        torch::Tensor next = values[Hn];
        for (std::int64_t k = Hn - 1; k >= 0; --k) {
            const torch::Tensor disc = c.gamma * conts[k + 1];
            next = rewards[k + 1] + disc * ((1.0 - c.lambda) * values[k + 1] + c.lambda * next);
            R[static_cast<std::size_t>(k)] = next;
        }
        returns = torch::stack(R);  // [H, N]
        // 1 at k = 0; padded steps start no rollout.
        weights = torch::cumprod(c.gamma * conts.narrow(0, 0, Hn), 0) / c.gamma * start_mask.reshape({1, N});
    }
    const torch::Tensor fim = torch::stack(feats).narrow(0, 0, Hn);  // [H, N, F], detached
    const Policy ipol = policy(m, fim);
    const torch::Tensor lp = log_prob(ipol, torch::stack(acts_d), K > 0 ? torch::stack(acts_c) : torch::Tensor());
    const double scale = norm.update(returns, c.return_decay);
    const torch::Tensor adv = (returns - values.narrow(0, 0, Hn)) / scale;
    const torch::Tensor ent = entropy(ipol);
    const torch::Tensor actor = -(weights * (lp * adv + c.entropy * ent)).mean();
    const torch::Tensor vlog = torch::log_softmax(m.value_logits(fim), -1);
    // Normalised by the weights: early on the continuation head is near 0.5 and the raw weighted mean would
    // track it, not the value fit.
    const torch::Tensor value = wmean(-(twohot(symlog(returns), hp.value_bins) * vlog).sum(-1), weights);
    terms["actor"] = item(actor);
    terms["value"] = item(value);
    terms["return"] = item(returns.mean());
    terms["entropy"] = item(ent.mean());
    total = total + c.actor_scale * actor + c.value_scale * value;
    terms["total"] = item(total);
    return total;
}

}  // namespace i2a::trainer::detail
