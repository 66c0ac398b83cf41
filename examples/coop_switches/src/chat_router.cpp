// In-process chat by partitions: an agent's sink holds only the partitions it may write.
#include <algorithm>

#include "i2a/coop_switches/lockstep.hpp"
#include "i2a/core/error.hpp"

namespace i2a::coop {

using Mode = planner::ChatConfig::Mode;

ChatRouter::ChatRouter(planner::ChatConfig chat, std::vector<std::string> agents)
    : chat_(std::move(chat)), agents_(std::move(agents)), writes_(agents_.size()) {
    if (chat_.mode == Mode::Centralised) {
        if (chat_.hub.empty() && !agents_.empty()) chat_.hub = agents_.front();
        if (std::find(agents_.begin(), agents_.end(), chat_.hub) == agents_.end()) {
            throw ConfigError("", 0, "chat.hub", "'" + chat_.hub + "' is not one of the agents");
        }
    }
    if (chat_.mode == Mode::Off) return;
    const std::string all = chat_.room + "/all";
    auto to = [this](const std::string& id) { return chat_.room + "/to/" + id; };
    for (std::size_t i = 0; i < agents_.size(); ++i) {
        const std::string& self = agents_[i];
        auto& w = writes_[i];
        if (chat_.mode == Mode::Decentralised || self == chat_.hub) {
            for (const auto& peer : agents_) {
                if (peer != self) w[peer] = to(peer);
            }
            w["@all"] = all;
        } else if (chat_.replies) {
            w[chat_.hub] = to(chat_.hub);
        }
    }
}

const std::map<std::string, std::string>& ChatRouter::write_partitions(std::size_t index) const {
    return writes_.at(index);
}

std::vector<std::string> ChatRouter::read_partitions(std::size_t index) const {
    if (chat_.mode == Mode::Off) return {};
    return {chat_.room + "/to/" + agents_.at(index), chat_.room + "/all"};
}

void ChatRouter::configure(std::size_t index, planner::EngineOptions& options) const {
    const auto& w = writes_.at(index);
    options.room = chat_.room;
    options.multi_agent = chat_.mode != Mode::Off;
    options.may_broadcast = w.count("@all") > 0;
    options.peers.clear();
    for (const auto& [recipient, partition] : w) {
        if (recipient != "@all") options.peers.push_back(recipient);
    }
}

void ChatRouter::attach(std::size_t index, planner::PlannerEngine& engine) {
    for (const auto& partition : read_partitions(index)) readers_[partition].emplace_back(index, &engine);
}

planner::PlannerEngine::ChatSink ChatRouter::sink(std::size_t index) {
    (void)writes_.at(index);  // an index out of range throws here, not in an engine thread
    return [this, index](const msg::ChatMessage& m) { return route(index, m); };
}

bool ChatRouter::route(std::size_t index, const msg::ChatMessage& m) {
    const auto& w = writes_[index];
    const auto partition = w.find(m.recipient);
    if (m.sender != agents_[index] || partition == w.end()) {
        ++refused_;
        return false;
    }
    {
        std::lock_guard<std::mutex> lock(transcript_mutex_);
        transcript_.push_back(m);
    }
    const auto readers = readers_.find(partition->second);
    if (readers == readers_.end()) return true;
    for (const auto& [reader, engine] : readers->second) {
        if (reader == index) continue;
        engine->post_chat(m);
        ++delivered_;
    }
    return true;
}

std::vector<msg::ChatMessage> ChatRouter::transcript() const {
    std::lock_guard<std::mutex> lock(transcript_mutex_);
    return transcript_;
}

}  // namespace i2a::coop
