// Packs validated weights into the layers of Model::Impl, and accounts for what a step reads.
#include <algorithm>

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

std::size_t detail::BlockLayer::bytes() const noexcept {
    std::size_t b = norm_scale.size() * sizeof(float);
    for (const auto& m : blocks) b += m.bytes();
    return b;
}

std::uint64_t detail::BlockLayer::macs() const noexcept {
    std::uint64_t n = 0;
    for (const auto& m : blocks) n += m.macs();
    return n;
}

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

    BlockLayer block(const detail::LayerSpec& l) {
        BlockLayer b;
        b.in_per_block = l.in / l.groups;
        b.out_per_block = l.out / l.groups;
        const Tensor& weight = w.at(l.name + ".weight");
        const Tensor& bias = w.at(l.name + ".bias");
        for (int g = 0; g < l.groups; ++g) {
            const std::size_t offset = static_cast<std::size_t>(g) * b.out_per_block * b.in_per_block;
            b.blocks.emplace_back(weight.data.data() + offset, b.out_per_block, b.in_per_block,
                                  static_cast<std::size_t>(b.in_per_block), bias.data.data() + g * b.out_per_block,
                                  options.precision, options.allow_simd);
            track(b.blocks.back());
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
    for (const auto& l : detail::model_layers(hp)) {
        const std::string& n = l.name;
        if (n == "lang.proj")
            impl->lang_proj = pk.dense(l);
        else if (n.rfind("enc.mlp.", 0) == 0)
            impl->enc.push_back(pk.dense(l));
        else if (n.rfind("enc.cnn.", 0) == 0) {
            impl->cnn.push_back(pk.conv(l, img_w, img_h));
            const ConvLayer& c = impl->cnn.back();
            const std::size_t pixels = static_cast<std::size_t>(c.out_width()) * c.out_height();
            impl->max_conv_words = std::max(impl->max_conv_words, pixels * c.matrix.ksteps());
            impl->max_conv_cols = std::max(impl->max_conv_cols, pixels * c.matrix.cols());
            impl->max_conv_scales = std::max(impl->max_conv_scales, pixels * c.matrix.scale_stride());
            impl->max_fmap = std::max(
                {impl->max_fmap, pixels * c.out_channels, static_cast<std::size_t>(img_w) * img_h * c.in_channels});
            img_w /= 2;
            img_h /= 2;
        } else if (n == "rssm.dynin0")
            impl->dynin[0] = pk.dense(l);
        else if (n == "rssm.dynin1")
            impl->dynin[1] = pk.dense(l);
        else if (n == "rssm.dynin2")
            impl->dynin[2] = pk.dense(l);
        else if (n == "rssm.dynin3")
            impl->dynin[3] = pk.dense(l);
        else if (n == "rssm.dynhid")
            impl->dynhid = pk.block(l);
        else if (n == "rssm.dyngru")
            impl->dyngru = pk.block(l);
        else if (n == "rssm.post.0")
            impl->post0 = pk.dense(l);
        else if (n == "rssm.post.out")
            impl->post_out = pk.dense(l);
        else if (n == "actor.out")
            impl->actor_out = pk.dense(l);
        else if (n == "stop.out")
            impl->stop_out = pk.dense(l);
        else if (n == "value.out")
            impl->value_out = pk.dense(l);
        else if (n.rfind("actor.", 0) == 0)
            impl->actor.push_back(pk.dense(l));
        else if (n.rfind("stop.", 0) == 0)
            impl->stop.push_back(pk.dense(l));
        else if (n.rfind("value.", 0) == 0)
            impl->value.push_back(pk.dense(l));
        else
            throw Error("controller: layer '" + n + "' has no place in the model");
    }
    impl->max_ksteps = pk.max_ksteps;
    impl->max_scale_stride = pk.max_scale_stride;
    const bool simd = impl->lang_proj.matrix.simd();
    impl->norm_silu = detail::norm_silu_eigen;
    impl->gru = detail::gru_eigen;
#if defined(I2A_HAVE_AVX512_F32)
    if (options.allow_simd && detail::cpu_kernels().f32) {
        impl->norm_silu = detail::norm_silu_avx512;
        impl->gru = detail::gru_avx512;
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

std::size_t Model::step_weight_bytes(bool with_value) const noexcept {
    const Impl& m = *impl_;
    std::size_t b = m.lang_proj.bytes() + m.dynhid.bytes() + m.dyngru.bytes() + m.post0.bytes() + m.post_out.bytes() +
                    m.actor_out.bytes() + m.stop_out.bytes();
    for (const auto& l : m.dynin) b += l.bytes();
    for (const auto& l : m.enc) b += l.bytes();
    for (const auto& l : m.cnn) b += l.matrix.bytes() + l.norm_scale.size() * sizeof(float);
    for (const auto& l : m.actor) b += l.bytes();
    for (const auto& l : m.stop) b += l.bytes();
    if (with_value) {
        for (const auto& l : m.value) b += l.bytes();
        b += m.value_out.bytes();
    }
    return b;
}

std::uint64_t Model::step_flops(bool with_value) const noexcept {
    const Impl& m = *impl_;
    std::uint64_t macs = m.lang_proj.matrix.macs() + m.dynhid.macs() + m.dyngru.macs() + m.post0.matrix.macs() +
                         m.post_out.matrix.macs() + m.actor_out.matrix.macs() + m.stop_out.matrix.macs();
    for (const auto& l : m.dynin) macs += l.matrix.macs();
    for (const auto& l : m.enc) macs += l.matrix.macs();
    for (const auto& l : m.cnn) macs += l.matrix.macs() * static_cast<std::uint64_t>(l.out_width() * l.out_height());
    for (const auto& l : m.actor) macs += l.matrix.macs();
    for (const auto& l : m.stop) macs += l.matrix.macs();
    if (with_value) {
        for (const auto& l : m.value) macs += l.matrix.macs();
        macs += m.value_out.matrix.macs();
    }
    return 2 * macs;
}

}  // namespace i2a::controller
