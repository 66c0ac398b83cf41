// Load and soak over real DDS (load_bench.hpp).
#include "load_bench.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/msg/messages.hpp"

namespace i2a::bench {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::int64_t wall_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

double since_ms(std::int64_t stamp_ns) { return static_cast<double>(wall_ns() - stamp_ns) / 1e6; }

// Counts of one (receiver, sender) stream by sequence number (1-based).
struct Tally {
    std::vector<std::uint32_t> seen;
    std::uint64_t last = 0, out_of_order = 0;
    void add(std::uint64_t seq) {
        if (seq == 0) return;
        if (seen.size() < seq) seen.resize(seq + 64, 0);
        ++seen[seq - 1];
        if (seq < last) ++out_of_order;
        last = std::max(last, seq);
    }
    std::uint64_t distinct(std::uint64_t upto) const {
        std::uint64_t n = 0;
        for (std::uint64_t i = 0; i < upto && i < seen.size(); ++i) n += seen[i] > 0 ? 1 : 0;
        return n;
    }
    std::uint64_t dups() const {
        std::uint64_t n = 0;
        for (std::uint32_t c : seen) n += c > 1 ? c - 1 : 0;
        return n;
    }
};

void latency_figures(std::vector<double>& v, StreamFigures& f) {
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
    f.p50_ms = at(0.50);
    f.p99_ms = at(0.99);
    f.max_ms = v.back();
}

class RssSampler {
public:
    explicit RssSampler(std::chrono::milliseconds period) : period_(period) {
        start_ = peak_ = rss_kib();
        thread_ = std::thread([this] {
            while (!stop_.load()) {
                peak_ = std::max(peak_.load(), rss_kib());
                std::this_thread::sleep_for(period_);
            }
        });
    }
    ~RssSampler() { stop(); }
    void stop() {
        stop_.store(true);
        if (thread_.joinable()) thread_.join();
    }
    long start() const { return start_; }
    long peak() const { return std::max(peak_.load(), rss_kib()); }

private:
    std::chrono::milliseconds period_;
    long start_ = 0;
    std::atomic<long> peak_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

mw::TransportConfig transport(const LoadOptions& o, const std::string& name) {
    mw::TransportConfig t;
    t.vendor = o.vendor;
    t.domain_id = o.domain;
    t.participant_name = name;
    return t;
}

// ---- chat: every agent writes the room at `chat_rate` and reads everyone else ----

struct ChatAgent {
    std::unique_ptr<mw::Participant> participant;
    std::optional<mw::Writer<msg::ChatMessage>> writer;
    std::optional<mw::Reader<msg::ChatMessage>> reader;
    std::vector<Tally> from;  // by sender index
    std::vector<double> latency_ms;
    std::uint64_t written = 0;
    std::uint64_t refused = 0;
    std::uint64_t taken = 0;
};

// ---- instructions and stop events: a planner side and an agent side, one exchange in flight per agent ----

struct ControlSide {
    std::unique_ptr<mw::Participant> planner, agents;
    std::optional<mw::Writer<msg::Instruction>> instruction_out;
    std::optional<mw::Reader<msg::Instruction>> instruction_in;
    std::optional<mw::Writer<msg::StopEvent>> stop_out;
    std::optional<mw::Reader<msg::StopEvent>> stop_in;
    std::vector<Tally> instructions, stops;  // by agent
    std::vector<std::uint64_t> issued;       // last instruction id written, by agent
    std::uint64_t stops_written = 0;
    std::vector<double> instruction_ms, stop_ms;
};

std::size_t index_of(const std::string& id) { return static_cast<std::size_t>(std::strtoul(id.c_str() + 1, nullptr, 10)); }

}  // namespace

long rss_kib() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
    }
    return 0;
}

LoadReport run_load(const LoadOptions& o) {
    LoadReport r;
    r.vendor = o.vendor;
    RssSampler rss(o.rss_period);
    r.rss_start_kib = rss.start();
    const mw::QosSet qos = mw::QosSet::defaults();

    // The chat agents.
    mw::QosProfile chat_qos = qos.for_topic(mw::MessageKind::Chat);
    chat_qos.partitions = {o.room + "/all"};
    std::vector<ChatAgent> chat(o.chat_agents);
    for (std::size_t i = 0; i < chat.size(); ++i) {
        chat[i].participant = std::make_unique<mw::Participant>(transport(o, "load-chat-" + std::to_string(i)));
        chat[i].reader.emplace(chat[i].participant->create_reader<msg::ChatMessage>(chat_qos));
        chat[i].writer.emplace(chat[i].participant->create_writer<msg::ChatMessage>(chat_qos));
        chat[i].from.resize(chat.size());
    }
    // The control exchange.
    ControlSide c;
    c.planner = std::make_unique<mw::Participant>(transport(o, "load-planner"));
    c.agents = std::make_unique<mw::Participant>(transport(o, "load-agents"));
    // The project's QoS for these topics, in a partition of this run's own.
    mw::QosProfile instruction_qos = qos.for_topic(mw::MessageKind::Instruction);
    mw::QosProfile stop_qos = qos.for_topic(mw::MessageKind::StopEvent);
    instruction_qos.partitions = stop_qos.partitions = {o.room + "/control"};
    c.instruction_out.emplace(c.planner->create_writer<msg::Instruction>(instruction_qos));
    c.stop_in.emplace(c.planner->create_reader<msg::StopEvent>(stop_qos));
    c.instruction_in.emplace(c.agents->create_reader<msg::Instruction>(instruction_qos));
    c.stop_out.emplace(c.agents->create_writer<msg::StopEvent>(stop_qos));
    c.instructions.resize(o.control_agents);
    c.stops.resize(o.control_agents);
    c.issued.assign(o.control_agents, 0);

    // Every reader matched every writer it should hear before anything is written.
    const auto peers = static_cast<std::int32_t>(chat.size() > 0 ? chat.size() - 1 : 0);
    for (ChatAgent& a : chat) {
        if (!a.reader->wait_for_matched(peers, 30s) || !a.writer->wait_for_matched(peers, 30s)) {
            r.error = "chat endpoints did not match within 30 s";
            return r;
        }
    }
    if (!c.instruction_in->wait_for_matched(1, 30s) || !c.stop_in->wait_for_matched(1, 30s) ||
        !c.instruction_out->wait_for_matched(1, 30s) || !c.stop_out->wait_for_matched(1, 30s)) {
        r.error = "instruction / stop-event endpoints did not match within 30 s";
        return r;
    }

    std::atomic<bool> writing{true}, reading{true};
    std::vector<std::thread> threads;
    // Chat readers.
    for (std::size_t i = 0; i < chat.size(); ++i) {
        threads.emplace_back([&, i] {
            ChatAgent& a = chat[i];
            msg::ChatMessage m;
            while (reading.load()) {
                if (!a.reader->wait_for_data(20ms)) continue;
                while (a.reader->take_one(m)) {
                    const std::size_t s = index_of(m.sender);
                    if (s == i || s >= a.from.size()) continue;
                    a.latency_ms.push_back(since_ms(m.stamp_ns));
                    a.from[s].add(m.sequence_number);
                    ++a.taken;
                }
            }
        });
    }
    // Chat writers: one message every 1/rate seconds each, on a fixed schedule.
    const auto t0 = Clock::now();
    const auto end = t0 + o.duration;
    for (std::size_t i = 0; i < chat.size(); ++i) {
        threads.emplace_back([&, i] {
            ChatAgent& a = chat[i];
            msg::ChatMessage m;
            m.room = o.room;
            m.sender = "c" + std::to_string(i);
            m.recipient = "@all";
            m.text = "load message from " + m.sender + ": the onions are on the left counter";
            const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.chat_rate));
            auto next = t0;
            while (Clock::now() < end) {
                m.sequence_number = ++a.written;
                m.round = a.written;
                m.stamp_ns = wall_ns();
                if (!a.writer->write(m)) {
                    --a.written;  // refused: not sent, so the next one reuses the number
                    ++a.refused;
                }
                next += period;
                std::this_thread::sleep_until(next);
            }
        });
    }
    // The agent side: answers each instruction with its stop event.
    threads.emplace_back([&] {
        msg::Instruction in;
        msg::StopEvent s;
        while (reading.load()) {
            if (!c.instruction_in->wait_for_data(20ms)) continue;
            while (c.instruction_in->take_one(in)) {
                const std::size_t k = index_of(in.agent_id);
                if (k >= c.instructions.size()) continue;
                c.instruction_ms.push_back(since_ms(in.stamp_ns));
                c.instructions[k].add(in.instruction_id);
                s.agent_id = in.agent_id;
                s.epoch = in.epoch;
                s.instruction_id = in.instruction_id;
                s.step = in.instruction_id;
                s.stamp_ns = wall_ns();
                if (c.stop_out->write(s)) ++c.stops_written;
            }
        }
    });
    // The planner side: the next instruction on each stop event, until the end of the writing phase.
    threads.emplace_back([&] {
        msg::Instruction out;
        out.epoch = static_cast<std::uint64_t>(wall_ns());
        out.text = "walk to the onion dispenser";
        out.planner = "load";
        auto issue = [&](std::size_t k) {
            out.agent_id = "a" + std::to_string(k);
            out.instruction_id = c.issued[k] + 1;
            out.stamp_ns = wall_ns();
            if (c.instruction_out->write(out)) c.issued[k] = out.instruction_id;
        };
        // Each agent's next instruction is due one period after its last one (and its stop event).
        const auto period = o.control_rate > 0 ? std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(1.0 / o.control_rate))
                                               : Clock::duration::zero();
        std::vector<Clock::time_point> issued_at(c.issued.size(), Clock::now());
        std::vector<bool> due(c.issued.size(), false);
        for (std::size_t k = 0; k < c.issued.size(); ++k) issue(k);
        msg::StopEvent s;
        while (reading.load()) {
            const bool any_due = std::find(due.begin(), due.end(), true) != due.end();
            if (c.stop_in->wait_for_data(any_due ? 1ms : 20ms)) {
                while (c.stop_in->take_one(s)) {
                    const std::size_t k = index_of(s.agent_id);
                    if (k >= c.stops.size()) continue;
                    c.stop_ms.push_back(since_ms(s.stamp_ns));
                    c.stops[k].add(s.instruction_id);
                    if (s.instruction_id == c.issued[k]) due[k] = true;
                }
            }
            const auto now = Clock::now();
            for (std::size_t k = 0; k < due.size(); ++k) {
                if (!due[k] || now < issued_at[k] + period || !writing.load()) continue;
                due[k] = false;
                issued_at[k] = now;
                issue(k);
            }
        }
    });

    std::this_thread::sleep_until(end);
    writing.store(false);
    for (std::size_t i = 0; i < chat.size(); ++i) threads[chat.size() + i].join();
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    // Drain: until every reader has what was written to it, or the drain time passes.
    auto complete = [&] {
        for (std::size_t i = 0; i < chat.size(); ++i) {
            std::uint64_t expected = 0;
            for (std::size_t s = 0; s < chat.size(); ++s) expected += s == i ? 0 : chat[s].written;
            if (chat[i].taken < expected) return false;
        }
        return true;
    };
    const auto drain_end = Clock::now() + o.drain;
    while (Clock::now() < drain_end && !complete()) std::this_thread::sleep_for(10ms);
    // The control exchange settles (the last stop event answered, no new instruction).
    std::this_thread::sleep_for(200ms);
    reading.store(false);
    for (std::size_t i = 0; i < threads.size(); ++i) {
        if (threads[i].joinable()) threads[i].join();
    }

    std::vector<double> chat_ms;
    for (std::size_t i = 0; i < chat.size(); ++i) {
        for (std::size_t s = 0; s < chat.size(); ++s) {
            if (s == i) continue;
            const Tally& t = chat[i].from[s];
            r.chat.sent += chat[s].written;
            const std::uint64_t got = t.distinct(chat[s].written);
            r.chat.received += got;
            r.chat.lost += chat[s].written - got;
            r.chat.duplicated += t.dups();
            r.chat.out_of_order += t.out_of_order;
        }
        chat_ms.insert(chat_ms.end(), chat[i].latency_ms.begin(), chat[i].latency_ms.end());
        r.chat.refused += chat[i].refused;
    }
    latency_figures(chat_ms, r.chat);
    for (std::size_t k = 0; k < c.issued.size(); ++k) {
        r.instructions.sent += c.issued[k];
        const std::uint64_t got = c.instructions[k].distinct(c.issued[k]);
        r.instructions.received += got;
        r.instructions.lost += c.issued[k] - got;
        r.instructions.duplicated += c.instructions[k].dups();
        r.instructions.out_of_order += c.instructions[k].out_of_order;
        // A stop event answers each instruction the agent side took.
        const std::uint64_t answered = c.instructions[k].last;
        const std::uint64_t stops = c.stops[k].distinct(answered);
        r.stop_events.sent += answered;
        r.stop_events.received += stops;
        r.stop_events.lost += answered - stops;
        r.stop_events.duplicated += c.stops[k].dups();
        r.stop_events.out_of_order += c.stops[k].out_of_order;
    }
    latency_figures(c.instruction_ms, r.instructions);
    latency_figures(c.stop_ms, r.stop_events);
    r.chat_per_s = r.seconds > 0 ? static_cast<double>(r.chat.received) / r.seconds : 0.0;
    std::uint64_t written = 0;
    for (const ChatAgent& a : chat) written += a.written;
    r.chat_rate = r.seconds > 0 && !chat.empty() ? static_cast<double>(written) / r.seconds / static_cast<double>(chat.size()) : 0.0;
    r.round_trips_per_s = r.seconds > 0 ? static_cast<double>(r.stop_events.received) / r.seconds : 0.0;
    r.rss_peak_kib = rss.peak();
    chat.clear();
    // Endpoints before their participants.
    c.instruction_out.reset();
    c.instruction_in.reset();
    c.stop_out.reset();
    c.stop_in.reset();
    c.planner.reset();
    c.agents.reset();
    rss.stop();
    r.rss_end_kib = rss_kib();
    return r;
}

namespace {

nlohmann::json stream(const StreamFigures& f) {
    return {{"sent", f.sent},         {"refused", f.refused},   {"received", f.received}, {"lost", f.lost},
            {"duplicated", f.duplicated},
            {"out_of_order", f.out_of_order}, {"p50_ms", f.p50_ms}, {"p99_ms", f.p99_ms}, {"max_ms", f.max_ms}};
}

}  // namespace

std::string load_report_json(const LoadReport& r) {
    nlohmann::json j = {
        {"vendor", r.vendor},
        {"hardware_threads", std::thread::hardware_concurrency()},
        {"seconds", r.seconds},
        {"chat", stream(r.chat)},
        {"chat_deliveries_per_s", r.chat_per_s},
        {"chat_written_per_s_per_agent", r.chat_rate},
        {"instructions", stream(r.instructions)},
        {"stop_events", stream(r.stop_events)},
        {"round_trips_per_s", r.round_trips_per_s},
        {"rss_kib", {{"start", r.rss_start_kib}, {"peak", r.rss_peak_kib}, {"end", r.rss_end_kib}}},
    };
    if (!r.error.empty()) j["error"] = r.error;
    return j.dump(2);
}

}  // namespace i2a::bench
