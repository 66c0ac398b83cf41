// The set of keys (agent ids) a reader accepts, shared by the backends. Private to the middleware.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace i2a::mw {

/// Sorted, duplicate-free keys; an empty filter accepts everything. Immutable after construction,
/// so lookups are thread-safe (they run on vendor threads too).
class KeyFilter {
public:
    KeyFilter() = default;
    explicit KeyFilter(std::vector<std::string> keys) : keys_(std::move(keys)) {
        std::sort(keys_.begin(), keys_.end());
        keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    }

    /// Whether the filter restricts anything.
    bool active() const noexcept { return !keys_.empty(); }

    /// Whether a sample of key `key` passes. Never allocates.
    bool accepts(std::string_view key) const noexcept {
        if (keys_.empty()) return true;
        const auto it = std::lower_bound(keys_.begin(), keys_.end(), key,
                                         [](const std::string& a, std::string_view b) { return a < b; });
        return it != keys_.end() && *it == key;
    }

private:
    std::vector<std::string> keys_;
};

/// The key of an XCDR1 (or XCDR2 @final) sample of a keyed i2a type, read from its serialised form
/// without deserialising anything: every keyed i2a type has its key, the string agent_id, first.
/// `data` starts at the 4-byte encapsulation header. Returns false when the bytes do not hold a
/// plain-CDR key (too short, parameter-list or unknown encapsulation, a length past the end).
inline bool read_cdr_key(const unsigned char* data, std::size_t size, std::string_view& key) noexcept {
    if (size < 8 || data[0] != 0) return false;
    // 0/1: CDR big/little endian; 6/7: XCDR2 plain big/little endian (a @final struct has no header).
    const unsigned kind = data[1];
    if (kind != 0 && kind != 1 && kind != 6 && kind != 7) return false;
    const bool little = (kind & 1u) != 0;
    const unsigned char* p = data + 4;
    const std::uint32_t length = little ? (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
                                           std::uint32_t{p[3]} << 24)
                                        : (std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8 | std::uint32_t{p[1]} << 16 |
                                           std::uint32_t{p[0]} << 24);
    if (length == 0 || length > size - 8) return false;
    const char* chars = reinterpret_cast<const char*>(p + 4);
    // The terminating NUL is part of the CDR length; a sender that omits it is tolerated.
    key = std::string_view(chars, chars[length - 1] == '\0' ? length - 1 : length);
    return true;
}

}  // namespace i2a::mw
