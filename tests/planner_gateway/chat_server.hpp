// A loopback chat-completions server for tests: scripted replies, injected latency, held replies
// and every failure a real endpoint shows; it records each request.
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace httplib {
class Server;
}

namespace i2a::planner::testing {

struct Reply {
    int status = 200;
    /// The whole body as sent; when empty, a chat-completions envelope around `content`.
    std::string body;
    std::string content;
    std::string finish_reason = "stop";
    std::optional<std::string> refusal;
    std::map<std::string, std::string> headers;  ///< e.g. {"Retry-After", "1"}
    std::chrono::milliseconds delay{0};          ///< wait before answering
    bool hold = false;      ///< wait until release() (after `delay`)
    bool cut_body = false;  ///< announce the full length, send half, close the connection
    bool echo_authorization = false;  ///< put the request's Authorization header in the body
    /// Only a request whose body contains this takes the reply (empty = any request).
    std::string when_body_contains;
};

struct RecordedRequest {
    std::string path;
    std::string body;
    std::string authorization;
    std::map<std::string, std::string> headers;
};

class ChatServer {
public:
    ChatServer();
    ~ChatServer();
    ChatServer(const ChatServer&) = delete;
    ChatServer& operator=(const ChatServer&) = delete;

    /// "http://127.0.0.1:<port>/v1"
    std::string base_url() const;
    int port() const noexcept { return port_; }

    /// Queues a reply; queued replies are used in order (first one that matches the request).
    void push(Reply reply);
    /// The reply used when no queued reply matches.
    void set_default(Reply reply);
    /// Opens held replies.
    void release();

    std::vector<RecordedRequest> requests() const;
    std::size_t request_count() const;
    /// Blocks until at least `n` requests arrived (false after `timeout`).
    bool wait_for_requests(std::size_t n, std::chrono::milliseconds timeout) const;

    /// A chat-completions body whose assistant content is `content`.
    static std::string completion(const std::string& content, const std::string& finish_reason = "stop",
                                  const std::optional<std::string>& refusal = std::nullopt);
    /// A loopback port nothing listens on (bound, then closed).
    static int unused_port();

private:
    Reply take(const std::string& body);

    std::unique_ptr<httplib::Server> server_;
    std::thread thread_;
    int port_ = 0;
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    std::vector<Reply> queue_;
    Reply default_;
    std::vector<RecordedRequest> requests_;
    bool released_ = false;
    bool stopping_ = false;
};

}  // namespace i2a::planner::testing
