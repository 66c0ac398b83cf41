// i2a::planner — an instruction encoder that asks an OpenAI-compatible embeddings server (vLLM, Ollama,
// llama.cpp, ...): POST <base_url>/embeddings with {"model", "input"}, reply {"data": [{"embedding": [...]}]}.
// It lives beside the planner's HTTP client; no curl in this header.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <string>

#include "i2a/controller/config.hpp"
#include "i2a/controller/language_encoder.hpp"

namespace i2a::planner {

class HttpClient;

/// The openai encoder. Its identity is {"openai-embeddings", model, dim, "l2" or "none"}. encode() never throws:
/// a transport failure, an HTTP error status, a reply that is not JSON, has no embedding, has another length than
/// dim or a value that is not finite comes back as the EncodeResult's error, naming the URL. Thread-safe (one
/// connection, calls serialised).
class OpenAIEmbeddingsEncoder final : public controller::LanguageEncoder {
  public:
    /// Throws i2a::ConfigError (naming the spec's file and line) when the URL or model is missing, dim is 0 or
    /// larger than Setpoint::kCapacity, or api_key_env names a variable that is not set.
    OpenAIEmbeddingsEncoder(const controller::EncoderSpec& spec, std::size_t dim);
    ~OpenAIEmbeddingsEncoder() override;

    std::size_t dim() const noexcept override { return dim_; }
    std::string name() const override;
    controller::EncoderIdentity identity() const override;
    controller::EncodeResult encode(std::string_view text, float* out) noexcept override;

    /// Requests made so far.
    std::size_t calls() const noexcept;

  private:
    controller::EncoderSpec spec_;
    std::size_t dim_;
    std::string url_;
    std::string auth_;
    mutable std::mutex mutex_;
    std::unique_ptr<HttpClient> client_;
    std::size_t calls_ = 0;
};

/// The encoder `spec` describes, of `embed_dim` floats (the model's): the hashing encoder or the openai one.
/// Throws i2a::ConfigError naming the spec's file and line when its dim differs from `embed_dim` or it is invalid.
std::unique_ptr<controller::LanguageEncoder> make_language_encoder(const controller::EncoderSpec& spec,
                                                                   std::size_t embed_dim);

}  // namespace i2a::planner
