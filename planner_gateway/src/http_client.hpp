// A minimal blocking HTTP POST over libcurl, private to the planner gateway.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace i2a::planner {

struct HttpRequest {
    std::string url;
    std::vector<std::string> headers;  ///< "Name: value" lines
    std::string body;
    std::chrono::milliseconds timeout{20000};
    std::chrono::milliseconds connect_timeout{5000};
    std::size_t max_reply_bytes = 256 * 1024;
    const std::atomic<bool>* cancel = nullptr;  ///< aborts the transfer when it becomes true
};

struct HttpResponse {
    enum class Outcome { Ok, Timeout, Connection, TooLarge, Truncated, Cancelled };
    Outcome outcome = Outcome::Ok;
    int status = 0;  ///< HTTP status when a reply arrived
    std::string body;
    std::string retry_after;  ///< the Retry-After header, when present
    std::string error;        ///< libcurl's description when outcome != Ok
};

/// One reusable connection (keep-alive). Not thread-safe: use one per thread.
class HttpClient {
public:
    HttpClient();
    ~HttpClient();
    HttpClient(const HttpClient&) = delete;
    HttpClient& operator=(const HttpClient&) = delete;

    /// Never throws for network failures: they are reported in the outcome.
    HttpResponse post(const HttpRequest& request);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace i2a::planner
