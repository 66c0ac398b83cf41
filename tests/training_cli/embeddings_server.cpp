#include "embeddings_server.hpp"

#include <httplib.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "i2a/controller/language_encoder.hpp"

namespace i2a::testing {

EmbeddingsServer::EmbeddingsServer(std::size_t dim) : dim_(dim), server_(std::make_unique<httplib::Server>()) {
    server_->Post("/v1/embeddings", [this](const httplib::Request& req, httplib::Response& res) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            bodies_.push_back(req.body);
        }
        const nlohmann::json in = nlohmann::json::parse(req.body, nullptr, false);
        const std::string text =
            in.is_object() && in.contains("input") && in["input"].is_string() ? in["input"].get<std::string>() : "";
        std::vector<float> v = vector_for(text);
        const Mode m = mode_.load();
        if (m == Mode::wrong_dim) v.pop_back();
        nlohmann::json data = nlohmann::json::array();
        nlohmann::json e = v;
        if (m == Mode::not_finite) e[0] = "nan";
        data.push_back({{"object", "embedding"}, {"index", 0}, {"embedding", e}});
        nlohmann::json out{{"object", "list"},
                           {"data", data},
                           {"model", in.value("model", "")},
                           {"usage", {{"prompt_tokens", 3}, {"total_tokens", 3}}}};
        switch (m) {
            case Mode::not_json:
                res.set_content("<html>gateway error</html>", "text/html");
                return;
            case Mode::server_error:
                res.status = 503;
                res.set_content(R"({"error": {"message": "model is loading"}})", "application/json");
                return;
            case Mode::no_data:
                res.set_content(R"({"object": "list", "data": []})", "application/json");
                return;
            default:
                res.set_content(out.dump(), "application/json");
        }
    });
    server_->set_tcp_nodelay(true);
    port_ = server_->bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("test embeddings server: cannot bind a loopback port");
    thread_ = std::thread([this] { server_->listen_after_bind(); });
    for (int i = 0; i < 10000 && !server_->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

EmbeddingsServer::~EmbeddingsServer() {
    server_->stop();
    if (thread_.joinable()) thread_.join();
}

std::string EmbeddingsServer::base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

std::vector<std::string> EmbeddingsServer::bodies() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return bodies_;
}

std::vector<float> EmbeddingsServer::vector_for(const std::string& text) const {
    std::vector<float> v(dim_, 0.0f);
    controller::HashingEncoder h(dim_);
    if (!h.encode(text.empty() ? "empty" : text, v.data()).ok()) v.assign(dim_, 1.0f);
    for (float& x : v) x *= 3.0f;
    return v;
}

}  // namespace i2a::testing
