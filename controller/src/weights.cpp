// The tensor contract, seeded initialisation and safetensors load/save with one clear error per fault.
#include "i2a/controller/weights.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

#include "i2a/core/error.hpp"
#include "layout.hpp"
#include "model_impl.hpp"
#include "rng.hpp"
#include "safetensors.hpp"

namespace i2a::controller {

namespace {

std::string shape_text(const std::vector<std::int64_t>& shape) {
    std::string out = "[";
    for (std::size_t i = 0; i < shape.size(); ++i) out += (i ? ", " : "") + std::to_string(shape[i]);
    return out + "]";
}

std::size_t numel_of(const std::vector<std::int64_t>& shape) {
    std::size_t n = 1;
    for (auto d : shape) n *= static_cast<std::size_t>(d);
    return n;
}

bool ignored(const std::string& name) {
    for (const auto& p : detail::ignored_prefixes()) {
        if (name.compare(0, p.size(), p) == 0) return true;
    }
    return false;
}

// Fan-in of a weight tensor for the N(0, 1/fan_in) initialisation.
std::int64_t fan_in(const std::vector<std::int64_t>& shape) {
    std::int64_t f = 1;
    for (std::size_t i = 1; i < shape.size(); ++i) f *= shape[i];
    if (shape.size() == 3) f = shape[2];  // block-diagonal: [groups, out, in]
    return f;
}

float bf16_to_float(std::uint16_t v) {
    const std::uint32_t bits = static_cast<std::uint32_t>(v) << 16;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

std::uint16_t float_to_bf16(float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    if ((bits & 0x7fffffffu) > 0x7f800000u) return static_cast<std::uint16_t>((bits >> 16) | 0x40);  // keep NaN a NaN
    bits += 0x7fffu + ((bits >> 16) & 1u);  // round to nearest even
    return static_cast<std::uint16_t>(bits >> 16);
}

}  // namespace

std::size_t Tensor::numel() const noexcept { return numel_of(shape); }

std::vector<TensorSpec> tensor_specs(const HyperParams& hp) {
    hp.validate();
    std::vector<TensorSpec> specs;
    specs.push_back({detail::null_embedding_name(), {hp.embed_dim}});
    for (const auto& l : detail::model_layers(hp)) {
        switch (l.kind) {
            case detail::LayerKind::dense:
                specs.push_back({l.name + ".weight", {l.out, l.in}});
                break;
            case detail::LayerKind::block:
                specs.push_back({l.name + ".weight", {l.groups, l.out / l.groups, l.in / l.groups}});
                break;
            case detail::LayerKind::conv:
                specs.push_back({l.name + ".weight", {l.out, l.in, 4, 4}});
                break;
        }
        specs.push_back({l.name + ".bias", {l.out}});
        if (l.norm) specs.push_back({l.name + ".norm.scale", {l.out}});
    }
    return specs;
}

std::map<std::string, std::string> hparams_metadata(const HyperParams& hp) {
    auto s = [](auto v) { return std::to_string(v); };
    return {{"i2a.deter", s(hp.deter)},
            {"i2a.hidden", s(hp.hidden)},
            {"i2a.units", s(hp.units)},
            {"i2a.stoch", s(hp.stoch)},
            {"i2a.classes", s(hp.classes)},
            {"i2a.blocks", s(hp.blocks)},
            {"i2a.enc_layers", s(hp.enc_layers)},
            {"i2a.actor_layers", s(hp.actor_layers)},
            {"i2a.value_layers", s(hp.value_layers)},
            {"i2a.stop_layers", s(hp.stop_layers)},
            {"i2a.value_bins", s(hp.value_bins)},
            {"i2a.obs_dim", s(hp.obs_dim)},
            {"i2a.image_width", s(hp.image_width)},
            {"i2a.image_height", s(hp.image_height)},
            {"i2a.image_channels", s(hp.image_channels)},
            {"i2a.cnn_depth", s(hp.cnn_depth)},
            {"i2a.discrete_actions", s(hp.discrete_actions)},
            {"i2a.continuous_actions", s(hp.continuous_actions)},
            {"i2a.embed_dim", s(hp.embed_dim)}};
}

namespace {

// The forward pass's fixed settings (controller.cpp, controller/README.md equations), recorded so that a file
// trained for other settings is refused instead of silently mis-read.
constexpr double kValueLow = -20.0, kValueHigh = 20.0;  // value bins, symlog scale
constexpr double kGruUpdateBias = -1.0;                  // sigma(u - 1)
constexpr double kActionStdMin = 0.1, kActionStdMax = 1.0;  // 0.9 sigma(scale + 2) + 0.1

}  // namespace

std::map<std::string, std::string> model_metadata(const HyperParams& hp) {
    auto f = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.9g", v);
        return std::string(buf);
    };
    return {{"i2a.unimix", f(hp.unimix)},
            {"i2a.value_low", f(kValueLow)},
            {"i2a.value_high", f(kValueHigh)},
            {"i2a.norm_eps", f(detail::kNormEps)},
            {"i2a.gru_update_bias", f(kGruUpdateBias)},
            {"i2a.obs_transform", "symlog"},
            {"i2a.image_transform", "x/255-0.5"},
            {"i2a.action_std_min", f(kActionStdMin)},
            {"i2a.action_std_max", f(kActionStdMax)}};
}

namespace {

constexpr const char* kEncoderKeys[] = {"i2a.encoder.kind", "i2a.encoder.model", "i2a.encoder.dim",
                                        "i2a.encoder.normalisation"};

// Numbers are compared as numbers (a file may spell 0.01 as "0.01" or "0.00999999978"); text as text.
bool same_setting(const std::string& file_value, const std::string& expected) {
    char* end_a = nullptr;
    char* end_b = nullptr;
    const double a = std::strtod(file_value.c_str(), &end_a);
    const double b = std::strtod(expected.c_str(), &end_b);
    const bool numbers = end_a != file_value.c_str() && *end_a == '\0' && end_b != expected.c_str() && *end_b == '\0';
    if (!numbers) return file_value == expected;
    return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b));
}

EncoderIdentity identity_from(const std::map<std::string, std::string>& md, int embed_dim, const std::string& origin) {
    int present = 0;
    for (const char* k : kEncoderKeys) present += md.count(k) ? 1 : 0;
    if (present == 0) return hashing_encoder_identity(static_cast<std::size_t>(embed_dim));
    for (const char* k : kEncoderKeys) {
        if (!md.count(k)) throw Error(origin + ": __metadata__ '" + k + "' is missing (the other i2a.encoder keys are set)");
    }
    EncoderIdentity id;
    id.kind = md.at("i2a.encoder.kind");
    id.model = md.at("i2a.encoder.model");
    id.normalisation = md.at("i2a.encoder.normalisation");
    const std::string& dim = md.at("i2a.encoder.dim");
    char* end = nullptr;
    const unsigned long long v = std::strtoull(dim.c_str(), &end, 10);
    if (dim.empty() || *end != '\0' || v == 0) {
        throw Error(origin + ": __metadata__ 'i2a.encoder.dim' is '" + dim + "', not a positive integer");
    }
    id.dim = static_cast<std::size_t>(v);
    if (id.kind.empty()) throw Error(origin + ": __metadata__ 'i2a.encoder.kind' is empty");
    return id;
}

}  // namespace

EncoderIdentity encoder_identity(const Weights& weights) {
    return identity_from(weights.metadata(), weights.hparams().embed_dim, "weights");
}

void set_encoder_identity(Weights& weights, const EncoderIdentity& id) {
    auto& md = weights.metadata();
    md["i2a.encoder.kind"] = id.kind;
    md["i2a.encoder.model"] = id.model;
    md["i2a.encoder.dim"] = std::to_string(id.dim);
    md["i2a.encoder.normalisation"] = id.normalisation;
}

void check_encoder(const Weights& weights, const LanguageEncoder& encoder, const std::string& origin) {
    const EncoderIdentity want = identity_from(weights.metadata(), weights.hparams().embed_dim, origin);
    const EncoderIdentity have = encoder.identity();
    const char* field = want.kind != have.kind              ? "kind"
                        : want.model != have.model          ? "model"
                        : want.dim != have.dim              ? "dim"
                        : want.normalisation != have.normalisation ? "normalisation"
                                                            : nullptr;
    if (field != nullptr) {
        throw Error(origin + ": the controller was trained with encoder " + to_string(want) + " but is paired with " +
                    encoder.name() + " (" + to_string(have) + "): the " + field +
                    " differs; use the encoder the weights were trained with");
    }
    if (have.dim != static_cast<std::size_t>(weights.hparams().embed_dim)) {
        throw Error(origin + ": encoder " + encoder.name() + " makes " + std::to_string(have.dim) +
                    "-float embeddings but the model's embed_dim is " + std::to_string(weights.hparams().embed_dim));
    }
}

Weights Weights::random(const HyperParams& hp, std::uint64_t seed) {
    Weights w;
    w.hp_ = hp;
    detail::Rng rng(seed);
    for (const auto& spec : tensor_specs(hp)) {
        Tensor t;
        t.shape = spec.shape;
        t.data.assign(t.numel(), 0.0f);
        const std::string& n = spec.name;
        const bool is_weight = n.size() > 7 && n.compare(n.size() - 7, 7, ".weight") == 0;
        if (n.size() > 11 && n.compare(n.size() - 11, 11, ".norm.scale") == 0) {
            t.data.assign(t.numel(), 1.0f);
        } else if (is_weight || n == detail::null_embedding_name()) {
            const double std = 1.0 / std::sqrt(static_cast<double>(is_weight ? fan_in(t.shape) : hp.embed_dim));
            for (auto& v : t.data) {
                double x;
                do {
                    x = rng.normal();
                } while (std::fabs(x) > 2.0);  // truncated at two standard deviations
                v = static_cast<float>(x * std);
            }
        }
        w.tensors_.emplace(n, std::move(t));
    }
    return w;
}

void Weights::validate(const HyperParams& hp, const std::string& origin) const {
    const auto specs = tensor_specs(hp);
    std::set<std::string> expected;
    for (const auto& spec : specs) {
        expected.insert(spec.name);
        const auto it = tensors_.find(spec.name);
        const std::string where = origin + ": tensor '" + spec.name + "': ";
        if (it == tensors_.end()) throw Error(where + "missing (expected shape " + shape_text(spec.shape) + ")");
        const Tensor& t = it->second;
        if (t.shape != spec.shape) {
            throw Error(where + "has shape " + shape_text(t.shape) + ", expected " + shape_text(spec.shape));
        }
        if (t.data.size() != t.numel())
            throw Error(where + "holds " + std::to_string(t.data.size()) + " values for shape " + shape_text(t.shape));
        for (std::size_t i = 0; i < t.data.size(); ++i) {
            if (!std::isfinite(t.data[i])) {
                throw Error(where + "holds a non-finite value (" + std::to_string(t.data[i]) + ") at flat index " +
                            std::to_string(i));
            }
        }
    }
    for (const auto& [name, t] : tensors_) {
        if (!expected.count(name) && !ignored(name))
            throw Error(origin + ": tensor '" + name + "': unknown to this model");
    }
}

HyperParams model_sizes_in(const std::string& path, HyperParams base) {
    const auto contents = detail::read_safetensors(path);
    const std::pair<const char*, int HyperParams::*> sizes[] = {
        {"i2a.deter", &HyperParams::deter},           {"i2a.hidden", &HyperParams::hidden},
        {"i2a.units", &HyperParams::units},           {"i2a.stoch", &HyperParams::stoch},
        {"i2a.classes", &HyperParams::classes},       {"i2a.blocks", &HyperParams::blocks},
        {"i2a.enc_layers", &HyperParams::enc_layers}, {"i2a.actor_layers", &HyperParams::actor_layers},
        {"i2a.value_layers", &HyperParams::value_layers}, {"i2a.stop_layers", &HyperParams::stop_layers},
        {"i2a.value_bins", &HyperParams::value_bins}, {"i2a.cnn_depth", &HyperParams::cnn_depth}};
    for (const auto& [key, field] : sizes) {
        const auto it = contents.metadata.find(key);
        if (it == contents.metadata.end()) continue;
        char* end = nullptr;
        const long v = std::strtol(it->second.c_str(), &end, 10);
        if (it->second.empty() || *end != '\0' || v < 0 || v > 1 << 24) {
            throw Error(path + ": __metadata__ '" + key + "' is '" + it->second + "', not a size");
        }
        base.*field = static_cast<int>(v);
    }
    return base;
}

Weights Weights::load(const std::string& path, const HyperParams& hp, const LoadOptions& options) {
    hp.validate();
    const auto contents = detail::read_safetensors(path);
    for (const auto& [key, value] : hparams_metadata(hp)) {
        const auto it = contents.metadata.find(key);
        if (it != contents.metadata.end() && it->second != value) {
            throw Error(path + ": __metadata__ '" + key + "' is " + it->second + " but the configuration has " + value);
        }
    }
    for (const auto& [key, value] : model_metadata(hp)) {
        const auto it = contents.metadata.find(key);
        if (it != contents.metadata.end() && !same_setting(it->second, value)) {
            throw Error(path + ": __metadata__ '" + key + "' is " + it->second + " but this controller uses " + value);
        }
    }
    (void)identity_from(contents.metadata, hp.embed_dim, path);
    Weights w;
    w.hp_ = hp;
    w.metadata_ = contents.metadata;
    for (const auto& [name, raw] : contents.tensors) {
        if (ignored(name) && !options.keep_trainer_tensors) continue;
        Tensor t;
        t.shape = raw.shape;
        const std::size_t n = t.numel();
        t.data.resize(n);
        if (raw.dtype == "F32") {
            std::memcpy(t.data.data(), raw.bytes.data(), n * 4);
        } else if (raw.dtype == "BF16") {
            for (std::size_t i = 0; i < n; ++i) {
                std::uint16_t v;
                std::memcpy(&v, raw.bytes.data() + 2 * i, 2);
                t.data[i] = bf16_to_float(v);
            }
        } else {
            throw Error(path + ": tensor '" + name + "': dtype " + raw.dtype + " is not supported (F32 or BF16)");
        }
        w.tensors_.emplace(name, std::move(t));
    }
    w.validate(hp, path);
    return w;
}

void Weights::save(const std::string& path, FileDtype dtype) const {
    detail::SafetensorsContents contents;
    contents.metadata = metadata_;
    for (const auto& [k, v] : hparams_metadata(hp_)) contents.metadata[k] = v;
    for (const auto& [k, v] : model_metadata(hp_)) contents.metadata[k] = v;
    for (const auto& [name, t] : tensors_) {
        detail::RawTensor raw;
        raw.shape = t.shape;
        if (dtype == FileDtype::f32) {
            raw.dtype = "F32";
            raw.bytes.resize(t.data.size() * 4);
            std::memcpy(raw.bytes.data(), t.data.data(), raw.bytes.size());
        } else {
            raw.dtype = "BF16";
            raw.bytes.resize(t.data.size() * 2);
            for (std::size_t i = 0; i < t.data.size(); ++i) {
                const std::uint16_t v = float_to_bf16(t.data[i]);
                std::memcpy(raw.bytes.data() + 2 * i, &v, 2);
            }
        }
        contents.tensors.emplace(name, std::move(raw));
    }
    detail::write_safetensors(path, contents);
}

const Tensor& Weights::at(const std::string& name) const {
    const auto it = tensors_.find(name);
    if (it == tensors_.end()) throw Error("weights: tensor '" + name + "': missing");
    return it->second;
}

Tensor& Weights::at(const std::string& name) {
    const auto it = tensors_.find(name);
    if (it == tensors_.end()) throw Error("weights: tensor '" + name + "': missing");
    return it->second;
}

}  // namespace i2a::controller
