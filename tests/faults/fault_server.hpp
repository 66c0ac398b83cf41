// A misbehaving chat-completions endpoint on loopback for reliability tests: its fault is switched
// while it runs (ok, slow, hang, 5xx, 429 with Retry-After, a garbage body, truncated JSON, a
// refusal, a dropped connection), and it counts the requests that met each fault.
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace httplib {
class Server;
}

namespace i2a::faults {

enum class Fault : std::size_t {
    Ok,           ///< a valid reply whose instruction is FaultServerOptions::instruction
    Slow,         ///< the same after FaultServerOptions::slow_delay
    Hang,         ///< no answer until the fault is switched to another one (or the server stops)
    ServerError,  ///< 503 with a JSON error body
    RateLimited,  ///< 429 with `Retry-After: FaultServerOptions::retry_after_s`
    Garbage,      ///< 200 with an HTML page for a body
    Truncated,    ///< 200 announcing the full length, sending half, then closing the connection
    Refusal,      ///< 200 whose assistant message is a refusal
    Reset,        ///< the connection is reset (TCP RST) without a byte of reply
};
inline constexpr std::size_t fault_count = 9;

/// "ok", "slow", "hang", "http_503", "rate_limited", "garbage", "truncated", "refusal", "reset".
const char* to_string(Fault fault) noexcept;

struct FaultServerOptions {
    std::string instruction = "go to the goal";
    std::chrono::milliseconds slow_delay{1500};
    int retry_after_s = 1;
};

class FaultServer {
  public:
    explicit FaultServer(FaultServerOptions options = {});
    /// Releases hung requests and joins the server thread.
    ~FaultServer();
    FaultServer(const FaultServer&) = delete;
    FaultServer& operator=(const FaultServer&) = delete;

    /// "http://127.0.0.1:<port>/v1"
    std::string base_url() const;

    /// Every request from now on meets `fault`; leaving Hang answers the held requests with the new one.
    void set(Fault fault);
    Fault fault() const;

    std::size_t requests() const;
    /// Requests that arrived while `fault` was set.
    std::size_t requests_in(Fault fault) const;
    /// Blocks until `requests_in(fault) >= n` (false after `timeout`).
    bool wait_for(Fault fault, std::size_t n, std::chrono::milliseconds timeout) const;

  private:
    FaultServerOptions options_;
    std::unique_ptr<httplib::Server> server_;
    std::thread thread_;
    int port_ = 0;
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    Fault fault_ = Fault::Ok;
    std::array<std::size_t, fault_count> counts_{};
    bool stopping_ = false;
};

}  // namespace i2a::faults
