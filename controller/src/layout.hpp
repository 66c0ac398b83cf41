// The layers of the model, in one list that both the tensor contract (weights.cpp) and the packed model
// (model.cpp) are built from, so the two cannot disagree on names or shapes.
#pragma once

#include <string>
#include <vector>

#include "i2a/controller/hparams.hpp"

namespace i2a::controller::detail {

enum class LayerKind {
    dense,  ///< <name>.weight [out, in], <name>.bias [out]
    block,  ///< <name>.weight [groups, out/groups, in/groups], <name>.bias [out]: block-diagonal
    conv,   ///< <name>.weight [out, in, 4, 4], <name>.bias [out]: stride 2, padding 1
};

struct LayerSpec {
    std::string name;
    LayerKind kind = LayerKind::dense;
    int in = 0;         ///< input features (conv: input channels; block: total over groups)
    int out = 0;        ///< output features (conv: output channels)
    int groups = 1;     ///< blocks of a block-diagonal layer
    bool norm = false;  ///< followed by RMSNorm (<name>.norm.scale [out]) and SiLU
    bool step = true;   ///< read by a control step (the value head is optional)
};

/// The layers, in forward order. `hp` must be valid.
inline std::vector<LayerSpec> model_layers(const HyperParams& hp) {
    std::vector<LayerSpec> l;
    const int D = hp.deter, H = hp.hidden, U = hp.units, G = hp.blocks;
    l.push_back({"lang.proj", LayerKind::dense, hp.embed_dim, H, 1, false, true});
    for (int i = 0; hp.obs_dim > 0 && i < hp.enc_layers; ++i) {
        l.push_back({"enc.mlp." + std::to_string(i), LayerKind::dense, i == 0 ? hp.obs_dim : U, U, 1, true, true});
    }
    for (int i = 0; hp.has_image() && i < 4; ++i) {
        const int cin = i == 0 ? hp.image_channels : hp.cnn_depth << (i - 1);
        l.push_back({"enc.cnn." + std::to_string(i), LayerKind::conv, cin, hp.cnn_depth << i, 1, true, true});
    }
    l.push_back({"rssm.dynin0", LayerKind::dense, D, H, 1, true, true});
    l.push_back({"rssm.dynin1", LayerKind::dense, hp.latent_dim(), H, 1, true, true});
    l.push_back({"rssm.dynin2", LayerKind::dense, hp.action_input_dim(), H, 1, true, true});
    l.push_back({"rssm.dynin3", LayerKind::dense, H, H, 1, true, true});
    l.push_back({"rssm.dynhid", LayerKind::block, D + G * 4 * H, D, G, true, true});
    l.push_back({"rssm.dyngru", LayerKind::block, D, 3 * D, G, false, true});
    l.push_back({"rssm.post.0", LayerKind::dense, D + hp.token_dim() + H, H, 1, true, true});
    l.push_back({"rssm.post.out", LayerKind::dense, H, hp.latent_dim(), 1, false, true});
    const int F = hp.feature_dim();
    for (int i = 0; i < hp.actor_layers; ++i)
        l.push_back({"actor." + std::to_string(i), LayerKind::dense, i ? U : F, U, 1, true, true});
    l.push_back({"actor.out", LayerKind::dense, U, hp.actor_out_dim(), 1, false, true});
    for (int i = 0; i < hp.stop_layers; ++i)
        l.push_back({"stop." + std::to_string(i), LayerKind::dense, i ? U : F, U, 1, true, true});
    l.push_back({"stop.out", LayerKind::dense, U, 1, 1, false, true});
    for (int i = 0; i < hp.value_layers; ++i)
        l.push_back({"value." + std::to_string(i), LayerKind::dense, i ? U : F, U, 1, true, false});
    l.push_back({"value.out", LayerKind::dense, U, hp.value_bins, 1, false, false});
    return l;
}

/// The learned null embedding e_null [embed_dim], used when no instruction is in force.
inline const char* null_embedding_name() { return "lang.null"; }

/// Prefixes of trainer-only tensors (prior, decoders, reward/continuation/instruction heads) that a
/// checkpoint may carry and inference ignores.
inline std::vector<std::string> ignored_prefixes() { return {"rssm.prior.", "dec.", "rew.", "con.", "instr."}; }

}  // namespace i2a::controller::detail
