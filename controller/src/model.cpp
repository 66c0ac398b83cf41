// Packs validated weights into the layers of Model::Impl, and accounts for what a step reads.
#include <algorithm>
#include <map>

#include "i2a/controller/controller.hpp"
#include "i2a/core/error.hpp"
#include "layout.hpp"
#include "model_impl.hpp"

namespace i2a::controller {

using detail::AlignedVector;
using detail::BlockLayer;
using detail::ConvLayer;
using detail::DenseLayer;
using detail::PackedMatrix;

const char* to_string(Precision precision) noexcept {
    switch (precision) {
        case Precision::fp32:
            return "fp32";
        case Precision::bf16:
            return "bf16";
        case Precision::int8:
            return "int8";
    }
    return "?";
}

Precision parse_precision(std::string_view text) {
    if (text == "fp32") return Precision::fp32;
    if (text == "bf16") return Precision::bf16;
    if (text == "int8") return Precision::int8;
    throw ConfigError("", 0, "precision", "unknown precision '" + std::string(text) + "' (known: fp32, bf16, int8)");
}

namespace {

AlignedVector<float> copy_of(const Tensor& t) { return AlignedVector<float>(t.data.begin(), t.data.end()); }

struct Packer {
    const Weights& w;
    ModelOptions options;
    int max_ksteps = 0;
    int max_scale_stride = 1;

    void track(const PackedMatrix& m) {
        max_ksteps = std::max(max_ksteps, m.ksteps());
        max_scale_stride = std::max(max_scale_stride, m.scale_stride());
    }

    AlignedVector<float> norm_of(const detail::LayerSpec& l) {
        return l.norm ? copy_of(w.at(l.name + ".norm.scale")) : AlignedVector<float>{};
    }

    DenseLayer dense(const detail::LayerSpec& l) {
        const Tensor& weight = w.at(l.name + ".weight");
        DenseLayer d{PackedMatrix(weight.data.data(), l.out, l.in, static_cast<std::size_t>(l.in),
                                  w.at(l.name + ".bias").data.data(), options.precision, options.allow_simd),
                     norm_of(l)};
        track(d.matrix);
        return d;
    }

    // `shared_in`: trailing input columns common to all blocks (packed once as a dense matrix).
    BlockLayer block(const detail::LayerSpec& l, int shared_in) {
        BlockLayer b;
        const int in_g = l.in / l.groups;  // columns of one block in the tensor: own slice, then shared
        b.in_per_block = in_g - shared_in;
        b.out_per_block = l.out / l.groups;
        const Tensor& weight = w.at(l.name + ".weight");
        const Tensor& bias = w.at(l.name + ".bias");
        const auto stride = static_cast<std::size_t>(in_g);  // blocks are contiguous: one row stride for all
        for (int g = 0; g < l.groups; ++g) {
            const std::size_t offset = static_cast<std::size_t>(g) * b.out_per_block * in_g;
            b.blocks.emplace_back(weight.data.data() + offset, b.out_per_block, b.in_per_block, stride,
                                  shared_in > 0 ? nullptr : bias.data.data() + g * b.out_per_block, options.precision,
                                  options.allow_simd);
            track(b.blocks.back());
        }
        if (shared_in > 0) {
            b.shared = PackedMatrix(weight.data.data() + b.in_per_block, l.out, shared_in, stride, bias.data.data(),
                                    options.precision, options.allow_simd);
            track(b.shared);
        }
        b.norm_scale = norm_of(l);
        return b;
    }

    ConvLayer conv(const detail::LayerSpec& l, int in_w, int in_h) {
        const Tensor& weight = w.at(l.name + ".weight");
        ConvLayer c{PackedMatrix(weight.data.data(), l.out, l.in * 16, static_cast<std::size_t>(l.in) * 16,
                                 w.at(l.name + ".bias").data.data(), options.precision, options.allow_simd),
                    norm_of(l),
                    l.in,
                    l.out,
                    in_w,
                    in_h};
        return c;
    }
};

}  // namespace

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::~Model() = default;

std::shared_ptr<const Model> Model::create(const HyperParams& hp, const Weights& weights, const ModelOptions& options) {
    hp.validate();
    weights.validate(hp);
    auto impl = std::make_unique<Impl>();
    impl->hp = hp;
    impl->options = options;
    impl->null_embedding = copy_of(weights.at(detail::null_embedding_name()));
    Packer pk{weights, options};
    int img_w = hp.image_width, img_h = hp.image_height;
    Impl& m = *impl;
    const std::map<std::string, DenseLayer*> single = {{"lang.proj", &m.lang_proj},    {"rssm.dynin0", &m.dynin[0]},
                                                       {"rssm.dynin1", &m.dynin[1]},   {"rssm.dynin2", &m.dynin[2]},
                                                       {"rssm.dynin3", &m.dynin[3]},   {"rssm.post.0", &m.post0},
                                                       {"rssm.post.out", &m.post_out}, {"actor.out", &m.actor_out},
                                                       {"stop.out", &m.stop_out},      {"value.out", &m.value_out}};
    const std::map<std::string, BlockLayer*> blocks = {{"rssm.dynhid", &m.dynhid}, {"rssm.dyngru", &m.dyngru}};
    const std::pair<const char*, std::vector<DenseLayer>*> stacks[] = {
        {"enc.mlp.", &m.enc}, {"actor.", &m.actor}, {"stop.", &m.stop}, {"value.", &m.value}};
    for (const auto& l : detail::model_layers(hp)) {
        const std::string& n = l.name;
        if (l.kind == detail::LayerKind::conv) {
            m.cnn.push_back(pk.conv(l, img_w, img_h));
            const ConvLayer& c = m.cnn.back();
            const std::size_t pixels = static_cast<std::size_t>(c.out_width()) * c.out_height();
            m.max_conv_words = std::max(m.max_conv_words, pixels * c.matrix.ksteps());
            m.max_conv_cols = std::max(m.max_conv_cols, pixels * c.matrix.cols());
            m.max_conv_scales = std::max(m.max_conv_scales, pixels * c.matrix.scale_stride());
            m.max_fmap = std::max(
                {m.max_fmap, pixels * c.out_channels, static_cast<std::size_t>(img_w) * img_h * c.in_channels});
            img_w /= 2;
            img_h /= 2;
            continue;
        }
        if (l.kind == detail::LayerKind::block) {
            // dynhid blocks read [h_g | x] with x = the four input branches (4H) shared by all blocks.
            *blocks.at(n) = pk.block(l, n == "rssm.dynhid" ? 4 * hp.hidden : 0);
            continue;
        }
        if (const auto it = single.find(n); it != single.end()) {
            *it->second = pk.dense(l);
            continue;
        }
        bool placed = false;
        for (const auto& [prefix, stack] : stacks) {
            if (n.rfind(prefix, 0) == 0) {
                stack->push_back(pk.dense(l));
                placed = true;
                break;
            }
        }
        if (!placed) throw Error("controller: layer '" + n + "' has no place in the model");
    }
    impl->max_ksteps = pk.max_ksteps;
    impl->max_scale_stride = pk.max_scale_stride;
    const bool simd = impl->lang_proj.matrix.simd();
    impl->norm_silu = detail::norm_silu_eigen;
    impl->gru = detail::gru_eigen;
    impl->softmax_mix = detail::softmax_mix_eigen;
#if defined(I2A_HAVE_AVX512_F32)
    if (options.allow_simd && detail::cpu_kernels().f32) {
        impl->norm_silu = detail::norm_silu_avx512;
        impl->gru = detail::gru_avx512;
        impl->softmax_mix = detail::softmax_mix_avx512;
    }
#endif
    impl->kernel_name = simd ? (options.precision == Precision::int8   ? "avx512-vnni"
                                : options.precision == Precision::bf16 ? "avx512-bf16"
                                                                       : "avx512-fma")
                             : "portable";
    return std::shared_ptr<const Model>(new Model(std::move(impl)));
}

const HyperParams& Model::hparams() const noexcept { return impl_->hp; }
Precision Model::precision() const noexcept { return impl_->options.precision; }
const char* Model::kernel_name() const noexcept { return impl_->kernel_name.c_str(); }

namespace {

// Calls f(matrix, norm_scale_floats, uses) for every matrix a step reads (`uses`: how many products per
// agent: output pixels for a convolution, 1 otherwise).
template <class F>
void for_each_step_matrix(const Model::Impl& m, bool with_value, F f) {
    auto dense = [&f](const DenseLayer& l) { f(l.matrix, l.norm_scale.size(), 1u); };
    auto stack = [&dense](const std::vector<DenseLayer>& v) {
        for (const auto& l : v) dense(l);
    };
    auto block = [&f](const BlockLayer& l) {
        for (const auto& b : l.blocks) f(b, std::size_t{0}, 1u);
        f(l.shared, l.norm_scale.size(), 1u);
    };
    dense(m.lang_proj);
    stack(m.enc);
    for (const auto& c : m.cnn) f(c.matrix, c.norm_scale.size(), static_cast<unsigned>(c.out_width() * c.out_height()));
    for (const auto& l : m.dynin) dense(l);
    block(m.dynhid);
    block(m.dyngru);
    dense(m.post0);
    dense(m.post_out);
    stack(m.actor);
    dense(m.actor_out);
    stack(m.stop);
    dense(m.stop_out);
    if (with_value) {
        stack(m.value);
        dense(m.value_out);
    }
}

}  // namespace

std::size_t Model::step_weight_bytes(bool with_value) const noexcept {
    std::size_t bytes = 0;
    for_each_step_matrix(*impl_, with_value, [&bytes](const PackedMatrix& mat, std::size_t norm, unsigned) {
        bytes += mat.bytes() + norm * sizeof(float);
    });
    return bytes;
}

std::uint64_t Model::step_flops(bool with_value) const noexcept {
    std::uint64_t macs = 0;
    for_each_step_matrix(*impl_, with_value,
                         [&macs](const PackedMatrix& mat, std::size_t, unsigned uses) { macs += mat.macs() * uses; });
    return 2 * macs;
}

}  // namespace i2a::controller
