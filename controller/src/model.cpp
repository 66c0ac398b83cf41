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
using detail::OneHotColumns;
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

namespace detail {

ElementwiseOps elementwise_for(SimdPath path) noexcept {
#if defined(I2A_HAVE_AVX512_F32)
    if (path == SimdPath::avx512) return {norm_silu_avx512, gru_avx512, softmax_mix_avx512, symlog_avx512};
#endif
#if defined(I2A_HAVE_AVX2)
    if (path == SimdPath::avx2) return {norm_silu_avx2, gru_avx2, softmax_mix_avx2, symlog_avx2};
#endif
    (void)path;
    return {norm_silu_eigen, gru_eigen, softmax_mix_eigen, symlog_eigen};
}

const char* kernel_name(SimdPath path, Precision precision) noexcept {
    const bool bf16 = precision == Precision::bf16, int8 = precision == Precision::int8;
    switch (path) {
        case SimdPath::avx512:
            return int8 ? "avx512-vnni" : bf16 ? "avx512-bf16" : "avx512-fma";
        case SimdPath::avx2:
            return int8 ? "avx2-int8-maddubs" : bf16 ? "avx2-bf16-widen-fma" : "avx2-fma";
        case SimdPath::portable:
        case SimdPath::automatic:
            break;
    }
    return "portable";
}

}  // namespace detail

namespace {

AlignedVector<float> copy_of(const Tensor& t) { return AlignedVector<float>(t.data.begin(), t.data.end()); }

struct Packer {
    const Weights& w;
    ModelOptions options;
    SimdPath path;  ///< resolved
    int max_ksteps = 0;
    int max_scale_stride = 1;

    void track(const PackedMatrix& m) {
        max_ksteps = std::max(max_ksteps, m.ksteps());
        max_scale_stride = std::max(max_scale_stride, m.scale_stride());
    }

    AlignedVector<float> norm_of(const detail::LayerSpec& l) {
        return l.norm ? copy_of(w.at(l.name + ".norm.scale")) : AlignedVector<float>{};
    }

    // Columns [c0, c1) of a dense layer's weight; its bias when `with_bias`.
    PackedMatrix columns(const detail::LayerSpec& l, int c0, int c1, bool with_bias) {
        const Tensor& weight = w.at(l.name + ".weight");
        PackedMatrix m(weight.data.data() + c0, l.out, c1 - c0, static_cast<std::size_t>(l.in),
                       with_bias ? w.at(l.name + ".bias").data.data() : nullptr, options.precision, path);
        track(m);
        return m;
    }

    DenseLayer dense(const detail::LayerSpec& l) { return DenseLayer{columns(l, 0, l.in, true), {}, norm_of(l), {}}; }

    // Columns [c0, c1) of a dense layer as one-hot columns.
    OneHotColumns onehot(const detail::LayerSpec& l, int c0, int c1) {
        return OneHotColumns(w.at(l.name + ".weight").data.data() + c0, l.out, c1 - c0, static_cast<std::size_t>(l.in),
                             options.precision, path);
    }

    // A layer whose whole input is one-hot (dynin1 reads z_{t-1}).
    DenseLayer onehot_layer(const detail::LayerSpec& l) {
        return DenseLayer{PackedMatrix(), onehot(l, 0, l.in), norm_of(l), copy_of(w.at(l.name + ".bias"))};
    }

    // A layer whose input ends with `tail` columns that only the conditioning embedding feeds: the step keeps
    // the other columns (no bias: the cached term carries it), `tail_part` receives the tail with the bias. The
    // `latents` columns just before the tail are one-hot (z_t).
    DenseLayer dense_without_tail(const detail::LayerSpec& l, int tail, PackedMatrix& tail_part, int latents = 0) {
        tail_part = columns(l, l.in - tail, l.in, true);
        const int dense_in = l.in - tail - latents;
        return DenseLayer{columns(l, 0, dense_in, false),
                          latents > 0 ? onehot(l, dense_in, dense_in + latents) : OneHotColumns(),
                          norm_of(l),
                          {}};
    }

    // Block g reads [own slice (own_in) | shared (shared_in) | rest]: the blocks keep their own columns, the
    // shared columns common to all blocks are packed as one dense matrix; `rest` columns are not packed here.
    BlockLayer block(const detail::LayerSpec& l, int own_in, int shared_in, bool with_bias) {
        BlockLayer b;
        const int in_g = l.in / l.groups;  // columns of one block in the tensor
        b.in_per_block = own_in;
        b.out_per_block = l.out / l.groups;
        const Tensor& weight = w.at(l.name + ".weight");
        const float* bias = with_bias ? w.at(l.name + ".bias").data.data() : nullptr;
        const auto stride = static_cast<std::size_t>(in_g);  // blocks are contiguous: one row stride for all
        for (int g = 0; g < l.groups; ++g) {
            const std::size_t offset = static_cast<std::size_t>(g) * b.out_per_block * in_g;
            b.blocks.emplace_back(weight.data.data() + offset, b.out_per_block, own_in, stride,
                                  shared_in > 0 || bias == nullptr ? nullptr : bias + g * b.out_per_block,
                                  options.precision, path);
            track(b.blocks.back());
        }
        if (shared_in > 0) {
            b.shared =
                PackedMatrix(weight.data.data() + own_in, l.out, shared_in, stride, bias, options.precision, path);
            track(b.shared);
        }
        b.norm_scale = norm_of(l);
        return b;
    }

    ConvLayer conv(const detail::LayerSpec& l, int in_w, int in_h) {
        const Tensor& weight = w.at(l.name + ".weight");
        ConvLayer c{PackedMatrix(weight.data.data(), l.out, l.in * 16, static_cast<std::size_t>(l.in) * 16,
                                 w.at(l.name + ".bias").data.data(), options.precision, path),
                    norm_of(l),
                    l.in,
                    l.out,
                    in_w,
                    in_h};
        return c;
    }
};

// Calls f(matrix, norm_scale_floats, uses) for every matrix a step reads (`uses`: how many products per agent:
// output pixels for a convolution, 1 otherwise) and g(columns, other_floats) for its one-hot columns
// (other_floats: the bias and norm scale of a layer that has no matrix).
// M is Model::Impl or const Model::Impl.
template <class M, class F, class G>
void for_each_step_matrix(M& m, bool with_value, F f, G g) {
    auto dense = [&f, &g](auto& l) {
        if (l.matrix.rows() > 0) f(l.matrix, l.norm_scale.size(), 1u);
        if (!l.onehot.empty()) g(l.onehot, l.matrix.rows() > 0 ? 0 : l.bias.size() + l.norm_scale.size());
    };
    auto stack = [&dense](auto& v) {
        for (auto& l : v) dense(l);
    };
    auto block = [&f](auto& l) {
        for (auto& b : l.blocks) f(b, std::size_t{0}, 1u);
        f(l.shared, l.norm_scale.size(), 1u);
    };
    // Not the instruction layers (m.instr): a step does not read them (they run when an embedding changes).
    stack(m.enc);
    for (auto& c : m.cnn) f(c.matrix, c.norm_scale.size(), static_cast<unsigned>(c.out_width() * c.out_height()));
    for (auto& l : m.dynin) dense(l);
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

// Up to this many packed weight bytes per step, a step's weights stay in the last-level cache between steps
// (MatView::cached). Measured on Zen 5 (32 MB of L3 per 8 cores, shared with other processes), avx2 fp32 at one
// item: software prefetch made size12m's products (25 MB) 15-25 % faster and size50m's (100 MB, from DRAM) 25 %
// slower.
constexpr std::size_t kCachedBytes = std::size_t{32} << 20;

void mark_cached(Model::Impl& m) {
    std::size_t bytes = 0;
    const auto no_columns = [](const OneHotColumns&, std::size_t) {};
    for_each_step_matrix(
        m, false, [&bytes](const PackedMatrix& mat, std::size_t, unsigned) { bytes += mat.bytes(); }, no_columns);
    const bool cached = bytes <= kCachedBytes;
    for_each_step_matrix(
        m, true, [cached](PackedMatrix& mat, std::size_t, unsigned) { mat.set_cached(cached); }, no_columns);
}

}  // namespace

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::~Model() = default;

std::shared_ptr<const Model> Model::create(const HyperParams& hp, const Weights& weights, const ModelOptions& options) {
    hp.validate();
    // The kernel path first: a path this machine cannot run fails before large weights are checked and packed.
    const SimdPath path = resolve_simd_path(options.simd, options.precision);
    weights.validate(hp);
    auto impl = std::make_unique<Impl>();
    impl->hp = hp;
    impl->options = options;
    impl->path = path;
    impl->null_embedding = copy_of(weights.at(detail::null_embedding_name()));
    Packer pk{weights, options, path};
    int img_w = hp.image_width, img_h = hp.image_height;
    Impl& m = *impl;
    const std::map<std::string, DenseLayer*> single = {
        {"lang.proj", &m.instr.lang_proj}, {"rssm.dynin0", &m.dynin[0]},   {"rssm.dynin2", &m.dynin[2]},
        {"rssm.dynin3", &m.instr.dynin3},  {"rssm.post.out", &m.post_out}, {"actor.out", &m.actor_out},
        {"stop.out", &m.stop_out},         {"value.out", &m.value_out}};
    // Layers whose last `hidden` input columns are ê: split into the per-step part and the instruction part.
    const std::map<std::string, std::pair<DenseLayer*, PackedMatrix*>> conditioned = {
        {"rssm.post.0", {&m.post0, &m.instr.post}}};
    const std::pair<const char*, std::vector<DenseLayer>*> stacks[] = {
        {"enc.mlp.", &m.enc}, {"actor.", &m.actor}, {"stop.", &m.stop}, {"value.", &m.value}};
    const std::map<std::string, PackedMatrix*> first_of_stack = {
        {"actor.0", &m.instr.actor}, {"stop.0", &m.instr.stop}, {"value.0", &m.instr.value}};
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
        if (n == "rssm.dynhid") {
            // Block g reads [h_g | x0 | x1 | x2 | x3]: x0..x2 (3H) are shared by all blocks, x3 = N(dynin3(ê))
            // only changes with the embedding, so its columns (and the bias) go to the instruction part.
            const int own = hp.deter / hp.blocks, H = hp.hidden;
            m.dynhid = pk.block(l, own, 3 * H, false);
            const Tensor& weight = weights.at(n + ".weight");
            m.instr.hid =
                PackedMatrix(weight.data.data() + own + 3 * H, l.out, H, static_cast<std::size_t>(own + 4 * H),
                             weights.at(n + ".bias").data.data(), options.precision, path);
            pk.track(m.instr.hid);
            continue;
        }
        if (n == "rssm.dynin1") {
            m.dynin[1] = pk.onehot_layer(l);
            continue;
        }
        if (n == "rssm.dyngru") {
            m.dyngru = pk.block(l, l.in / l.groups, 0, true);
            continue;
        }
        if (const auto it = single.find(n); it != single.end()) {
            *it->second = pk.dense(l);
            continue;
        }
        if (const auto it = conditioned.find(n); it != conditioned.end()) {
            *it->second.first = pk.dense_without_tail(l, hp.hidden, *it->second.second);
            continue;
        }
        bool placed = false;
        for (const auto& [prefix, stack] : stacks) {
            if (n.rfind(prefix, 0) == 0) {
                const auto first = first_of_stack.find(n);
                // The heads' first layers read [h_t | z_t | ê_t].
                stack->push_back(first != first_of_stack.end()
                                     ? pk.dense_without_tail(l, hp.hidden, *first->second, hp.latent_dim())
                                     : pk.dense(l));
                placed = true;
                break;
            }
        }
        if (!placed) throw Error("controller: layer '" + n + "' has no place in the model");
    }
    mark_cached(m);
    impl->max_ksteps = pk.max_ksteps;
    impl->max_scale_stride = pk.max_scale_stride;
    const detail::ElementwiseOps ops = detail::elementwise_for(path);
    impl->norm_silu = ops.norm_silu;
    impl->gru = ops.gru;
    impl->softmax_mix = ops.softmax_mix;
    impl->symlog = ops.symlog;
    impl->kernel_name = detail::kernel_name(path, options.precision);
    // The terms every agent starts from: the null embedding's, and the reset state's (ê_{t-1} = 0).
    const std::size_t D = hp.deter, H = hp.hidden, U = hp.units;
    AlignedVector<std::uint32_t> words(static_cast<std::size_t>(m.max_ksteps));
    AlignedVector<float> xscale(static_cast<std::size_t>(m.max_scale_stride)), ehat(H, 0.0f), x3(H);
    const detail::TermScratch scratch{words.data(), xscale.data(), ehat.data(), x3.data()};
    m.null_hid.assign(D, 0.0f);
    m.null_post.assign(H, 0.0f);
    m.null_actor.assign(U, 0.0f);
    m.null_stop.assign(U, 0.0f);
    m.null_value.assign(U, 0.0f);
    m.reset_hid.assign(D, 0.0f);
    m.hid_term(ehat.data(), scratch, m.reset_hid.data());
    m.instruction_terms(
        m.null_embedding.data(), scratch,
        {m.null_hid.data(), m.null_post.data(), m.null_actor.data(), m.null_stop.data(), m.null_value.data()});
    return std::shared_ptr<const Model>(new Model(std::move(impl)));
}

void Model::Impl::hid_term(const float* e_hat, const detail::TermScratch& s, float* hid) const {
    const PackedMatrix& d3 = instr.dynin3.matrix;
    d3.prepare(e_hat, d3.cols(), 1, s.words, d3.ksteps(), s.xscale);
    d3.multiply(s.words, d3.ksteps(), s.xscale, 1, s.x3, d3.rows());
    norm_silu(s.x3, 0, 1, d3.rows(), instr.dynin3.norm_scale.data(), detail::kNormEps);
    instr.hid.prepare(s.x3, instr.hid.cols(), 1, s.words, instr.hid.ksteps(), s.xscale);
    instr.hid.multiply(s.words, instr.hid.ksteps(), s.xscale, 1, hid, instr.hid.rows());
}

void Model::Impl::instruction_terms(const float* e, const detail::TermScratch& s,
                                    const detail::InstructionTerms& out) const {
    const PackedMatrix& lang = instr.lang_proj.matrix;
    lang.prepare(e, lang.cols(), 1, s.words, lang.ksteps(), s.xscale);
    lang.multiply(s.words, lang.ksteps(), s.xscale, 1, s.ehat, lang.rows());
    hid_term(s.ehat, s, out.hid);
    // post, actor, stop and value read ê through matrices of the same width and precision: one conversion.
    instr.post.prepare(s.ehat, instr.post.cols(), 1, s.words, instr.post.ksteps(), s.xscale);
    const auto apply = [&s](const PackedMatrix& mat, float* y) {
        if (y != nullptr) mat.multiply(s.words, mat.ksteps(), s.xscale, 1, y, mat.rows());
    };
    apply(instr.post, out.post);
    apply(instr.actor, out.actor);
    apply(instr.stop, out.stop);
    apply(instr.value, out.value);
}

const HyperParams& Model::hparams() const noexcept { return impl_->hp; }
Precision Model::precision() const noexcept { return impl_->options.precision; }
const char* Model::kernel_name() const noexcept { return impl_->kernel_name; }
SimdPath Model::simd_path() const noexcept { return impl_->path; }

std::size_t Model::step_weight_bytes(bool with_value, std::size_t batch) const noexcept {
    std::size_t bytes = 0;
    // One column per latent and agent, at most every column once.
    const std::size_t columns = std::min(std::max<std::size_t>(batch, 1) * static_cast<std::size_t>(impl_->hp.stoch),
                                         static_cast<std::size_t>(impl_->hp.latent_dim()));
    for_each_step_matrix(
        *impl_, with_value,
        [&bytes](const PackedMatrix& mat, std::size_t norm, unsigned) { bytes += mat.bytes() + norm * sizeof(float); },
        [&bytes, columns](const detail::OneHotColumns& c, std::size_t other) {
            bytes += columns * c.bytes_per_column() + c.scale_bytes() + other * sizeof(float);
        });
    return bytes;
}

std::uint64_t Model::step_flops(bool with_value) const noexcept {
    std::uint64_t macs = 0, adds = 0;
    const auto stoch = static_cast<std::uint64_t>(impl_->hp.stoch);
    for_each_step_matrix(
        *impl_, with_value, [&macs](const PackedMatrix& mat, std::size_t, unsigned uses) { macs += mat.macs() * uses; },
        [&adds, stoch](const detail::OneHotColumns& c, std::size_t) {
            adds += stoch * static_cast<std::uint64_t>(c.rows());
        });
    return 2 * macs + adds;
}

}  // namespace i2a::controller
