// Shared by the fault tests: the domain of a vendor (210, 211), the latest i2a/status
// heartbeat of an agent, and what the `i2a` processes of a run print.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <optional>
#include <regex>
#include <string>

#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/middleware/qos.hpp"
#include "i2a/msg/messages.hpp"
#include "i2a_test/cli_checks.hpp"
#include "i2a_test/cli_process.hpp"
#include "i2a_test/temp_dir.hpp"
#include "test_support.hpp"  // tests/agent: the vendor under test, eventually()

namespace i2a::faults::testing {

using namespace std::chrono_literals;
using test_support::CliProcess;
using TempDir = ::i2a::test_support::TempDir;

using agent::testing::eventually;
using agent::testing::vendor;

/// The domain of the fault tests of a vendor: 210 (Fast DDS) or 211 (Cyclone DDS). The fault
/// tests hold one ctest resource lock, so they never run at the same time as each other; the
/// other tests' domains are below 210 or above 211. `slot` names the test, for the reader.
inline int domain(int /*slot*/) { return vendor() == "cyclonedds" ? 211 : 210; }

/// The newest i2a/status heartbeat of each agent, read on a participant of the test's own.
class StatusWatch {
  public:
    explicit StatusWatch(int domain_id)
        : participant_(transport(domain_id)),
          reader_(participant_.create_reader<msg::AgentStatus>(mw::default_qos(mw::MessageKind::Status))) {}

    /// The newest heartbeat of `agent` heard so far (drains what arrived).
    std::optional<msg::AgentStatus> latest(const std::string& agent) {
        while (auto s = reader_.take_one()) latest_[s->agent_id] = *s;
        const auto it = latest_.find(agent);
        if (it == latest_.end()) return std::nullopt;
        return it->second;
    }
    /// A counter of the newest heartbeat of `agent` (-1 when none was heard or it has no such counter).
    std::int64_t counter(const std::string& agent, const std::string& name) {
        const auto s = latest(agent);
        if (!s) return -1;
        for (const msg::Counter& c : s->counters) {
            if (c.name == name) return c.value;
        }
        return -1;
    }
    /// A counter of the first heartbeat of `agent` stamped after this call (-1 when none came in 30 s).
    std::int64_t fresh_counter(const std::string& agent, const std::string& name) {
        const std::int64_t now =
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count();
        const bool heard = eventually([&] {
            const auto s = latest(agent);
            return s && s->stamp_ns > now;
        });
        return heard ? counter(agent, name) : -1;
    }
    std::int64_t step(const std::string& agent) {
        const auto s = latest(agent);
        return s ? static_cast<std::int64_t>(s->step) : -1;
    }

  private:
    static mw::TransportConfig transport(int domain_id) {
        mw::TransportConfig t;
        t.vendor = vendor();
        t.domain_id = domain_id;
        return t;
    }
    mw::Participant participant_;
    mw::Reader<msg::AgentStatus> reader_;
    std::map<std::string, msg::AgentStatus> latest_;
};

using test_support::exit_code;
using test_support::progress_steps;
using test_support::report;

}  // namespace i2a::faults::testing
