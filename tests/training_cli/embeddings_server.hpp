// A loopback OpenAI-compatible embeddings server for tests (POST /v1/embeddings): answers each input with a
// vector derived from its text, or with the failure it is told to give; records every request body.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace httplib {
class Server;
}

namespace i2a::testing {

class EmbeddingsServer {
  public:
    enum class Mode { ok, wrong_dim, not_json, server_error, no_data, not_finite };

    /// Vectors of `dim` floats (before the client normalises them: the server's are scaled by 3).
    explicit EmbeddingsServer(std::size_t dim);
    ~EmbeddingsServer();
    EmbeddingsServer(const EmbeddingsServer&) = delete;
    EmbeddingsServer& operator=(const EmbeddingsServer&) = delete;

    /// "http://127.0.0.1:<port>/v1"
    std::string base_url() const;
    void set_mode(Mode m) { mode_ = m; }
    std::vector<std::string> bodies() const;
    /// The vector the server gives for `text` (unnormalised).
    std::vector<float> vector_for(const std::string& text) const;

  private:
    std::size_t dim_;
    std::atomic<Mode> mode_{Mode::ok};
    std::unique_ptr<httplib::Server> server_;
    std::thread thread_;
    int port_ = 0;
    mutable std::mutex mutex_;
    std::vector<std::string> bodies_;
};

}  // namespace i2a::testing
