// Recording a scenario's topics into a replay store and playing a store back onto them (record.hpp).
#include "i2a/trainer/record.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include <unistd.h>

#include "i2a/agent/environment_node.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/middleware/waitset.hpp"

namespace i2a::trainer {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// A finished episode waits this long before it is put together: a stop event written for the step before the
// last observation may arrive after that observation (another topic).
constexpr auto kGrace = 300ms;
// And up to this long while one of its actions names an instruction that has not arrived (a reliable sample
// repaired after a late match arrives after the steps that follow it).
constexpr auto kInstructionWait = 3s;

std::int64_t wall_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

mw::QosProfile keep_all(const mw::QosSet& qos, mw::MessageKind kind) {
    mw::QosProfile q = qos.for_topic(kind);
    q.history = mw::HistoryKind::KeepAll;
    return q;
}

struct Slot {
    msg::Observation obs;
    msg::Action action;
    bool have_obs = false;
    bool have_action = false;
};

struct OpenEpisode {
    std::vector<std::map<std::uint64_t, Slot>> steps;  // per agent, by step
    std::vector<std::int64_t> last;                    // per agent: the step of the done observation, or -1
    Clock::time_point finished{};
    bool done() const {
        return std::all_of(last.begin(), last.end(), [](std::int64_t s) { return s >= 0; });
    }
};

class Recording {
  public:
    Recording(const RecordOptions& o, const std::atomic<bool>* stop) : o_(o), stop_(stop) {
        if (o_.agents.empty()) throw ConfigError("", 0, "agents", "the recorder needs the run's agent ids");
        if (o_.path.empty()) throw ConfigError("", 0, "out", "the recorder needs a store file to write");
        o_.dims.validate();
        for (std::size_t i = 0; i < o_.agents.size(); ++i) index_[o_.agents[i]] = i;
        if (o_.encoder == nullptr) {
            own_encoder_ = std::make_unique<controller::HashingEncoder>(o_.dims.embed_dim);
            o_.encoder = own_encoder_.get();
        }
        if (o_.encoder->dim() != o_.dims.embed_dim) {
            throw ConfigError("", 0, "encoder",
                              "encoder " + o_.encoder->name() + " gives " + std::to_string(o_.encoder->dim()) +
                                  " floats; the store's embed_dim is " + std::to_string(o_.dims.embed_dim));
        }
        store_ = std::make_unique<ReplayStore>(o_.dims, o_.capacity);
        if (std::filesystem::exists(o_.path)) {
            if (!o_.append) {
                throw ConfigError(o_.path, 0, "out", "the file exists (pass --append to add to it, or another file)");
            }
            *store_ = ReplayStore::load(o_.path, o_.capacity, &o_.dims);
        }
        instructions_.resize(o_.agents.size());
        stops_.resize(o_.agents.size());
        mw::TransportConfig t = o_.transport;
        if (t.participant_name.empty() || t.participant_name == "i2a") t.participant_name = "i2a-record";
        participant_ = std::make_unique<mw::Participant>(t);
        using mw::MessageKind;
        obs_.emplace(participant_->create_reader<msg::Observation>(keep_all(o_.qos, MessageKind::Observation)));
        act_.emplace(participant_->create_reader<msg::Action>(keep_all(o_.qos, MessageKind::Action)));
        ins_.emplace(participant_->create_reader<msg::Instruction>(keep_all(o_.qos, MessageKind::Instruction)));
        stop_ev_.emplace(participant_->create_reader<msg::StopEvent>(keep_all(o_.qos, MessageKind::StopEvent)));
        status_.emplace(participant_->create_reader<msg::AgentStatus>(o_.qos.for_topic(MessageKind::Status)));
        ready_.emplace(participant_->create_writer<msg::AgentStatus>(o_.qos.for_topic(MessageKind::Status)));
        ready_status_.agent_id = std::string(agent::observer_status_prefix) + t.participant_name + "-" +
                                 std::to_string(static_cast<long long>(::getpid()));
        ready_status_.state = msg::AgentState::Running;
        for (const std::string& a : o_.agents) ready_status_.counters.push_back({"agent:" + a, 1});
        waitset_.attach(*obs_);
        waitset_.attach(*act_);
        waitset_.attach(*ins_);
        waitset_.attach(*stop_ev_);
        waitset_.attach(*status_);
    }

    RecordStats run() {
        say("recording " + std::to_string(o_.agents.size()) + " agent(s) on " + o_.transport.vendor + " domain " +
            std::to_string(o_.transport.domain_id) + " into " + o_.path + " (" + to_string(o_.dims) + ", capacity " +
            std::to_string(o_.capacity) + (store_->size() ? ", " + std::to_string(store_->size()) + " kept" : "") +
            ")");
        const auto start = Clock::now();
        std::vector<std::size_t> ready;
        bool run_ended = false;
        Clock::time_point ended_at{};
        auto next_ready = start;
        while (stats_.ended_by.empty()) {
            waitset_.wait(ready, 50ms);
            drain();
            say_ready(next_ready);
            if (!run_ended && ended_) {
                run_ended = true;
                ended_at = Clock::now();
            }
            finish_ready(false);
            if (o_.max_episodes > 0 && stats_.episodes >= o_.max_episodes)
                stats_.ended_by = "episodes";
            else if (run_ended && Clock::now() - ended_at >= kGrace)
                stats_.ended_by = "run ended";
            else if (o_.timeout.count() > 0 && Clock::now() - start >= o_.timeout)
                stats_.ended_by = "timeout";
            else if (stop_ != nullptr && stop_->load())
                stats_.ended_by = "stopped";
        }
        drain();
        finish_ready(true);
        for (const auto& [e, ep] : open_) {
            (void)ep;
            say("episode " + std::to_string(e) + " was still running: not written");
        }
        stats_.store_episodes = store_->size();
        return stats_;
    }

  private:
    void say(const std::string& line) const {
        if (o_.log) o_.log(line);
    }

    // Every 200 ms, the writers the readers have matched, for an environment or a player waiting for its
    // observers (run.observers, play_topics).
    void say_ready(Clock::time_point& next) {
        const auto now = Clock::now();
        if (now < next) return;
        next = now + 200ms;
        const std::int32_t observations = obs_->counters().matched, actions = act_->counters().matched;
        if (observations != said_observations_ || actions != said_actions_) {
            say("matched " + std::to_string(observations) + " observation and " + std::to_string(actions) +
                " action writer(s)");
            said_observations_ = observations;
            said_actions_ = actions;
        }
        ready_status_.counters.resize(o_.agents.size());
        ready_status_.counters.push_back({"observation_writers", observations});
        ready_status_.counters.push_back({"action_writers", actions});
        ready_status_.stamp_ns = wall_ns();
        (void)ready_->write(ready_status_);
    }

    OpenEpisode& episode(std::uint64_t e) {
        OpenEpisode& ep = open_[e];
        if (ep.steps.empty()) {
            ep.steps.resize(o_.agents.size());
            ep.last.assign(o_.agents.size(), -1);
        }
        return ep;
    }

    void drain() {
        msg::Observation o;
        while (obs_->take_one(o)) {
            const auto it = index_.find(o.agent_id);
            if (it == index_.end() || written_.count(o.episode)) continue;
            OpenEpisode& ep = episode(o.episode);
            Slot& s = ep.steps[it->second][o.step];
            if (s.have_obs) continue;  // a lock-step resend
            s.obs = o;
            s.have_obs = true;
            if (o.done) {
                ep.last[it->second] = static_cast<std::int64_t>(o.step);
                if (ep.done()) ep.finished = Clock::now();
            }
        }
        msg::Action a;
        while (act_->take_one(a)) {
            const auto it = index_.find(a.agent_id);
            if (it == index_.end() || written_.count(a.episode)) continue;
            Slot& s = episode(a.episode).steps[it->second][a.step];
            s.action = a;
            s.have_action = true;
        }
        msg::Instruction ins;
        while (ins_->take_one(ins)) {
            const auto it = index_.find(ins.agent_id);
            if (it == index_.end()) continue;
            auto& known = instructions_[it->second];
            const auto k = known.find(ins.instruction_id);
            if (k == known.end() || k->second.epoch <= ins.epoch) known[ins.instruction_id] = ins;
        }
        msg::StopEvent st;
        while (stop_ev_->take_one(st)) {
            const auto it = index_.find(st.agent_id);
            if (it != index_.end()) stops_[it->second].insert({st.instruction_id, st.step});
        }
        msg::AgentStatus status;
        while (status_->take_one(status)) {
            if (agent::ends_run_of(status, o_.agents)) ended_ = true;
        }
    }

    void finish_ready(bool all) {
        const auto now = Clock::now();
        while (!open_.empty()) {
            // The newest episode that is done and past its grace ends every older one (their end was lost).
            std::int64_t upto = -1;
            for (const auto& [e, ep] : open_) {
                const auto waited = now - ep.finished;
                if (ep.done() &&
                    (all || (waited >= kGrace && (instructions_known(ep) || waited >= kInstructionWait)))) {
                    upto = static_cast<std::int64_t>(e);
                }
            }
            if (upto < 0) return;
            auto first = open_.begin();
            const std::uint64_t e = first->first;
            OpenEpisode ep = std::move(first->second);
            open_.erase(first);
            written_.insert(e);
            if (!ep.done()) {
                ++stats_.incomplete_episodes;
                say("episode " + std::to_string(e) + ": its last observation never came: not written");
                continue;
            }
            write(e, ep);
        }
    }

    // Whether every instruction the episode's actions name has arrived.
    bool instructions_known(const OpenEpisode& ep) const {
        for (std::size_t i = 0; i < ep.steps.size(); ++i) {
            for (const auto& [k, slot] : ep.steps[i]) {
                (void)k;
                if (slot.have_action && slot.action.instruction_id != 0 &&
                    instructions_[i].count(slot.action.instruction_id) == 0) {
                    return false;
                }
            }
        }
        return true;
    }

    // The setpoint text and embedding of instruction `id` of agent `i`, or false when it is unknown.
    bool label(std::size_t i, std::uint64_t id, std::string& text, std::vector<float>& embedding) {
        const auto& known = instructions_[i];
        const auto k = known.find(id);
        if (k == known.end()) return false;
        const auto key = std::make_pair(i, id);
        auto c = embeddings_.find(key);
        if (c == embeddings_.end()) {
            std::vector<float> v;
            const msg::Instruction& ins = k->second;
            if (!ins.embedding.empty()) {
                if (ins.embedding.size() == o_.dims.embed_dim)
                    v = ins.embedding;
                else
                    say("instruction " + std::to_string(id) + " of " + o_.agents[i] + ": its embedding has " +
                        std::to_string(ins.embedding.size()) + " floats, the store takes " +
                        std::to_string(o_.dims.embed_dim) + ": its steps are recorded unlabelled");
            } else {
                v.resize(o_.dims.embed_dim);
                const controller::EncodeResult r = o_.encoder->encode(ins.text, v.data());
                if (!r.ok()) {
                    say("instruction " + std::to_string(id) + " of " + o_.agents[i] + ": encoder " +
                        o_.encoder->name() + " failed: " + r.error + ": its steps are recorded unlabelled");
                    v.clear();
                }
            }
            if (v.empty()) ++stats_.bad_instructions;
            c = embeddings_.emplace(key, std::move(v)).first;
        }
        if (c->second.empty()) return false;
        text = k->second.text;
        embedding = c->second;
        return true;
    }

    void write(std::uint64_t e, OpenEpisode& ep) {
        Episode out;
        out.seed = o_.seed + e;
        std::size_t labelled = 0, completed = 0, missing = 0;
        for (std::size_t i = 0; i < o_.agents.size(); ++i) {
            Track t;
            t.agent = static_cast<std::uint32_t>(i);
            const auto last = static_cast<std::uint64_t>(ep.last[i]);
            for (std::uint64_t k = 0; k <= last; ++k) {
                const auto it = ep.steps[i].find(k);
                if (it == ep.steps[i].end() || !it->second.have_obs) {
                    ++stats_.incomplete_episodes;
                    say("episode " + std::to_string(e) + ": the observation of " + o_.agents[i] + " at step " +
                        std::to_string(k) + " never came: not written");
                    return;
                }
                const Slot& s = it->second;
                Step st;
                st.features = s.obs.features;
                if (st.features.size() != o_.dims.obs_dim) {
                    throw Error("i2a/observation: " + o_.agents[i] + " episode " + std::to_string(e) + " step " +
                                std::to_string(k) + ": features has " + std::to_string(st.features.size()) +
                                " values; the store expects obs_dim " + std::to_string(o_.dims.obs_dim));
                }
                if (o_.dims.image_bytes() > 0) {
                    if (s.obs.image_data.size() != o_.dims.image_bytes()) {
                        throw Error("i2a/observation: " + o_.agents[i] + " step " + std::to_string(k) + ": image has " +
                                    std::to_string(s.obs.image_data.size()) + " bytes (" +
                                    msg::to_string(s.obs.image_encoding) + "); the store expects " +
                                    std::to_string(o_.dims.image_bytes()) + " raw bytes");
                    }
                    st.image = s.obs.image_data;
                }
                st.reward = s.obs.reward;
                st.text = s.obs.text_state;
                st.stamp_ns = s.obs.stamp_ns;
                st.first = k == 0;
                st.last = k == last;
                st.terminal = st.last && (o_.horizon == 0 || k < o_.horizon);
                if (s.have_action) {
                    st.discrete =
                        o_.dims.discrete_actions > 0 ? (s.action.has_discrete ? s.action.discrete : o_.noop) : -1;
                    st.continuous = s.action.continuous;
                    st.continuous.resize(o_.dims.continuous_actions, 0.0f);
                    st.p_stop = s.action.p_stop;
                    if (s.action.instruction_id != 0 &&
                        label(i, s.action.instruction_id, st.instruction, st.embedding)) {
                        st.labelled = true;
                        ++labelled;
                        auto& done = stops_[i];
                        const auto d = done.find({s.action.instruction_id, k});
                        if (d != done.end()) {
                            st.complete = true;
                            ++completed;
                            done.erase(d);
                        }
                    }
                } else {
                    // The environment applied the no-op; the final observation is not answered.
                    st.discrete = o_.dims.discrete_actions > 0 ? o_.noop : -1;
                    st.continuous.assign(o_.dims.continuous_actions, 0.0f);
                    if (k != last) ++missing;
                }
                t.steps.push_back(std::move(st));
            }
            out.tracks.push_back(std::move(t));
        }
        const std::size_t dropped = store_->dropped();
        const std::size_t steps = out.steps();
        store_->add(std::move(out));
        store_->save(o_.path);
        ++stats_.episodes;
        stats_.steps += steps;
        stats_.labelled_steps += labelled;
        stats_.completed += completed;
        stats_.missing_actions += missing;
        stats_.dropped += store_->dropped() - dropped;
        say("episode " + std::to_string(e) + ": " + std::to_string(steps) + " steps (" + std::to_string(labelled) +
            " with an instruction, " + std::to_string(completed) + " complete, " + std::to_string(missing) +
            " without an action); store " + std::to_string(store_->size()) + " episodes");
    }

    RecordOptions o_;
    const std::atomic<bool>* stop_;
    std::unique_ptr<controller::LanguageEncoder> own_encoder_;
    std::unique_ptr<ReplayStore> store_;
    std::map<std::string, std::size_t> index_;
    std::unique_ptr<mw::Participant> participant_;
    std::optional<mw::Reader<msg::Observation>> obs_;
    std::optional<mw::Reader<msg::Action>> act_;
    std::optional<mw::Reader<msg::Instruction>> ins_;
    std::optional<mw::Reader<msg::StopEvent>> stop_ev_;
    std::optional<mw::Reader<msg::AgentStatus>> status_;
    std::optional<mw::Writer<msg::AgentStatus>> ready_;
    msg::AgentStatus ready_status_;
    std::int32_t said_observations_ = 0, said_actions_ = 0;
    mw::WaitSet waitset_;
    std::map<std::uint64_t, OpenEpisode> open_;
    std::set<std::uint64_t> written_;
    std::vector<std::map<std::uint64_t, msg::Instruction>> instructions_;
    std::map<std::pair<std::size_t, std::uint64_t>, std::vector<float>> embeddings_;
    std::vector<std::set<std::pair<std::uint64_t, std::uint64_t>>> stops_;  // per agent: (instruction, step)
    bool ended_ = false;
    RecordStats stats_;
};

}  // namespace

RecordStats record_topics(const RecordOptions& options, const std::atomic<bool>* stop) {
    Recording r(options, stop);
    return r.run();
}

PlayStats play_topics(const PlayOptions& o, const std::atomic<bool>* stop) {
    if (!(o.rate >= 0.0)) throw ConfigError("", 0, "rate", "must be 0 (as fast as possible) or positive");
    const ReplayStore store = ReplayStore::load(o.path, static_cast<std::size_t>(-1));
    std::uint32_t tracks = 0;
    bool unstamped = false;
    for (const Episode& e : store.episodes()) {
        for (const Track& t : e.tracks) {
            tracks = std::max(tracks, t.agent + 1);
            for (const Step& s : t.steps) unstamped = unstamped || s.stamp_ns == 0;
        }
    }
    if (!o.agents.empty() && o.agents.size() < tracks) {
        throw ConfigError("", 0, "agents",
                          o.path + " has tracks of " + std::to_string(tracks) + " agents; " +
                              std::to_string(o.agents.size()) + " agent ids given");
    }
    if (unstamped && o.rate > 0 && o.period.count() <= 0) {
        throw ConfigError("", 0, "period",
                          o.path +
                              ": steps without a stamp (collected in-process or a version 1 file): give a step "
                              "period or rate 0");
    }
    auto id_of = [&o](std::uint32_t agent) {
        return o.agents.empty() ? "agent_" + std::to_string(agent) : o.agents[agent];
    };
    mw::TransportConfig tc = o.transport;
    if (tc.participant_name.empty() || tc.participant_name == "i2a") tc.participant_name = "i2a-replay";
    mw::Participant participant(tc);
    using mw::MessageKind;
    // Keep-all writers: at a scaled pace a keep-last 1 writer replaces a step a reliable reader has not yet
    // acknowledged, and the recorder of the replay loses it.
    auto obs_w = participant.create_writer<msg::Observation>(keep_all(o.qos, MessageKind::Observation));
    auto act_w = participant.create_writer<msg::Action>(keep_all(o.qos, MessageKind::Action));
    auto ins_w = participant.create_writer<msg::Instruction>(o.qos.for_topic(MessageKind::Instruction));
    auto stop_w = participant.create_writer<msg::StopEvent>(o.qos.for_topic(MessageKind::StopEvent));
    if (o.wait_for_reader.count() > 0) {
        const auto until = Clock::now() + o.wait_for_reader;
        std::vector<std::string> ids;
        for (std::uint32_t a = 0; a < tracks; ++a) ids.push_back(id_of(a));
        auto statuses = participant.create_reader<msg::AgentStatus>(o.qos.for_topic(MessageKind::Status));
        bool recorder = false;
        msg::AgentStatus s;
        // A reader of the observations first; then, for as long as a recorder of these agents is heard and not
        // yet matched to both writers, its readiness (one action writer publishes every track).
        const bool any = obs_w.wait_for_matched(1, o.wait_for_reader);
        // No recorder heard this long after a reader matched: the reader is something else (a controller).
        const auto unheard_until = Clock::now() + std::min<Clock::duration>(o.wait_for_reader / 2, 2s);
        bool heard = false;
        mw::WaitSet arrivals;
        arrivals.attach(statuses);
        std::vector<std::size_t> ready;
        while (any && !recorder && Clock::now() < until && (heard || Clock::now() < unheard_until)) {
            arrivals.wait(ready, 50ms);
            while (statuses.take_one(s)) {
                heard = heard || s.agent_id.rfind(agent::observer_status_prefix, 0) == 0;
                recorder = recorder || agent::observes_run_of(s, ids, 1);
            }
        }
        if (recorder && o.log) o.log("a recorder is ready");
        if (!any) {
            if (o.log) o.log("no reader of i2a/observation yet; publishing anyway");
        } else {
            // A recorder reads every topic: give its other readers a moment to match too (a controller-side
            // reader of the observations alone does not wait for them).
            (void)ins_w.wait_for_matched(1, 2s);
            (void)act_w.wait_for_matched(1, 2s);
            (void)stop_w.wait_for_matched(1, 2s);
        }
    }
    PlayStats st;
    const std::uint64_t epoch = static_cast<std::uint64_t>(wall_ns());
    std::map<std::uint32_t, std::uint64_t> next_id;
    const auto t0 = Clock::now();
    std::int64_t stamp0 = -1;
    std::uint64_t tick = 0;
    auto count = [&st](bool ok, std::size_t& n) { ok ? ++n : ++st.write_failures; };
    std::uint64_t episode_no = 0;
    do {
        for (const Episode& e : store.episodes()) {
            std::size_t steps = 0;
            for (const Track& t : e.tracks) steps = std::max(steps, t.steps.size());
            std::map<std::uint32_t, std::uint64_t> in_force;  // track -> instruction id (0: none)
            for (std::size_t k = 0; k < steps; ++k) {
                if (stop != nullptr && stop->load()) return st;
                // Pace: the recorded stamps scaled by the rate, or the period for unstamped steps.
                if (o.rate > 0) {
                    std::int64_t stamp = 0;
                    for (const Track& t : e.tracks) {
                        if (k < t.steps.size() && t.steps[k].stamp_ns != 0) stamp = t.steps[k].stamp_ns;
                    }
                    Clock::duration offset{};
                    if (stamp != 0 && !unstamped) {
                        if (stamp0 < 0) stamp0 = stamp;
                        offset = std::chrono::nanoseconds(static_cast<std::int64_t>((stamp - stamp0) / o.rate));
                    } else {
                        offset = std::chrono::nanoseconds(static_cast<std::int64_t>(tick * o.period.count() / o.rate));
                    }
                    std::this_thread::sleep_until(t0 + offset);
                }
                ++tick;
                for (const Track& t : e.tracks) {
                    if (k >= t.steps.size()) continue;
                    const Step& s = t.steps[k];
                    const std::string id = id_of(t.agent);
                    std::uint64_t& cur = in_force[t.agent];
                    if (!s.labelled) {
                        cur = 0;
                    } else if (cur == 0 ||
                               (k > 0 && (t.steps[k - 1].complete || t.steps[k - 1].instruction != s.instruction))) {
                        msg::Instruction ins;
                        ins.agent_id = id;
                        ins.epoch = epoch;
                        ins.instruction_id = cur = ++next_id[t.agent];
                        ins.text = s.instruction;
                        ins.embedding = s.embedding;
                        ins.issued_step = k;
                        ins.planner = "replay";
                        ins.stamp_ns = wall_ns();
                        count(static_cast<bool>(ins_w.write(ins)), st.instructions);
                    }
                    msg::Observation ob;
                    ob.agent_id = id;
                    ob.episode = episode_no;
                    ob.step = k;
                    ob.stamp_ns = wall_ns();
                    ob.features = s.features;
                    if (!s.image.empty()) {
                        ob.image_encoding =
                            store.dims().image_channels == 1 ? msg::ImageEncoding::Gray8 : msg::ImageEncoding::Rgb8;
                        ob.image_width = store.dims().image_width;
                        ob.image_height = store.dims().image_height;
                        ob.image_data = s.image;
                    }
                    ob.reward = s.reward;
                    ob.done = s.last;
                    ob.text_state = s.text;
                    count(static_cast<bool>(obs_w.write(ob)), st.observations);
                    msg::Action a;
                    a.agent_id = id;
                    a.episode = episode_no;
                    a.step = k;
                    a.stamp_ns = ob.stamp_ns;
                    a.has_discrete = s.discrete >= 0;
                    a.discrete = s.discrete >= 0 ? s.discrete : 0;
                    a.continuous = s.continuous;
                    a.instruction_id = cur;
                    a.p_stop = s.p_stop;
                    count(static_cast<bool>(act_w.write(a)), st.actions);
                    if (s.complete && cur != 0) {
                        msg::StopEvent ev;
                        ev.agent_id = id;
                        ev.epoch = epoch;
                        ev.instruction_id = cur;
                        ev.step = k;
                        ev.p_stop = s.p_stop;
                        ev.stamp_ns = wall_ns();
                        count(static_cast<bool>(stop_w.write(ev)), st.stop_events);
                        cur = 0;
                    }
                }
                ++st.steps;
            }
            ++st.episodes;
            ++episode_no;
            if (o.log)
                o.log("episode " + std::to_string(e.id) + " published as episode " + std::to_string(episode_no - 1) +
                      " (" + std::to_string(steps) + " steps)");
        }
    } while (o.loop && !(stop != nullptr && stop->load()));
    // Reliable readers get everything before the writers go.
    (void)obs_w.wait_for_acknowledgments(2s);
    (void)act_w.wait_for_acknowledgments(2s);
    (void)ins_w.wait_for_acknowledgments(2s);
    (void)stop_w.wait_for_acknowledgments(2s);
    st.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return st;
}

}  // namespace i2a::trainer
