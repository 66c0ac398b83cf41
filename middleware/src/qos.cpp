#include "i2a/middleware/qos.hpp"

namespace i2a::mw {

using namespace std::chrono_literals;

QosProfile default_qos(MessageKind kind) {
    QosProfile q;
    q.name = std::string(short_name(kind));
    switch (kind) {
        case MessageKind::Observation:
        case MessageKind::Action:
            break;  // reliable, volatile, keep-last 1
        case MessageKind::Instruction:
            q.durability = Durability::TransientLocal;
            break;
        case MessageKind::StopEvent:
            q.history = HistoryKind::KeepAll;
            break;
        case MessageKind::Chat:
            q.history = HistoryKind::KeepAll;
            q.lifespan = 10s;
            break;
        case MessageKind::Status:
            q.reliability = Reliability::BestEffort;
            q.liveliness = LivelinessKind::Automatic;
            q.lease = 3s;
            break;
    }
    return q;
}

const char* to_string(Reliability v) noexcept { return v == Reliability::Reliable ? "reliable" : "best_effort"; }

const char* to_string(Durability v) noexcept {
    switch (v) {
        case Durability::Volatile: return "volatile";
        case Durability::TransientLocal: return "transient_local";
        case Durability::Transient: return "transient";
        case Durability::Persistent: return "persistent";
    }
    return "?";
}

const char* to_string(HistoryKind v) noexcept { return v == HistoryKind::KeepLast ? "keep_last" : "keep_all"; }

const char* to_string(LivelinessKind v) noexcept {
    switch (v) {
        case LivelinessKind::Automatic: return "automatic";
        case LivelinessKind::ManualByParticipant: return "manual_by_participant";
        case LivelinessKind::ManualByTopic: return "manual_by_topic";
    }
    return "?";
}

}  // namespace i2a::mw
