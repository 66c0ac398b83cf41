// The OpenAI-compatible embeddings encoder (embeddings_encoder.hpp), over the planner's HTTP client.
#include "i2a/planner_gateway/embeddings_encoder.hpp"

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "http_client.hpp"
#include "i2a/controller/types.hpp"
#include "i2a/core/error.hpp"

namespace i2a::planner {

namespace {

std::string trim_slash(std::string s) {
    while (!s.empty() && s.back() == '/') s.pop_back();
    return s;
}

std::string excerpt(const std::string& body) {
    std::string s = body.substr(0, 160);
    for (char& c : s) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    return body.size() > 160 ? s + "..." : s;
}

}  // namespace

OpenAIEmbeddingsEncoder::OpenAIEmbeddingsEncoder(const controller::EncoderSpec& spec, std::size_t dim)
    : spec_(spec), dim_(dim), url_(trim_slash(spec.base_url) + "/embeddings") {
    auto fail = [&spec](const std::string& key, const std::string& msg) {
        throw ConfigError(spec.source_file, spec.line, "encoder." + key, msg);
    };
    if (spec.base_url.rfind("http://", 0) != 0 && spec.base_url.rfind("https://", 0) != 0) {
        fail("base_url", "must start with http:// or https:// (got '" + spec.base_url + "')");
    }
    if (spec.model.empty()) fail("model", "the openai encoder needs the embedding model's name");
    if (dim == 0 || dim > controller::Setpoint::kCapacity) {
        fail("dim", std::to_string(dim) + " is not in [1, " + std::to_string(controller::Setpoint::kCapacity) + "]");
    }
    if (spec.timeout_ms <= 0) fail("timeout", "must be positive");
    if (!spec.api_key_env.empty()) {
        const char* key = std::getenv(spec.api_key_env.c_str());
        if (key == nullptr || *key == '\0') fail("api_key_env", "the variable " + spec.api_key_env + " is not set");
        auth_ = std::string("Authorization: Bearer ") + key;
    }
    client_ = std::make_unique<HttpClient>();
}

OpenAIEmbeddingsEncoder::~OpenAIEmbeddingsEncoder() = default;

std::string OpenAIEmbeddingsEncoder::name() const { return "openai-embeddings " + spec_.model + " at " + url_; }

controller::EncoderIdentity OpenAIEmbeddingsEncoder::identity() const {
    return {"openai-embeddings", spec_.model, dim_, spec_.normalise ? "l2" : "none"};
}

std::size_t OpenAIEmbeddingsEncoder::calls() const noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return calls_;
}

controller::EncodeResult OpenAIEmbeddingsEncoder::encode(std::string_view text, float* out) noexcept {
    controller::EncodeResult r;
    try {
        HttpRequest req;
        req.url = url_;
        req.headers = {"Content-Type: application/json"};
        if (!auth_.empty()) req.headers.push_back(auth_);
        req.body =
            nlohmann::json{{"model", spec_.model}, {"input", std::string(text)}, {"encoding_format", "float"}}.dump();
        req.timeout = std::chrono::milliseconds(spec_.timeout_ms);
        req.connect_timeout = std::chrono::milliseconds(std::min(spec_.timeout_ms, 5000));
        req.max_reply_bytes = 64 * 1024 + dim_ * 32;
        HttpResponse resp;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            ++calls_;
            resp = client_->post(req);
        }
        const std::string where = url_ + ": ";
        if (resp.outcome != HttpResponse::Outcome::Ok) {
            r.error = where +
                      (resp.outcome == HttpResponse::Outcome::Timeout    ? "timed out: "
                       : resp.outcome == HttpResponse::Outcome::TooLarge ? "reply too large: "
                                                                         : "request failed: ") +
                      resp.error;
            return r;
        }
        if (resp.status < 200 || resp.status >= 300) {
            r.error = where + "HTTP " + std::to_string(resp.status) + ": " + excerpt(resp.body);
            return r;
        }
        const nlohmann::json j = nlohmann::json::parse(resp.body, nullptr, false);
        if (j.is_discarded()) {
            r.error = where + "the reply is not JSON: " + excerpt(resp.body);
            return r;
        }
        if (!j.is_object() || !j.contains("data") || !j["data"].is_array() || j["data"].empty() ||
            !j["data"][0].is_object() || !j["data"][0].contains("embedding") || !j["data"][0]["embedding"].is_array()) {
            r.error = where + "the reply has no data[0].embedding array: " + excerpt(resp.body);
            return r;
        }
        const nlohmann::json& e = j["data"][0]["embedding"];
        if (e.size() != dim_) {
            r.error = where + "data[0].embedding has " + std::to_string(e.size()) + " values; the encoder is set to " +
                      std::to_string(dim_) + " (the controller's embed_dim)";
            return r;
        }
        double norm = 0.0;
        for (std::size_t i = 0; i < dim_; ++i) {
            if (!e[i].is_number()) {
                r.error = where + "data[0].embedding[" + std::to_string(i) + "] is not a number";
                return r;
            }
            const double v = e[i].get<double>();
            if (!std::isfinite(v)) {
                r.error = where + "data[0].embedding[" + std::to_string(i) + "] is not finite";
                return r;
            }
            out[i] = static_cast<float>(v);
            norm += v * v;
        }
        if (spec_.normalise) {
            if (!(norm > 0.0)) {
                r.error = where + "data[0].embedding is all zeros and cannot be normalised";
                return r;
            }
            const float s = static_cast<float>(1.0 / std::sqrt(norm));
            for (std::size_t i = 0; i < dim_; ++i) out[i] *= s;
        }
    } catch (const std::exception& ex) {
        r.error = url_ + ": " + ex.what();
    }
    return r;
}

std::unique_ptr<controller::LanguageEncoder> make_language_encoder(const controller::EncoderSpec& spec,
                                                                   std::size_t embed_dim) {
    if (spec.dim != 0 && static_cast<std::size_t>(spec.dim) != embed_dim) {
        throw ConfigError(
            spec.source_file, spec.line, "encoder.dim",
            std::to_string(spec.dim) + " differs from the model's embed_dim " + std::to_string(embed_dim));
    }
    if (spec.kind == "hashing") return std::make_unique<controller::HashingEncoder>(embed_dim);
    if (spec.kind == "openai") return std::make_unique<OpenAIEmbeddingsEncoder>(spec, embed_dim);
    throw ConfigError(spec.source_file, spec.line, "encoder.kind",
                      "unknown encoder '" + spec.kind + "' (expected one of: hashing, openai)");
}

}  // namespace i2a::planner
