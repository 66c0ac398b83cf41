// A separate process for the interop test: echoes every i2a message type it receives on
// <prefix>/in/<type> back on <prefix>/out/<type>, through the vendor given on the command line.
#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <thread>

#include "i2a/middleware/participant.hpp"

namespace {

using namespace std::chrono_literals;

i2a::mw::QosProfile echo_qos() {
    i2a::mw::QosProfile q;
    q.name = "interop";
    q.history = i2a::mw::HistoryKind::KeepAll;
    return q;
}

template <class T>
struct Echo {
    Echo(i2a::mw::Participant& p, const std::string& prefix)
        : reader(p.create_reader<T>(echo_qos(), prefix + "/in/" + std::string(i2a::mw::message_traits<T>::short_name))),
          writer(p.create_writer<T>(echo_qos(), prefix + "/out/" + std::string(i2a::mw::message_traits<T>::short_name))) {}

    // Returns how many samples were echoed.
    int pump() {
        int n = 0;
        while (reader.take_one(sample)) {
            if (!writer.write(sample)) std::cerr << "interop_peer: write failed\n";
            ++n;
        }
        return n;
    }

    i2a::mw::Reader<T> reader;
    i2a::mw::Writer<T> writer;
    T sample;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"i2a interop echo peer"};
    i2a::mw::TransportConfig t;
    std::string prefix;
    double idle_s = 60;
    app.add_option("--vendor", t.vendor)->required();
    app.add_option("--domain", t.domain_id)->required();
    app.add_option("--prefix", prefix)->required();
    app.add_option("--idle", idle_s);
    CLI11_PARSE(app, argc, argv);
    try {
        i2a::mw::Participant p(t);
        Echo<i2a::msg::Observation> obs(p, prefix);
        Echo<i2a::msg::Action> act(p, prefix);
        Echo<i2a::msg::Instruction> ins(p, prefix);
        Echo<i2a::msg::StopEvent> stop(p, prefix);
        Echo<i2a::msg::ChatMessage> chat(p, prefix);
        Echo<i2a::msg::AgentStatus> status(p, prefix);
        std::cout << "ready" << std::endl;
        auto last = std::chrono::steady_clock::now();
        while (std::chrono::steady_clock::now() - last < std::chrono::duration<double>(idle_s)) {
            const int n = obs.pump() + act.pump() + ins.pump() + stop.pump() + chat.pump() + status.pump();
            if (n > 0) {
                last = std::chrono::steady_clock::now();
            } else {
                std::this_thread::sleep_for(1ms);
            }
        }
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "interop_peer: " << e.what() << "\n";
        return 1;
    }
}
