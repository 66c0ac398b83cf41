// A participant of its own process for the security tests (Cyclone DDS 0.10 runs one identity per
// domain and process, and no unsecured participant next to a secured one):
//   security_probe VENDOR DOMAIN PARTITION MODE [SCENARIO NAME]
// with DDS Security as NAME of SCENARIO's `security:` section when given, unsecured otherwise.
//   listen: a chat reader; prints "heard <sender>" per message, until killed
//   talk:   a chat writer; writes a message from "talker" every 20 ms, until killed
//   create-writer: creates a chat writer; prints "created" (exit 0) or the error (exit 3)
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"

int main(int argc, char** argv) {
    using namespace i2a;
    if (argc != 5 && argc != 7) {
        std::cerr << "usage: security_probe VENDOR DOMAIN PARTITION listen|talk|create-writer [SCENARIO NAME]\n";
        return 2;
    }
    const std::string mode = argv[4];
    try {
        mw::TransportConfig t;
        t.vendor = argv[1];
        t.domain_id = std::stoi(argv[2]);
        t.participant_name = "security-probe";
        if (argc == 7) t.security = mw::load_middleware_config(argv[5]).security.for_participant(argv[6]);
        mw::QosProfile q = mw::default_qos(mw::MessageKind::Chat);
        q.partitions = {argv[3]};
        mw::Participant p(t);
        if (mode == "create-writer") {
            try {
                auto w = p.create_writer<msg::ChatMessage>(q);
                std::cout << "created" << std::endl;
                return 0;
            } catch (const TransportError& e) {
                std::cout << e.what() << std::endl;
                return 3;
            }
        }
        if (mode == "talk") {
            auto w = p.create_writer<msg::ChatMessage>(q);
            msg::ChatMessage m;
            m.sender = "talker";
            m.recipient = "@all";
            for (std::uint64_t i = 0;; ++i) {
                m.sequence_number = i;
                m.text = "plain " + std::to_string(i);
                (void)w.write(m);
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        }
        if (mode == "listen") {
            auto r = p.create_reader<msg::ChatMessage>(q);
            std::cout << "listening" << std::endl;
            msg::ChatMessage m;
            for (;;) {
                if (!r.wait_for_data(std::chrono::milliseconds(200))) continue;
                while (r.take_one(m)) std::cout << "heard " << m.sender << std::endl;
            }
        }
        std::cerr << "security_probe: unknown mode '" << mode << "'\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "security_probe: " << e.what() << "\n";
        return 1;
    }
}
