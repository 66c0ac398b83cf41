// Two network namespaces joined by a veth pair (each end called i2a0, 10.77.0.1 in a and 10.77.0.2
// in b), removed with the pair at destruction: two "hosts" for tests. Making them needs
// CAP_SYS_ADMIN (root); made() says whether it worked. Needs child_process.hpp (i2a_bench_transport).
#pragma once

#include <unistd.h>

#include <string>

#include "child_process.hpp"

namespace i2a::test_support {

class NamespacePair {
  public:
    static constexpr const char* address_a = "10.77.0.1";
    static constexpr const char* address_b = "10.77.0.2";

    NamespacePair() {
        static int counter = 0;
        const std::string base = "i2a" + std::to_string(::getpid() % 1000000) + "n" + std::to_string(counter++);
        a_ = base + "a";
        b_ = base + "b";
        const std::string script =
            "set -e; ip netns add " + a_ + "; ip netns add " + b_ + "; ip link add " + a_ + " type veth peer name " +
            b_ + "; ip link set " + a_ + " netns " + a_ + "; ip link set " + b_ + " netns " + b_ + "; ip -n " + a_ +
            " link set " + a_ + " name i2a0; ip -n " + b_ + " link set " + b_ + " name i2a0; ip -n " + a_ +
            " addr add " + address_a + "/24 dev i2a0; ip -n " + b_ + " addr add " + address_b +
            "/24 dev i2a0; for n in " + a_ + " " + b_ + "; do ip -n $n link set i2a0 up; ip -n $n link set lo up; done";
        const bench::CapturedRun r = bench::run_captured(script);
        made_ = r.code == 0;
        error_ = r.out;
    }
    ~NamespacePair() { (void)bench::run_captured("ip netns del " + a_ + "; ip netns del " + b_); }
    NamespacePair(const NamespacePair&) = delete;
    NamespacePair& operator=(const NamespacePair&) = delete;

    bool made() const { return made_; }
    const std::string& error() const { return error_; }
    /// Takes b's end of the veth pair down (false) or up.
    bool set_link(bool up) const {
        return bench::run_captured("ip -n " + b_ + " link set i2a0 " + (up ? "up" : "down")).code == 0;
    }
    /// The prefix that runs a command in namespace a or b.
    std::string in_a() const { return "ip netns exec " + a_ + " "; }
    std::string in_b() const { return "ip netns exec " + b_ + " "; }

  private:
    std::string a_;
    std::string b_;
    bool made_ = false;
    std::string error_;
};

}  // namespace i2a::test_support
