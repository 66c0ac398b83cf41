#include "pingpong.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"

namespace i2a::bench {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

void check_write(const mw::WriteResult& result, const std::string& topic) {
    if (!result) throw Error("ping: write on '" + topic + "' failed: " + result.message());
}

// Waits for the pong carrying `step`, dropping stale ones. Returns false on timeout.
bool await_step(mw::Reader<msg::Observation>& reader, msg::Observation& in, std::uint64_t step,
                std::chrono::nanoseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        while (reader.take_one(in)) {
            if (in.step == step) return true;
        }
        const auto left = deadline - Clock::now();
        if (left <= 0ns || !reader.wait_for_data(left)) return false;
    }
}

}  // namespace

mw::QosProfile pingpong_qos(std::size_t payload_bytes) {
    mw::QosProfile q;
    q.name = "pingpong";
    q.reliability = mw::Reliability::Reliable;
    q.durability = mw::Durability::Volatile;
    q.history = mw::HistoryKind::KeepLast;
    q.depth = 1;
    q.max_sample_bytes = std::max<std::uint64_t>(q.max_sample_bytes, payload_bytes + 4096);
    return q;
}

namespace {

class I2aPinger final : public Pinger {
public:
    I2aPinger(const mw::TransportConfig& transport, const mw::QosProfile& qos, const PingPongOptions& options)
        : transport_(transport),
          options_(options),
          participant_(transport),
          writer_(participant_.create_writer<msg::Observation>(qos, options.ping_topic)),
          reader_(participant_.create_reader<msg::Observation>(qos, options.pong_topic)) {
        out_.agent_id = "ping";
        out_.image_encoding = msg::ImageEncoding::Rgb8;
        out_.image_data.assign(options.payload_bytes, 0x5a);
    }

    void handshake() override {
        // Re-send step 0 until a pong comes back, which proves both readers matched.
        const auto handshake_deadline = Clock::now() + options_.match_timeout;
        for (;;) {
            check_write(writer_.write(out_), options_.ping_topic);
            if (await_step(reader_, in_, 0, 100ms)) break;
            if (Clock::now() > handshake_deadline) {
                throw Error("ping: no pong answered on '" + options_.pong_topic + "' within " +
                            std::to_string(options_.match_timeout.count()) + " ms (" + transport_.vendor +
                            ", domain " + std::to_string(transport_.domain_id) + ")");
            }
        }
    }

    std::int64_t round_trip() override {
        ++out_.step;
        const auto t0 = Clock::now();
        check_write(writer_.write(out_), options_.ping_topic);
        if (!await_step(reader_, in_, out_.step, options_.reply_timeout)) {
            throw Error("ping: pong " + std::to_string(out_.step) + " did not come back within " +
                        std::to_string(options_.reply_timeout.count()) + " ms");
        }
        return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    }

    void finish() override {
        out_.done = true;
        ++out_.step;
        out_.image_data.clear();
        check_write(writer_.write(out_), options_.ping_topic);
        (void)writer_.wait_for_acknowledgments(2s);
    }

private:
    mw::TransportConfig transport_;
    PingPongOptions options_;
    mw::Participant participant_;
    mw::Writer<msg::Observation> writer_;
    mw::Reader<msg::Observation> reader_;
    msg::Observation out_;
    msg::Observation in_;
};

}  // namespace

std::vector<std::int64_t> run_ping(Pinger& pinger, const PingPongOptions& options) {
    pinger.handshake();
    for (int i = 0; i < options.warmup; ++i) (void)pinger.round_trip();
    std::vector<std::int64_t> rtt;
    rtt.reserve(static_cast<std::size_t>(options.count));
    for (int i = 0; i < options.count; ++i) rtt.push_back(pinger.round_trip());
    pinger.finish();
    return rtt;
}

std::unique_ptr<Pinger> make_i2a_pinger(const mw::TransportConfig& transport, const mw::QosProfile& qos,
                                        const PingPongOptions& options) {
    return std::make_unique<I2aPinger>(transport, qos, options);
}

std::vector<std::int64_t> i2a_ping(const mw::TransportConfig& transport, const mw::QosProfile& qos,
                                   const PingPongOptions& options) {
    I2aPinger pinger(transport, qos, options);
    return run_ping(pinger, options);
}

std::uint64_t i2a_pong(const mw::TransportConfig& transport, const mw::QosProfile& qos,
                       const PingPongOptions& options) {
    mw::Participant participant(transport);
    auto reader = participant.create_reader<msg::Observation>(qos, options.ping_topic);
    auto writer = participant.create_writer<msg::Observation>(qos, options.pong_topic);

    msg::Observation sample;
    std::uint64_t echoed = 0;
    while (reader.wait_for_data(options.idle_timeout)) {
        while (reader.take_one(sample)) {
            if (sample.done) {
                (void)writer.wait_for_acknowledgments(2s);
                return echoed;
            }
            const mw::WriteResult result = writer.write(sample);
            if (!result) throw Error("pong: write on '" + options.pong_topic + "' failed: " + result.message());
            ++echoed;
        }
    }
    return echoed;
}

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    const double at = q * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(at));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (values[hi] - values[lo]) * (at - static_cast<double>(lo));
}

RttSummary summarize(std::vector<std::int64_t> rtt_ns) {
    RttSummary s;
    s.count = rtt_ns.size();
    if (rtt_ns.empty()) return s;
    std::sort(rtt_ns.begin(), rtt_ns.end());
    const auto at = [&](double q) {
        const auto idx = static_cast<std::size_t>(std::ceil(q * static_cast<double>(rtt_ns.size()))) - 1;
        return static_cast<double>(rtt_ns[std::min(idx, rtt_ns.size() - 1)]) / 1e3;
    };
    const std::size_t n = rtt_ns.size();
    s.median_us = n % 2 ? static_cast<double>(rtt_ns[n / 2]) / 1e3
                        : static_cast<double>(rtt_ns[n / 2 - 1] + rtt_ns[n / 2]) / 2e3;
    s.p99_us = at(0.99);
    s.mean_us = static_cast<double>(std::accumulate(rtt_ns.begin(), rtt_ns.end(), std::int64_t{0})) / 1e3 /
                static_cast<double>(n);
    s.min_us = static_cast<double>(rtt_ns.front()) / 1e3;
    s.max_us = static_cast<double>(rtt_ns.back()) / 1e3;
    return s;
}

}  // namespace i2a::bench
