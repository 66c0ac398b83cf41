// The packed model and the layer operations the step is made of.
#pragma once

#include <string>
#include <vector>

#include "i2a/controller/controller.hpp"
#include "kernels.hpp"

namespace i2a::controller::detail {

/// RMSNorm epsilon (DreamerV3's Norm).
constexpr float kNormEps = 1e-4f;

/// The Eigen element-wise ops of the step (controller.cpp), used by the portable path.
void norm_silu_eigen(float* y, std::size_t ys, int rows, int n, const float* scale, float eps);
void gru_eigen(const float* gates, const float* h, float* out, int n);
void softmax_mix_eigen(float* x, int groups, int classes, float unimix);
void symlog_eigen(const float* in, float* out, int n);

/// The element-wise ops of one path.
struct ElementwiseOps {
    NormSiluFn norm_silu;
    GruFn gru;
    SoftmaxMixFn softmax_mix;
    SymlogFn symlog;
};
/// The element-wise ops of a resolved path (AVX2, AVX-512 or Eigen).
ElementwiseOps elementwise_for(SimdPath path) noexcept;
/// Model::kernel_name() of a resolved path and precision, e.g. "avx2-int8-maddubs".
const char* kernel_name(SimdPath path, Precision precision) noexcept;

/// A dense layer y = W x + b, optionally followed by RMSNorm (learned scale) and SiLU.
///
/// When the input ends with the one-hot latents z (stoch x classes, one 1 per latent), those columns are kept
/// as `onehot` and the product adds the chosen columns instead of multiplying by zeros. A layer whose whole
/// input is z has an empty `matrix` and its bias in `bias`.
struct DenseLayer {
    PackedMatrix matrix;
    OneHotColumns onehot;
    AlignedVector<float> norm_scale;  ///< empty: no norm and no activation
    AlignedVector<float> bias;        ///< only when `matrix` is empty
    bool norm() const noexcept { return !norm_scale.empty(); }
    int rows() const noexcept { return matrix.rows() > 0 ? matrix.rows() : onehot.rows(); }
};

/// A block-diagonal layer: block g maps its own input slice to its own output slice; RMSNorm (when present)
/// runs over the whole output, as in DreamerV3's block GRU.
///
/// When every block's input ends with the same shared vector (the core's [h_g | x] with x common to all
/// blocks), the columns that read it are packed as one dense matrix `shared` [out, shared_in] with the bias,
/// and `blocks` keep only the columns of the blocks' own slices: x is then converted once, not once per block.
struct BlockLayer {
    std::vector<PackedMatrix> blocks;
    PackedMatrix shared;  ///< rows() == 0 when the blocks read nothing in common
    AlignedVector<float> norm_scale;
    int in_per_block = 0;  ///< own-slice inputs of each block
    int out_per_block = 0;
};

/// A 4x4 stride-2 convolution with padding 1, as a matrix [out, in*16] over im2col columns (ci, ky, kx).
struct ConvLayer {
    PackedMatrix matrix;
    AlignedVector<float> norm_scale;
    int in_channels = 0;
    int out_channels = 0;
    int in_width = 0;
    int in_height = 0;
    int out_width() const noexcept { return in_width / 2; }
    int out_height() const noexcept { return in_height / 2; }
};

}  // namespace i2a::controller::detail

namespace i2a::controller::detail {

/// The parts of the model that read only the conditioning embedding e (paper eq. 1: ê = W_lang e + b, and
/// N(dynin3(ê)), the core's fourth input branch). Everything they produce is constant while an agent's
/// embedding is, so a Controller runs them when the embedding changes, not at every step, and the step reads
/// none of these weights.
struct InstructionLayers {
    DenseLayer lang_proj;  ///< e -> ê
    DenseLayer dynin3;     ///< ê -> N(dynin3(ê))
    PackedMatrix hid;      ///< rssm.dynhid columns of the dynin3 branch [D x H], with the dynhid bias
    PackedMatrix post;     ///< rssm.post.0 columns of ê [H x H], with its bias
    PackedMatrix actor;    ///< actor.0 columns of ê [U x H], with its bias
    PackedMatrix stop;     ///< stop.0 columns of ê, with its bias
    PackedMatrix value;    ///< value.0 columns of ê, with its bias
};

/// What one conditioning embedding adds to a step: each layer's ê (or N(dynin3(ê))) columns times that input,
/// plus the layer's bias. Views of caller memory; `value` may be null (no value head).
struct InstructionTerms {
    float* hid;    ///< [D], added to rssm.dynhid at the step after the one ê conditions (the core reads ê_{t-1})
    float* post;   ///< [H], added to rssm.post.0
    float* actor;  ///< [U], added to actor.0
    float* stop;   ///< [U], added to stop.0
    float* value;  ///< [U], added to value.0
};

/// Scratch memory for computing one agent's terms: activation words and scales for the widest instruction
/// layer, and two vectors of `hidden` floats.
struct TermScratch {
    std::uint32_t* words;
    float* xscale;
    float* ehat;
    float* x3;
};

}  // namespace i2a::controller::detail

namespace i2a::controller {

struct Model::Impl {
    HyperParams hp;
    ModelOptions options;
    SimdPath path = SimdPath::portable;  ///< resolved: the path of every matrix and element-wise op
    const char* kernel_name = "";
    detail::NormSiluFn norm_silu = nullptr;  ///< element-wise ops of `path`
    detail::GruFn gru = nullptr;
    detail::SoftmaxMixFn softmax_mix = nullptr;
    detail::SymlogFn symlog = nullptr;
    detail::AlignedVector<float> null_embedding;
    std::vector<detail::DenseLayer> enc;
    std::vector<detail::ConvLayer> cnn;
    detail::DenseLayer dynin[3];  ///< from h, z (one-hot columns only) and the previous action (the fourth
                                  ///< branch is in `instr`)
    detail::BlockLayer dynhid;    ///< own slices of h and the first three branches; bias in instr.hid
    detail::BlockLayer dyngru;
    detail::DenseLayer post0;  ///< columns of [h | tokens]; the ê columns and the bias are in instr.post
    detail::DenseLayer post_out;
    std::vector<detail::DenseLayer> actor;  ///< actor[0]: columns of h, z as one-hot columns; ê in instr.actor
    std::vector<detail::DenseLayer> stop;   ///< likewise
    std::vector<detail::DenseLayer> value;  ///< likewise
    detail::InstructionLayers instr;
    /// The terms of the null embedding (shared by every agent without an instruction in force).
    detail::AlignedVector<float> null_hid, null_post, null_actor, null_stop, null_value;
    /// instr.hid's term for ê = 0, the previous projected embedding after a reset.
    detail::AlignedVector<float> reset_hid;
    detail::DenseLayer actor_out;
    detail::DenseLayer stop_out;
    detail::DenseLayer value_out;
    int max_ksteps = 0;               ///< largest ksteps of any dense or block matrix
    int max_scale_stride = 1;         ///< largest activation scales per item of any dense or block matrix
    std::size_t max_conv_scales = 0;  ///< largest activation scales of one agent's conv layer
    std::size_t max_conv_words = 0;   ///< largest im2col activation words of one agent's conv layer
    std::size_t max_conv_cols = 0;    ///< largest im2col floats of one agent's conv layer
    std::size_t max_fmap = 0;         ///< largest feature map floats of one agent

    /// Writes the terms of the conditioning embedding `e` [embed_dim] for one agent. Allocation-free; the
    /// result does not depend on anything but `e` (so a cached copy is exact).
    void instruction_terms(const float* e, const detail::TermScratch& s, const detail::InstructionTerms& out) const;
    /// instr.hid's term for a projected embedding `ehat` [hidden] into hid [deter].
    void hid_term(const float* ehat, const detail::TermScratch& s, float* hid) const;
};

}  // namespace i2a::controller
