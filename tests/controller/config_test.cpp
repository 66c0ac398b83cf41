// The `controller:` YAML section: values, relative weight paths and errors that name file, line and key.
#include "i2a/controller/config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "i2a/core/error.hpp"
#include "test_support.hpp"

namespace i2a::controller::test {
namespace {

::testing::AssertionResult config_error(const std::string& yaml, const std::string& key, int line,
                                        const std::string& needle, const std::string& agent = "") {
    try {
        (void)parse_controller_config(yaml, "scenario.yaml", agent);
    } catch (const ConfigError& e) {
        if (e.key() != key) return ::testing::AssertionFailure() << "key '" << e.key() << "' in: " << e.what();
        if (line > 0 && e.line() != line)
            return ::testing::AssertionFailure() << "line " << e.line() << " in: " << e.what();
        if (std::string(e.what()).find(needle) == std::string::npos) {
            return ::testing::AssertionFailure() << "'" << e.what() << "' lacks '" << needle << "'";
        }
        if (std::string(e.what()).find("scenario.yaml") == std::string::npos) {
            return ::testing::AssertionFailure() << "no file name in: " << e.what();
        }
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "no error";
}

TEST(ControllerConfig, FullSection) {
    const auto cfg = parse_controller_config(R"(
controller:
  preset: size1m
  sizes: {classes: 8}
  observation: {dim: 64, image: {width: 32, height: 16, channels: 3, depth: 8}}
  actions: {discrete: 18, continuous: 2}
  precision: int8
  temperature: 0.5
  stop_threshold: 0.7
  strict: true
  greedy: true
  latent_mode: true
  noop_action: 3
  value: true
  seed: 99
  init_seed: 5
)",
                                             "scenario.yaml");
    EXPECT_EQ(cfg.hparams.deter, 512);
    EXPECT_EQ(cfg.hparams.classes, 8);
    EXPECT_EQ(cfg.hparams.obs_dim, 64);
    EXPECT_EQ(cfg.hparams.image_width, 32);
    EXPECT_EQ(cfg.hparams.cnn_depth, 8);
    EXPECT_EQ(cfg.hparams.discrete_actions, 18);
    EXPECT_EQ(cfg.hparams.continuous_actions, 2);
    EXPECT_EQ(cfg.model.precision, Precision::int8);
    EXPECT_FLOAT_EQ(cfg.options.temperature, 0.5f);
    EXPECT_FLOAT_EQ(cfg.options.stop_threshold, 0.7f);
    EXPECT_TRUE(cfg.options.strict);
    EXPECT_TRUE(cfg.options.greedy);
    EXPECT_TRUE(cfg.options.latent_mode);
    EXPECT_TRUE(cfg.options.compute_value);
    EXPECT_EQ(cfg.options.noop_action, 3);
    EXPECT_EQ(cfg.options.seed, 99u);
    EXPECT_EQ(cfg.init_seed, 5u);
    EXPECT_TRUE(cfg.weights_path.empty());
    const auto model = load_model(cfg);
    EXPECT_EQ(model->precision(), Precision::int8);
    EXPECT_EQ(model->hparams(), cfg.hparams);
}

TEST(ControllerConfig, AnAgentsOwnKeysGoOnTopOfTheSection) {
    const std::string yaml = "controller:\n  preset: tiny\n  observation: {dim: 8}\n  actions: {discrete: 4}\n"
                             "  temperature: 0.5\n"
                             "agents:\n  - id: a0\n  - id: a1\n    controller: {preset: size1m, precision: int8}\n"
                             "  - id: a2\n    controller: {kind: learned, actions: {discrete: 6}}\n";
    const ControllerConfig a0 = parse_controller_config(yaml, "scenario.yaml", "a0");
    EXPECT_EQ(a0.preset, "tiny");
    EXPECT_EQ(a0.model.precision, Precision::fp32);
    const ControllerConfig a1 = parse_controller_config(yaml, "scenario.yaml", "a1");
    EXPECT_EQ(a1.preset, "size1m");
    EXPECT_EQ(a1.hparams.deter, hparams_preset("size1m").deter);
    EXPECT_EQ(a1.hparams.obs_dim, 8);  // a preset keeps the section's observation and action sizes
    EXPECT_EQ(a1.hparams.discrete_actions, 4);
    EXPECT_EQ(a1.model.precision, Precision::int8);
    EXPECT_FLOAT_EQ(a1.options.temperature, 0.5f);
    const ControllerConfig a2 = parse_controller_config(yaml, "scenario.yaml", "a2");
    EXPECT_EQ(a2.hparams.discrete_actions, 6);
    EXPECT_EQ(a2.hparams.deter, hparams_preset("tiny").deter);
    EXPECT_TRUE(config_error("agents:\n  - id: a\n    controller: {preset: tiny, observation: {dim: 2}, actions: "
                             "{discrete: 2}, kind: neural}\n",
                             "agents[0].controller.kind", 3, "unknown value 'neural'", "a"));
}

// An image without `depth` gets the preset's encoder depth (the paper's table: 32 for size50m, 64 for size200m), also
// when `sizes` overrides some of the preset's sizes.
TEST(ControllerConfig, ImageDepthDefaultsToThePresets) {
    const std::string rest =
        "  observation: {dim: 8, image: {width: 32, height: 32, channels: 3}}\n"
        "  actions: {discrete: 4}\n";
    for (const auto& [preset, depth] :
         {std::pair{"size50m", 32}, std::pair{"size200m", 64}, std::pair{"size800m", 192}, std::pair{"tiny", 4}}) {
        const auto cfg =
            parse_controller_config("controller:\n  preset: " + std::string(preset) + "\n" + rest, "s.yaml");
        EXPECT_EQ(cfg.hparams.cnn_depth, depth) << preset;
        EXPECT_EQ(cfg.hparams.cnn_depth, preset_cnn_depth(preset));
    }
    EXPECT_EQ(parse_controller_config("controller:\n" + rest, "s.yaml").hparams.cnn_depth, 4) << "tiny by default";
    const auto custom =
        parse_controller_config("controller:\n  preset: size200m\n  sizes: {deter: 4096}\n" + rest, "s.yaml");
    EXPECT_EQ(custom.preset, "custom");
    EXPECT_EQ(custom.hparams.cnn_depth, 64);
}

TEST(ControllerConfig, Errors) {
    const std::string env = "  observation: {dim: 8}\n  actions: {discrete: 4}\n";
    EXPECT_TRUE(config_error("agents: []\n", "controller", 0, "missing section"));
    EXPECT_TRUE(config_error("controler: {}\n", "controler", 1, "unknown section"));
    EXPECT_TRUE(config_error("controller:\n  preset: size7m\n" + env, "controller.preset", 2, "unknown preset"));
    EXPECT_TRUE(config_error("controller:\n" + env + "  precision: fp16\n", "controller.precision", 4, "int8"));
    EXPECT_TRUE(config_error("controller:\n" + env + "  temperature: -1\n", "controller.temperature", 4, "positive"));
    EXPECT_TRUE(
        config_error("controller:\n" + env + "  stop_treshold: 0.5\n", "controller.stop_treshold", 4, "unknown key"));
    EXPECT_TRUE(config_error("controller:\n  actions: {discrete: 4}\n", "controller", 0, "missing 'observation'"));
    EXPECT_TRUE(config_error("controller:\n" + env + "  sizes:\n    blocks: 7\n", "controller.sizes.blocks", 5,
                             "divide deter"));
    EXPECT_TRUE(config_error("controller:\n  observation: {dim: 8}\n  actions: {discrete: 0}\n",
                             "controller.actions.discrete", 3, "discrete actions, continuous actions or both"));
    EXPECT_TRUE(config_error("controller:\n" + env + "  noop_action: 4\n", "controller.noop_action", 4, "range"));
    EXPECT_TRUE(config_error("controller:\n" + env + "  weights: missing.safetensors\n", "controller.weights", 4,
                             "does not exist"));
    EXPECT_TRUE(config_error(
        "controller:\n  observation: {dim: 8, image: {width: 30, height: 16, channels: 3}}\n  actions: {discrete: 4}\n",
        "controller.observation.image.width", 2, "multiple of 16"));
}

TEST(ControllerConfig, WeightsRelativeToTheFile) {
    TempDir dir("config");
    HyperParams hp = hparams_preset("tiny");
    hp.obs_dim = 8;
    hp.discrete_actions = 4;
    Weights::random(hp, 77).save(dir.file("w.safetensors"));
    {
        std::ofstream(dir.file("scenario.yaml")) << "controller:\n  preset: tiny\n  observation: {dim: 8}\n"
                                                    "  actions: {discrete: 4}\n  weights: w.safetensors\n"
                                                    "  precision: bf16\n";
    }
    const auto cfg = load_controller_config(dir.file("scenario.yaml"));
    EXPECT_EQ(cfg.weights_path, dir.file("w.safetensors"));
    const auto model = load_model(cfg);
    EXPECT_EQ(model->precision(), Precision::bf16);
    // Sizes that disagree with the file are refused, naming the metadata key.
    {
        std::ofstream(dir.file("scenario.yaml")) << "controller:\n  preset: tiny\n  observation: {dim: 9}\n"
                                                    "  actions: {discrete: 4}\n  weights: w.safetensors\n";
    }
    try {
        (void)load_model(load_controller_config(dir.file("scenario.yaml")));
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("i2a.obs_dim"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace i2a::controller::test
