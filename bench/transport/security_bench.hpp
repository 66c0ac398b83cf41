// i2a — what DDS Security costs: i2a ping-pong round trips with security off (the reference) and
// on, measured in one run, alternating between the two in blocks (`i2a bench security`).
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "i2a/middleware/security.hpp"

namespace i2a::bench {

struct SecurityBenchVendor {
    std::string vendor;
    mw::ParticipantSecurity ping;  ///< the secured ping participant's identity (in this process)
    std::string pong_config;       ///< a file with `transport.vendor` and the security: section
    std::string pong_identity;     ///< the secured pong's participant in it
};

struct SecurityBenchOptions {
    /// The `i2a` executable, started as both pongs (`i2a pong`, the secured one with --identity).
    std::string self_exe;
    std::vector<SecurityBenchVendor> vendors;
    std::size_t payload_bytes = 64;
    int count = 2000;  ///< timed round trips per path, in blocks of `block` alternating off / on
    int block = 100;
    int warmup = 100;  ///< untimed round trips per path first
    /// Security off on this domain, on on the next one (the governance must cover it).
    std::int32_t domain_id = 95;
};

/// The topics the benchmark uses (the permissions must grant them to both identities).
std::vector<std::string> security_bench_topics();

/// For each vendor: both pongs (off and on) as processes of their own, both pings here, blocks
/// alternating off, on, on, off, ... Returns {"rows": [{vendor, payload_bytes, off_median_us,
/// off_p99_us, on_median_us, on_p99_us, ratio (median over block pairs of on / off block medians),
/// ratio_of_medians}], ...}. Throws i2a::Error when a path fails.
nlohmann::json run_security_bench(const SecurityBenchOptions& options, std::ostream* progress);

/// The rows as an aligned text table.
std::string format_security_bench(const nlohmann::json& result);

}  // namespace i2a::bench
