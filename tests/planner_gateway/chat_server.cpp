#include "chat_server.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace i2a::planner::testing {

ChatServer::ChatServer() : server_(std::make_unique<httplib::Server>()) {
    default_.content = R"({"emit": false, "instruction": "wait", "reasoning": "", "plan": "wait", "confidence": 1.0})";
    server_->Post("/v1/chat/completions", [this](const httplib::Request& req, httplib::Response& res) {
        RecordedRequest rec;
        rec.path = req.path;
        rec.body = req.body;
        rec.authorization = req.get_header_value("Authorization");
        for (const auto& [k, v] : req.headers) rec.headers[k] = v;
        Reply reply;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            requests_.push_back(rec);
            changed_.notify_all();
        }
        reply = take(req.body);
        {
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait_for(lock, reply.delay, [this] { return stopping_; });
            if (reply.hold) changed_.wait(lock, [this] { return released_ || stopping_; });
        }
        std::string body = reply.body.empty() ? completion(reply.content, reply.finish_reason, reply.refusal) : reply.body;
        if (reply.echo_authorization) body += " (you sent: " + rec.authorization + ")";
        res.status = reply.status;
        for (const auto& [k, v] : reply.headers) res.set_header(k, v);
        if (reply.cut_body) {
            const std::size_t half = body.size() / 2;
            res.set_content_provider(body.size(), "application/json",
                                     [body, half](std::size_t offset, std::size_t, httplib::DataSink& sink) {
                                         if (offset < half) sink.write(body.data() + offset, half - offset);
                                         return offset < half;  // false on the next call: the connection drops
                                     });
            return;
        }
        res.set_content(body, "application/json");
    });
    // Real inference servers answer with TCP_NODELAY; without it, Nagle and delayed ACKs add ~40 ms.
    server_->set_tcp_nodelay(true);
    port_ = server_->bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("test chat server: cannot bind a loopback port");
    thread_ = std::thread([this] { server_->listen_after_bind(); });
    // stop() before the accept loop runs would be lost and the destructor would wait forever.
    for (int i = 0; i < 10000 && !server_->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

ChatServer::~ChatServer() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        changed_.notify_all();
    }
    server_->stop();
    if (thread_.joinable()) thread_.join();
}

std::string ChatServer::base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

void ChatServer::push(Reply reply) {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(reply));
}

void ChatServer::set_default(Reply reply) {
    std::lock_guard<std::mutex> lock(mutex_);
    default_ = std::move(reply);
}

void ChatServer::release() {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
    changed_.notify_all();
}

Reply ChatServer::take(const std::string& body) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        if (it->when_body_contains.empty() || body.find(it->when_body_contains) != std::string::npos) {
            Reply r = std::move(*it);
            queue_.erase(it);
            return r;
        }
    }
    return default_;
}

std::vector<RecordedRequest> ChatServer::requests() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
}

std::size_t ChatServer::request_count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_.size();
}

bool ChatServer::wait_for_requests(std::size_t n, std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return requests_.size() >= n; });
}

std::string ChatServer::completion(const std::string& content, const std::string& finish_reason,
                                   const std::optional<std::string>& refusal) {
    nlohmann::json message = {{"role", "assistant"}, {"content", content}};
    if (refusal) {
        message["refusal"] = *refusal;
        message["content"] = nullptr;
    }
    nlohmann::json body = {{"id", "chatcmpl-test"},
                           {"object", "chat.completion"},
                           {"model", "test-model"},
                           {"choices", {{{"index", 0}, {"message", message}, {"finish_reason", finish_reason}}}}};
    return body.dump();
}

int ChatServer::unused_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) throw std::runtime_error("socket failed");
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    socklen_t len = sizeof addr;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
        ::close(fd);
        throw std::runtime_error("bind failed");
    }
    ::close(fd);  // nothing listens on it now: connecting is refused
    return ntohs(addr.sin_port);
}

}  // namespace i2a::planner::testing
