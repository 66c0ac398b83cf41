#include "http_client.hpp"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <mutex>

#include "i2a/core/error.hpp"

namespace i2a::planner {

namespace {

void global_init() {
    static std::once_flag once;
    std::call_once(once, [] {
        // Process-wide and not thread-safe in libcurl, hence once, before the first handle.
        if (curl_global_init(CURL_GLOBAL_DEFAULT) != CURLE_OK) throw Error("libcurl: global initialisation failed");
    });
}

struct Transfer {
    HttpResponse* response;
    std::size_t max_bytes;
    bool too_large = false;
    const std::atomic<bool>* cancel;
};

std::size_t on_body(char* data, std::size_t size, std::size_t count, void* user) {
    auto* t = static_cast<Transfer*>(user);
    const std::size_t n = size * count;
    if (t->response->body.size() + n > t->max_bytes) {
        t->too_large = true;
        return 0;  // makes libcurl abort with CURLE_WRITE_ERROR: the rest is never read
    }
    t->response->body.append(data, n);
    return n;
}

std::size_t on_header(char* data, std::size_t size, std::size_t count, void* user) {
    auto* t = static_cast<Transfer*>(user);
    const std::size_t n = size * count;
    std::string line(data, n);
    const std::string name = "retry-after:";
    if (line.size() > name.size()) {
        std::string head = line.substr(0, name.size());
        std::transform(head.begin(), head.end(), head.begin(), [](unsigned char c) { return std::tolower(c); });
        if (head == name) {
            std::string value = line.substr(name.size());
            const auto first = value.find_first_not_of(" \t");
            const auto last = value.find_last_not_of(" \t\r\n");
            t->response->retry_after = first == std::string::npos ? "" : value.substr(first, last - first + 1);
        }
    }
    return n;
}

int on_progress(void* user, curl_off_t, curl_off_t, curl_off_t, curl_off_t) {
    const auto* t = static_cast<Transfer*>(user);
    return t->cancel != nullptr && t->cancel->load() ? 1 : 0;
}

struct CurlDeleter {
    void operator()(CURL* c) const noexcept { curl_easy_cleanup(c); }
};
struct SlistDeleter {
    void operator()(curl_slist* s) const noexcept { curl_slist_free_all(s); }
};

}  // namespace

struct HttpClient::Impl {
    std::unique_ptr<CURL, CurlDeleter> handle;
};

HttpClient::HttpClient() : impl_(std::make_unique<Impl>()) {
    global_init();
    impl_->handle.reset(curl_easy_init());
    if (!impl_->handle) throw Error("libcurl: cannot create a handle");
}

HttpClient::~HttpClient() = default;

HttpResponse HttpClient::post(const HttpRequest& request) {
    HttpResponse response;
    CURL* c = impl_->handle.get();
    curl_easy_reset(c);
    Transfer transfer{&response, request.max_reply_bytes, false, request.cancel};
    std::unique_ptr<curl_slist, SlistDeleter> headers;
    for (const std::string& h : request.headers) {
        curl_slist* next = curl_slist_append(headers.get(), h.c_str());
        if (next == nullptr) {
            response.outcome = HttpResponse::Outcome::Connection;
            response.error = "out of memory building request headers";
            return response;
        }
        (void)headers.release();
        headers.reset(next);
    }
    char errbuf[CURL_ERROR_SIZE] = {0};
    curl_easy_setopt(c, CURLOPT_URL, request.url.c_str());
    curl_easy_setopt(c, CURLOPT_POST, 1L);
    curl_easy_setopt(c, CURLOPT_POSTFIELDS, request.body.data());
    curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(request.body.size()));
    curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers.get());
    curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, static_cast<long>(request.timeout.count()));
    curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS, static_cast<long>(request.connect_timeout.count()));
    curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);  // worker threads: no SIGALRM-based timeouts
    curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, on_body);
    curl_easy_setopt(c, CURLOPT_WRITEDATA, &transfer);
    curl_easy_setopt(c, CURLOPT_HEADERFUNCTION, on_header);
    curl_easy_setopt(c, CURLOPT_HEADERDATA, &transfer);
    curl_easy_setopt(c, CURLOPT_XFERINFOFUNCTION, on_progress);
    curl_easy_setopt(c, CURLOPT_XFERINFODATA, &transfer);
    curl_easy_setopt(c, CURLOPT_NOPROGRESS, 0L);
    curl_easy_setopt(c, CURLOPT_ERRORBUFFER, errbuf);
    curl_easy_setopt(c, CURLOPT_ACCEPT_ENCODING, "");  // whatever libcurl can decode
    // Refuse to follow redirects: a redirect would resend the Authorization header elsewhere.
    curl_easy_setopt(c, CURLOPT_FOLLOWLOCATION, 0L);

    const CURLcode rc = curl_easy_perform(c);
    long status = 0;
    curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &status);
    response.status = static_cast<int>(status);
    if (rc == CURLE_OK) return response;

    response.error = errbuf[0] != '\0' ? std::string(errbuf) : std::string(curl_easy_strerror(rc));
    while (!response.error.empty() && (response.error.back() == '\n' || response.error.back() == '\r')) {
        response.error.pop_back();
    }
    if (transfer.too_large) {
        response.outcome = HttpResponse::Outcome::TooLarge;
        response.error = "reply larger than " + std::to_string(request.max_reply_bytes) + " bytes";
    } else if (rc == CURLE_OPERATION_TIMEDOUT) {
        response.outcome = HttpResponse::Outcome::Timeout;
    } else if (rc == CURLE_ABORTED_BY_CALLBACK) {
        response.outcome = HttpResponse::Outcome::Cancelled;
    } else if (rc == CURLE_PARTIAL_FILE) {
        response.outcome = HttpResponse::Outcome::Truncated;
    } else {
        response.outcome = HttpResponse::Outcome::Connection;
    }
    return response;
}

}  // namespace i2a::planner
