#include "fault_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace i2a::faults {

namespace {

std::string completion(const nlohmann::json& message) {
    return nlohmann::json{{"id", "chatcmpl-fault"},
                          {"object", "chat.completion"},
                          {"model", "fault-model"},
                          {"choices", {{{"index", 0}, {"message", message}, {"finish_reason", "stop"}}}},
                          {"usage", {{"prompt_tokens", 100}, {"completion_tokens", 20}}}}
        .dump();
}

// Resets the connection a request came on: finds its socket by the peer's port, turns lingering
// off and replaces the descriptor with /dev/null (dup2 closes the socket, which sends a TCP RST).
// The server then writes its reply into /dev/null and closes that; the client sees a reset.
void reset_connection(int local_port, int peer_port) {
    const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null_fd < 0) return;
    for (int fd = 0; fd < 4096; ++fd) {
        sockaddr_in peer{};
        socklen_t len = sizeof peer;
        if (::getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &len) != 0 || peer.sin_family != AF_INET) continue;
        if (ntohs(peer.sin_port) != peer_port || peer.sin_addr.s_addr != htonl(INADDR_LOOPBACK)) continue;
        sockaddr_in local{};
        len = sizeof local;
        if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &len) != 0 || ntohs(local.sin_port) != local_port) {
            continue;
        }
        const linger hard{1, 0};
        ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &hard, sizeof hard);
        ::dup2(null_fd, fd);
        break;
    }
    ::close(null_fd);
}

}  // namespace

const char* to_string(Fault fault) noexcept {
    switch (fault) {
        case Fault::Ok:
            return "ok";
        case Fault::Slow:
            return "slow";
        case Fault::Hang:
            return "hang";
        case Fault::ServerError:
            return "http_503";
        case Fault::RateLimited:
            return "rate_limited";
        case Fault::Garbage:
            return "garbage";
        case Fault::Truncated:
            return "truncated";
        case Fault::Refusal:
            return "refusal";
        case Fault::Reset:
            return "reset";
    }
    return "unknown";
}

FaultServer::FaultServer(FaultServerOptions options)
    : options_(std::move(options)), server_(std::make_unique<httplib::Server>()) {
    server_->Post("/v1/chat/completions", [this](const httplib::Request& req, httplib::Response& res) {
        Fault fault;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            fault = fault_;
            ++counts_[static_cast<std::size_t>(fault)];
            changed_.notify_all();
            if (fault == Fault::Slow) {
                changed_.wait_for(lock, options_.slow_delay, [this] { return stopping_; });
            } else if (fault == Fault::Hang) {
                changed_.wait(lock, [this] { return stopping_ || fault_ != Fault::Hang; });
                fault = fault_ == Fault::Hang ? Fault::Ok : fault_;  // answered as the fault now set
            }
        }
        const std::string ok_content = nlohmann::json{
            {"emit", true},
            {"instruction", options_.instruction},
            {"reasoning", "the goal is ahead"},
            {"plan", options_.instruction},
            {"confidence", 0.9}}.dump();
        switch (fault) {
            case Fault::Ok:
            case Fault::Slow:
            case Fault::Hang:
                res.set_content(completion({{"role", "assistant"}, {"content", ok_content}}), "application/json");
                return;
            case Fault::ServerError:
                res.status = 503;
                res.set_content(R"({"error": {"message": "model overloaded", "type": "server_error"}})",
                                "application/json");
                return;
            case Fault::RateLimited:
                res.status = 429;
                res.set_header("Retry-After", std::to_string(options_.retry_after_s));
                res.set_content(R"({"error": {"message": "rate limit reached", "type": "rate_limit"}})",
                                "application/json");
                return;
            case Fault::Garbage:
                res.set_content("<html><body><h1>502 Bad Gateway</h1></body></html>", "text/html");
                return;
            case Fault::Refusal:
                res.set_content(completion({{"role", "assistant"},
                                            {"content", nullptr},
                                            {"refusal", "I can't help with controlling this agent."}}),
                                "application/json");
                return;
            case Fault::Truncated: {
                const std::string body = completion({{"role", "assistant"}, {"content", ok_content}});
                const std::size_t half = body.size() / 2;
                res.set_content_provider(body.size(), "application/json",
                                         [body, half](std::size_t offset, std::size_t, httplib::DataSink& sink) {
                                             if (offset < half) sink.write(body.data() + offset, half - offset);
                                             return offset < half;  // false next: the connection drops
                                         });
                return;
            }
            case Fault::Reset:
                reset_connection(port_, req.remote_port);
                res.status = 500;
                return;
        }
    });
    server_->set_tcp_nodelay(true);
    port_ = server_->bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("fault server: cannot bind a loopback port");
    thread_ = std::thread([this] { server_->listen_after_bind(); });
    // stop() before the accept loop runs would be lost and the destructor would wait forever.
    for (int i = 0; i < 10000 && !server_->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

FaultServer::~FaultServer() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        changed_.notify_all();
    }
    server_->stop();
    if (thread_.joinable()) thread_.join();
}

std::string FaultServer::base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

void FaultServer::set(Fault fault) {
    std::lock_guard<std::mutex> lock(mutex_);
    fault_ = fault;
    changed_.notify_all();
}

Fault FaultServer::fault() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return fault_;
}

std::size_t FaultServer::requests() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t sum = 0;
    for (std::size_t n : counts_) sum += n;
    return sum;
}

std::size_t FaultServer::requests_in(Fault fault) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_[static_cast<std::size_t>(fault)];
}

bool FaultServer::wait_for(Fault fault, std::size_t n, std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return counts_[static_cast<std::size_t>(fault)] >= n; });
}

}  // namespace i2a::faults
