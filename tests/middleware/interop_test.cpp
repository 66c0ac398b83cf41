// Integration: every message type goes from a participant of one vendor to a separate process
// of the other vendor and back, field by field intact.
#include <gtest/gtest.h>

#include "child_process.hpp"
#include "i2a/middleware/participant.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

struct Pair {
    std::string here;   // the vendor of this test process
    std::string there;  // the vendor of the echo process
};

void PrintTo(const Pair& p, std::ostream* os) { *os << p.here << " -> " << p.there; }

std::string pair_name(const ::testing::TestParamInfo<Pair>& info) { return info.param.here + "_to_" + info.param.there; }

class Interop : public ::testing::TestWithParam<Pair> {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR(GetParam().here);
        I2A_REQUIRE_VENDOR(GetParam().there);
        prefix_ = test_topic("interop");
        transport_ = test_transport(GetParam().here);
        peer_ = std::make_unique<bench::ChildProcess>(std::vector<std::string>{
            I2A_INTEROP_PEER, "--vendor", GetParam().there, "--domain", std::to_string(transport_.domain_id),
            "--prefix", prefix_, "--idle", "60"});
    }

    template <class T>
    void round_trip(mw::Participant& p) {
        SCOPED_TRACE(std::string(mw::message_traits<T>::type_name));
        mw::QosProfile q;
        q.history = mw::HistoryKind::KeepAll;
        const std::string name(mw::message_traits<T>::short_name);
        auto writer = p.create_writer<T>(q, prefix_ + "/in/" + name);
        auto reader = p.create_reader<T>(q, prefix_ + "/out/" + name);
        ASSERT_TRUE(reader.wait_for_matched(1, 20s)) << "the echo process never matched (reader side)";

        // The peer's reader may not have matched our writer yet (a writer can even believe it
        // matched a reader that rejected it): resend until the first echo proves the whole loop.
        T first = full_sample<T>(1);
        bool echoed = false;
        T got;
        for (int attempt = 0; attempt < 100 && !echoed; ++attempt) {
            ASSERT_TRUE(writer.write(first));
            echoed = reader.wait_for_data(200ms) && reader.take_one(got);
        }
        ASSERT_TRUE(echoed) << "nothing came back";
        expect_same(got, first);

        T second = full_sample<T>(2);
        ASSERT_TRUE(writer.write(second));
        bool found = false;
        ASSERT_TRUE(eventually([&] {
            while (reader.take_one(got)) {
                if (got.stamp_ns == second.stamp_ns) {
                    found = true;
                    expect_same(got, second);
                } else {
                    expect_same(got, first);  // a late echo of the handshake resends
                }
            }
            return found;
        }, 20s));
    }

    std::string prefix_;
    mw::TransportConfig transport_;
    std::unique_ptr<bench::ChildProcess> peer_;
};

TEST_P(Interop, EveryMessageTypeThereAndBack) {
    mw::Participant p(transport_);
    round_trip<msg::Observation>(p);
    round_trip<msg::Action>(p);
    round_trip<msg::Instruction>(p);
    round_trip<msg::StopEvent>(p);
    round_trip<msg::ChatMessage>(p);
    round_trip<msg::AgentStatus>(p);
    EXPECT_FALSE(peer_->wait(std::chrono::milliseconds(0)).has_value()) << "the echo process died";
}

INSTANTIATE_TEST_SUITE_P(Vendors, Interop,
                         ::testing::Values(Pair{"fastdds", "cyclonedds"}, Pair{"cyclonedds", "fastdds"},
                                           Pair{"fastdds", "fastdds"}, Pair{"cyclonedds", "cyclonedds"}),
                         pair_name);

}  // namespace
}  // namespace i2a::test
