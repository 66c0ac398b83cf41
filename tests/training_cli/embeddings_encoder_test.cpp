// The openai embeddings encoder against a real loopback HTTP server: the request it sends, the vector it
// returns, every bad reply as a clear error, its identity in exported weights and the refusal of another
// encoder, and the `encoder:` key of a controller section.
#include "i2a/planner_gateway/embeddings_encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "embeddings_server.hpp"
#include "i2a/controller/config.hpp"
#include "i2a/controller/weights.hpp"
#include "i2a/core/error.hpp"

namespace i2a::planner {
namespace {

constexpr std::size_t kDim = 16;

controller::EncoderSpec spec_for(const testing::EmbeddingsServer& server) {
    controller::EncoderSpec s;
    s.kind = "openai";
    s.base_url = server.base_url();
    s.model = "test-minilm";
    s.timeout_ms = 5000;
    return s;
}

std::string encode_error(OpenAIEmbeddingsEncoder& enc) {
    std::vector<float> out(kDim);
    return enc.encode("pick up an onion", out.data()).error;
}

TEST(OpenAIEmbeddingsEncoder, PostsTheOpenAIRequestAndReturnsTheNormalisedVector) {
    testing::EmbeddingsServer server(kDim);
    OpenAIEmbeddingsEncoder enc(spec_for(server), kDim);
    std::vector<float> out(kDim);
    const auto r = enc.encode("pick up an onion", out.data());
    ASSERT_TRUE(r.ok()) << r.error;
    const auto bodies = server.bodies();
    ASSERT_EQ(bodies.size(), 1u);
    const auto body = nlohmann::json::parse(bodies[0]);
    EXPECT_EQ(body.at("model"), "test-minilm");
    EXPECT_EQ(body.at("input"), "pick up an onion");
    const std::vector<float> raw = server.vector_for("pick up an onion");
    double norm = 0.0;
    for (float v : raw) norm += static_cast<double>(v) * v;
    norm = std::sqrt(norm);
    ASSERT_GT(norm, 1.5);  // the server's vector is not unit length, so normalisation is visible
    for (std::size_t i = 0; i < kDim; ++i) EXPECT_NEAR(out[i], raw[i] / norm, 1e-6) << i;
    EXPECT_EQ(enc.identity(), (controller::EncoderIdentity{"openai-embeddings", "test-minilm", kDim, "l2"}));

    controller::EncoderSpec raw_spec = spec_for(server);
    raw_spec.normalise = false;
    OpenAIEmbeddingsEncoder as_is(raw_spec, kDim);
    ASSERT_TRUE(as_is.encode("pick up an onion", out.data()).ok());
    for (std::size_t i = 0; i < kDim; ++i) EXPECT_FLOAT_EQ(out[i], raw[i]);
    EXPECT_EQ(as_is.identity().normalisation, "none");
}

TEST(OpenAIEmbeddingsEncoder, BadRepliesAreErrorsNamingTheUrlAndTheFault) {
    testing::EmbeddingsServer server(kDim);
    OpenAIEmbeddingsEncoder enc(spec_for(server), kDim);
    ASSERT_EQ(encode_error(enc), "");  // the positive path on the same server and encoder first
    const std::string url = server.base_url() + "/embeddings";
    struct Case {
        testing::EmbeddingsServer::Mode mode;
        const char* says;
    };
    for (const Case& c :
         {Case{testing::EmbeddingsServer::Mode::wrong_dim, "data[0].embedding has 15 values; the encoder is set to 16"},
          Case{testing::EmbeddingsServer::Mode::not_json, "the reply is not JSON: <html>"},
          Case{testing::EmbeddingsServer::Mode::server_error,
               "HTTP 503: {\"error\": {\"message\": \"model is loading\"}}"},
          Case{testing::EmbeddingsServer::Mode::no_data, "no data[0].embedding array"},
          Case{testing::EmbeddingsServer::Mode::not_finite, "data[0].embedding[0] is not a number"}}) {
        server.set_mode(c.mode);
        const std::string e = encode_error(enc);
        EXPECT_NE(e.find(url), std::string::npos) << e;
        EXPECT_NE(e.find(c.says), std::string::npos) << e;
    }
    server.set_mode(testing::EmbeddingsServer::Mode::ok);
    EXPECT_EQ(encode_error(enc), "");  // the same encoder recovers
}

TEST(OpenAIEmbeddingsEncoder, AServerThatIsNotThereIsAnErrorNotAHang) {
    std::string url;
    {
        testing::EmbeddingsServer gone(kDim);
        url = gone.base_url();
        controller::EncoderSpec s = spec_for(gone);
        OpenAIEmbeddingsEncoder enc(s, kDim);
        ASSERT_EQ(encode_error(enc), "");
    }
    controller::EncoderSpec s;
    s.kind = "openai";
    s.base_url = url;
    s.model = "m";
    s.timeout_ms = 2000;
    OpenAIEmbeddingsEncoder enc(s, kDim);
    const std::string e = encode_error(enc);
    EXPECT_NE(e.find(url + "/embeddings: request failed"), std::string::npos) << e;
}

TEST(OpenAIEmbeddingsEncoder, BadSettingsAreConfigErrorsNamingTheKey) {
    controller::EncoderSpec s;
    s.kind = "openai";
    s.base_url = "ftp://x";
    s.model = "m";
    s.source_file = "scenario.yaml";
    s.line = 7;
    try {
        OpenAIEmbeddingsEncoder enc(s, kDim);
        FAIL() << "accepted ftp://";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("scenario.yaml:7: 'encoder.base_url'"), std::string::npos) << e.what();
    }
    s.base_url = "http://127.0.0.1:9/v1";
    s.api_key_env = "I2A_TEST_UNSET_EMBEDDINGS_KEY";
    EXPECT_THROW(OpenAIEmbeddingsEncoder(s, kDim), ConfigError);
    s.api_key_env.clear();
    s.dim = 32;
    try {
        (void)make_language_encoder(s, kDim);
        FAIL() << "accepted dim 32 for embed_dim 16";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("'encoder.dim': 32 differs from the model's embed_dim 16"),
                  std::string::npos)
            << e.what();
    }
}

controller::HyperParams tiny() {
    controller::HyperParams hp = controller::hparams_preset("tiny");
    hp.obs_dim = 4;
    hp.discrete_actions = 3;
    hp.embed_dim = static_cast<int>(kDim);
    return hp;
}

TEST(OpenAIEmbeddingsEncoder, WeightsRecordItAndRefuseTheHashingEncoder) {
    testing::EmbeddingsServer server(kDim);
    OpenAIEmbeddingsEncoder enc(spec_for(server), kDim);
    controller::Weights w = controller::Weights::random(tiny(), 3);
    controller::set_encoder_identity(w, enc.identity());
    const std::string path =
        (std::filesystem::temp_directory_path() / ("i2a_openai_enc_" + std::to_string(::getpid()) + ".safetensors"))
            .string();
    w.save(path);
    const controller::Weights back = controller::Weights::load(path, tiny());
    EXPECT_EQ(controller::encoder_identity(back), enc.identity());
    EXPECT_NO_THROW(controller::check_encoder(back, enc, path));
    controller::HashingEncoder hashing(kDim);
    try {
        controller::check_encoder(back, hashing, path);
        FAIL() << "hashing accepted for weights trained with the openai encoder";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("openai-embeddings/test-minilm"), std::string::npos) << m;
        EXPECT_NE(m.find("the kind differs"), std::string::npos) << m;
    }
    controller::EncoderSpec other = spec_for(server);
    other.model = "another-model";
    OpenAIEmbeddingsEncoder wrong_model(other, kDim);
    try {
        controller::check_encoder(back, wrong_model, path);
        FAIL() << "another model accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("the model differs"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

TEST(ControllerEncoderKey, IsReadFromYamlWithLineAndKeyErrors) {
    const auto cfg = controller::parse_controller_config(
        "controller:\n  observation: {dim: 4}\n  actions: {discrete: 3}\n  encoder: {kind: openai, base_url: "
        "'http://127.0.0.1:8000/v1', model: mini, normalise: false, "
        "timeout: 2s}\n",
        "s.yaml");
    EXPECT_EQ(cfg.encoder.kind, "openai");
    EXPECT_EQ(cfg.encoder.base_url, "http://127.0.0.1:8000/v1");
    EXPECT_EQ(cfg.encoder.model, "mini");
    EXPECT_FALSE(cfg.encoder.normalise);
    EXPECT_EQ(cfg.encoder.timeout_ms, 2000);
    EXPECT_EQ(controller::parse_controller_config(
                  "controller: {preset: tiny, observation: {dim: 4}, actions: {discrete: 3}}\n", "s.yaml")
                  .encoder.kind,
              "hashing");
    struct Bad {
        const char* yaml;
        const char* says;
    };
    for (const Bad& b :
         {Bad{"controller:\n  encoder: {kind: bert}\n", "s.yaml:2"},
          Bad{"controller:\n  encoder:\n    kind: openai\n    base_url: 'http://x/v1'\n", "needs 'model'"},
          Bad{"controller:\n  encoder: {kind: openai, model: m, base_url: 'x:1'}\n", "must start with http"},
          Bad{"controller:\n  encoder: {kind: hashing, model: m}\n", "only the openai encoder takes it"},
          Bad{"controller:\n  encoder: {kind: openai, model: m, base_url: 'http://x', tokens: 3}\n",
              "'controller.encoder.tokens': unknown key"}}) {
        try {
            (void)controller::parse_controller_config(
                std::string(b.yaml) + "  observation: {dim: 4}\n  actions: {discrete: 3}\n", "s.yaml");
            ADD_FAILURE() << "accepted: " << b.yaml;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(b.says), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace i2a::planner
