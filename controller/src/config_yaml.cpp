// The one YAML parser of the controller: the `controller:` section.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <limits>

#include "i2a/controller/config.hpp"
#include "i2a/core/error.hpp"
#include "yaml_node.hpp"

namespace i2a::controller {

namespace {

int as_size(const yaml::Node& n, int max) { return static_cast<int>(n.as_int(0, max)); }

// Re-throws a ConfigError raised by HyperParams::validate (which knows only the field) at the YAML node
// that set the field, or at the section when the value came from the preset.
void validate_at(const yaml::Node& c, const HyperParams& hp) {
    try {
        hp.validate();
    } catch (const ConfigError& e) {
        const std::string& key = e.key();
        const std::string message = std::string(e.what()).substr(key.size() + 4);  // drop "'key': "
        yaml::Node at = c["sizes"][key];
        if (key == "obs_dim") at = c["observation"]["dim"];
        if (key == "discrete_actions") at = c["actions"]["discrete"];
        if (key == "continuous_actions") at = c["actions"]["continuous"];
        if (key.rfind("image", 0) == 0) at = c["observation"]["image"];
        if (key.rfind("image.", 0) == 0 && at.defined()) at = at[key == "image.depth" ? "depth" : key.substr(6)];
        (at.defined() ? at : c).fail(key + " " + message);
    }
}

// Applies one `controller:` mapping on top of `cfg`. A preset replaces the model sizes but keeps the
// observation and action sizes already set; `kind` is the agent layer's (learned or scripted).
void apply_section(const yaml::Node& c, ControllerConfig& cfg, const std::filesystem::path& base_dir) {
    c.expect_keys({"kind", "preset", "sizes", "observation", "actions", "weights", "init_seed", "precision",
                   "temperature", "stop_threshold", "strict", "greedy", "latent_mode", "noop_action", "value", "seed",
                   "simd", "encoder"});
    if (const auto e = c["encoder"]; e.defined()) {
        e.expect_keys({"kind", "base_url", "model", "dim", "normalise", "timeout", "api_key_env"});
        EncoderSpec& spec = cfg.encoder;
        spec.source_file = e.file();
        spec.line = e.line();
        if (e["kind"].defined()) spec.kind = e["kind"].as_choice({"hashing", "openai"}) == 0 ? "hashing" : "openai";
        if (e["base_url"].defined()) spec.base_url = e["base_url"].as_string();
        if (e["model"].defined()) spec.model = e["model"].as_string();
        if (e["dim"].defined()) spec.dim = static_cast<int>(e["dim"].as_int(1, 65536));
        if (e["normalise"].defined()) spec.normalise = e["normalise"].as_bool();
        if (const auto t = e["timeout"]; t.defined()) {
            const auto d = t.as_duration();
            if (!d || d->count() <= 0) t.fail("must be a positive duration such as 5s");
            spec.timeout_ms = static_cast<int>(std::max<long long>(1, std::chrono::duration_cast<std::chrono::milliseconds>(*d).count()));
        }
        if (e["api_key_env"].defined()) spec.api_key_env = e["api_key_env"].as_string();
        if (spec.kind == "openai") {
            for (const char* k : {"base_url", "model"}) {
                if (!e[k].defined() || e[k].as_string().empty()) e.fail(std::string("the openai encoder needs '") + k + "'");
            }
            const std::string& u = spec.base_url;
            if (u.rfind("http://", 0) != 0 && u.rfind("https://", 0) != 0) e["base_url"].fail("must start with http:// or https://");
        } else {
            for (const char* k : {"base_url", "model", "api_key_env", "timeout"}) {
                if (e[k].defined()) e[k].fail("only the openai encoder takes it");
            }
        }
    }
    if (c["kind"].defined()) (void)c["kind"].as_choice({"learned", "scripted"});
    // The preset the image encoder's default depth comes from (kept through `sizes` overrides).
    std::string base_preset = cfg.preset;
    if (c["preset"].defined()) {
        cfg.preset = base_preset = c["preset"].as_string();
        const HyperParams before = cfg.hparams;
        try {
            cfg.hparams = hparams_preset(cfg.preset);
        } catch (const ConfigError& e) {
            c["preset"].fail(e.what());
        }
        cfg.hparams.obs_dim = before.obs_dim;
        cfg.hparams.image_width = before.image_width;
        cfg.hparams.image_height = before.image_height;
        cfg.hparams.image_channels = before.image_channels;
        cfg.hparams.cnn_depth = before.cnn_depth;
        cfg.hparams.discrete_actions = before.discrete_actions;
        cfg.hparams.continuous_actions = before.continuous_actions;
    }
    HyperParams& hp = cfg.hparams;
    if (const auto s = c["sizes"]; s.defined()) {
        s.expect_keys({"deter", "hidden", "units", "stoch", "classes", "blocks", "unimix", "enc_layers", "actor_layers",
                       "value_layers", "stop_layers", "value_bins", "embed_dim"});
        struct Field {
            const char* key;
            int* value;
        };
        for (const Field& f : {Field{"deter", &hp.deter}, Field{"hidden", &hp.hidden}, Field{"units", &hp.units},
                               Field{"stoch", &hp.stoch}, Field{"classes", &hp.classes}, Field{"blocks", &hp.blocks},
                               Field{"enc_layers", &hp.enc_layers}, Field{"actor_layers", &hp.actor_layers},
                               Field{"value_layers", &hp.value_layers}, Field{"stop_layers", &hp.stop_layers},
                               Field{"value_bins", &hp.value_bins}, Field{"embed_dim", &hp.embed_dim}}) {
            if (s[f.key].defined()) *f.value = as_size(s[f.key], 1 << 20);
        }
        if (s["unimix"].defined()) hp.unimix = static_cast<float>(s["unimix"].as_double());
        cfg.preset = "custom";
    }
    const auto obs = c["observation"];
    if (obs.defined()) obs.expect_keys({"dim", "image"});
    if (obs["dim"].defined()) hp.obs_dim = as_size(obs["dim"], 1 << 20);
    if (const auto img = obs["image"]; img.defined()) {
        img.expect_keys({"width", "height", "channels", "depth"});
        for (const char* k : {"width", "height", "channels"}) {
            if (!img[k].defined()) img.fail(std::string("missing '") + k + "'");
        }
        hp.image_width = as_size(img["width"], 1024);
        hp.image_height = as_size(img["height"], 1024);
        hp.image_channels = as_size(img["channels"], 4);
        const auto names = preset_names();
        const bool named = std::find(names.begin(), names.end(), base_preset) != names.end();
        hp.cnn_depth = img["depth"].defined() ? as_size(img["depth"], 256)
                       : named               ? preset_cnn_depth(base_preset)
                                             : hp.cnn_depth;
    }
    const auto act = c["actions"];
    if (act.defined()) {
        act.expect_keys({"discrete", "continuous"});
        if (act["discrete"].defined()) hp.discrete_actions = as_size(act["discrete"], 65536);
        if (act["continuous"].defined()) hp.continuous_actions = as_size(act["continuous"], 64);
    }

    if (const auto w = c["weights"]; w.defined()) {
        std::filesystem::path p = w.as_string();
        if (p.is_relative()) p = base_dir / p;
        cfg.weights_path = p.lexically_normal().string();
        if (!std::filesystem::exists(cfg.weights_path))
            w.fail("weights file '" + cfg.weights_path + "' does not exist");
    }
    if (c["init_seed"].defined())
        cfg.init_seed = static_cast<std::uint64_t>(c["init_seed"].as_int(0, std::numeric_limits<std::int64_t>::max()));
    if (c["precision"].defined()) {
        cfg.model.precision = static_cast<Precision>(c["precision"].as_choice({"fp32", "bf16", "int8"}));
    }
    if (const auto n = c["simd"]; n.defined()) {
        // The same names and order as SimdPath; a path this machine cannot run is refused here, at its line.
        cfg.model.simd = static_cast<SimdPath>(n.as_choice({"auto", "portable", "avx2", "avx512"}));
        if (std::string why; !simd_path_available(cfg.model.simd, cfg.model.precision, &why)) {
            n.fail(std::string("the ") + to_string(cfg.model.simd) + " path cannot run " +
                   to_string(cfg.model.precision) + " weights here: " + why);
        }
    }
    ControllerOptions& o = cfg.options;
    if (const auto t = c["temperature"]; t.defined()) {
        o.temperature = static_cast<float>(t.as_double());
        if (!(o.temperature > 0.0f) || !std::isfinite(o.temperature)) t.fail("must be a positive number");
    }
    if (const auto t = c["stop_threshold"]; t.defined()) {
        o.stop_threshold = static_cast<float>(t.as_double());
        if (!(o.stop_threshold > 0.0f && o.stop_threshold <= 1.0f)) t.fail("must be in (0, 1]");
    }
    if (c["strict"].defined()) o.strict = c["strict"].as_bool();
    if (c["greedy"].defined()) o.greedy = c["greedy"].as_bool();
    if (c["latent_mode"].defined()) o.latent_mode = c["latent_mode"].as_bool();
    if (c["value"].defined()) o.compute_value = c["value"].as_bool();
    if (c["seed"].defined())
        o.seed = static_cast<std::uint64_t>(c["seed"].as_int(0, std::numeric_limits<std::int64_t>::max()));
    if (const auto n = c["noop_action"]; n.defined()) {
        if (hp.discrete_actions == 0) n.fail("the model has no discrete actions");
        o.noop_action = static_cast<std::int32_t>(n.as_int(0, hp.discrete_actions - 1));
    }
}

// The scenario's `controller:` section, then (for an agent) that agent's `controller:` on top.
ControllerConfig parse(const yaml::Node& root, const std::filesystem::path& base_dir, const std::string& agent_id) {
    root.expect_scenario_sections();
    ControllerConfig cfg;
    const yaml::Node base = root["controller"];
    std::optional<yaml::Node> mine;
    if (!agent_id.empty() && root["agents"].is_sequence()) {
        for (const yaml::Node& a : root["agents"].elements()) {
            if (a.is_map() && a["id"].is_scalar() && a["id"].as_string() == agent_id && a["controller"].defined()) {
                mine = a["controller"];
            }
        }
    }
    if (!base.defined() && !mine) base.fail("missing section");
    if (base.defined()) apply_section(base, cfg, base_dir);
    if (mine) apply_section(*mine, cfg, base_dir);
    const yaml::Node& last = mine ? *mine : base;
    auto given = [&](const char* key) { return (base.defined() && base.has(key)) || (mine && mine->has(key)); };
    if (!given("observation")) last.fail("missing 'observation' (dim and/or image)");
    if (!given("actions")) last.fail("missing 'actions' (discrete and/or continuous)");
    validate_at(last, cfg.hparams);
    return cfg;
}

}  // namespace

ControllerConfig load_controller_config(const std::string& path, const std::string& agent_id) {
    return parse(yaml::Node::load_file(path), std::filesystem::path(path).parent_path(), agent_id);
}

ControllerConfig parse_controller_config(const std::string& text, const std::string& name, const std::string& agent_id) {
    return parse(yaml::Node::load_string(text, name), std::filesystem::current_path(), agent_id);
}

std::shared_ptr<const Model> load_model(const ControllerConfig& config) {
    const Weights w = config.weights_path.empty() ? Weights::random(config.hparams, config.init_seed)
                                                  : Weights::load(config.weights_path, config.hparams);
    return Model::create(config.hparams, w, config.model);
}

}  // namespace i2a::controller
