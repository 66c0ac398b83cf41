// The packed model and the layer operations the step is made of.
#pragma once

#include <string>
#include <vector>

#include "i2a/controller/controller.hpp"
#include "kernels.hpp"

namespace i2a::controller::detail {

/// RMSNorm epsilon (DreamerV3's Norm).
constexpr float kNormEps = 1e-4f;

/// The Eigen element-wise ops of the step (controller.cpp), used without AVX-512.
void norm_silu_eigen(float* y, int n, const float* scale, float eps);
void gru_eigen(const float* gates, const float* h, float* out, int n);
void softmax_mix_eigen(float* x, int groups, int classes, float unimix);

/// A dense layer y = W x + b, optionally followed by RMSNorm (learned scale) and SiLU.
struct DenseLayer {
    PackedMatrix matrix;
    AlignedVector<float> norm_scale;  ///< empty: no norm and no activation
    bool norm() const noexcept { return !norm_scale.empty(); }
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

namespace i2a::controller {

struct Model::Impl {
    HyperParams hp;
    ModelOptions options;
    std::string kernel_name;
    detail::NormSiluFn norm_silu = nullptr;  ///< element-wise ops: AVX-512 when the matrices use it, else Eigen
    detail::GruFn gru = nullptr;
    detail::SoftmaxMixFn softmax_mix = nullptr;
    detail::AlignedVector<float> null_embedding;
    detail::DenseLayer lang_proj;
    std::vector<detail::DenseLayer> enc;
    std::vector<detail::ConvLayer> cnn;
    detail::DenseLayer dynin[4];  ///< from h, z, previous action, previous projected embedding
    detail::BlockLayer dynhid;
    detail::BlockLayer dyngru;
    detail::DenseLayer post0;
    detail::DenseLayer post_out;
    std::vector<detail::DenseLayer> actor;
    std::vector<detail::DenseLayer> stop;
    std::vector<detail::DenseLayer> value;
    detail::DenseLayer actor_out;
    detail::DenseLayer stop_out;
    detail::DenseLayer value_out;
    int max_ksteps = 0;               ///< largest ksteps of any dense or block matrix
    int max_scale_stride = 1;         ///< largest activation scales per item of any dense or block matrix
    std::size_t max_conv_scales = 0;  ///< largest activation scales of one agent's conv layer
    std::size_t max_conv_words = 0;   ///< largest im2col activation words of one agent's conv layer
    std::size_t max_conv_cols = 0;    ///< largest im2col floats of one agent's conv layer
    std::size_t max_fmap = 0;         ///< largest feature map floats of one agent
};

}  // namespace i2a::controller
