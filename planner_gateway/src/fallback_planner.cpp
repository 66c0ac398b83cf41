// The `fallback` planner: which planner of the chain is in use, when it changes, and the bounded
// calls (with a latency budget) that let a hung planner be abandoned.
//
// A call's outcome is read from the member's own counters around it:
//   Ok       the member got an accepted reply (replies_ok went up)
//   Failed   it threw, or it counted a failure and got no accepted reply
//   Neutral  neither (a planner that makes no requests, an emit answered from the stored draft):
//            it neither resets nor adds to the run of failures
//   OverBudget / Busy   still running after latency_budget / its previous call is still running
// An emit that returns an instruction is never Failed: a failure counted meanwhile belongs to the
// advance running at the same time on the other thread.
#include "i2a/planner_gateway/fallback_planner.hpp"

#include <condition_variable>
#include <functional>
#include <thread>

#include "i2a/core/error.hpp"

namespace i2a::planner {

namespace {

// Runs one job at a time on its own thread; a job still running refuses the next.
class CallWorker {
  public:
    CallWorker() : thread_([this] { run(); }) {}
    ~CallWorker() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        thread_.join();
    }
    CallWorker(const CallWorker&) = delete;
    CallWorker& operator=(const CallWorker&) = delete;

    bool post(std::function<void()> job) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (busy_ || stop_) return false;
        job_ = std::move(job);
        busy_ = true;
        wake_.notify_all();
        return true;
    }

  private:
    void run() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            wake_.wait(lock, [this] { return stop_ || job_; });
            if (stop_) return;  // the owner interrupted its planners first: a pending job is not started
            std::function<void()> job = std::move(job_);
            job_ = nullptr;
            lock.unlock();
            job();  // catches everything itself
            lock.lock();
            busy_ = false;
        }
    }

    std::mutex mutex_;
    std::condition_variable wake_;
    std::function<void()> job_;
    bool busy_ = false;
    bool stop_ = false;
    std::thread thread_;  // last: starts after the state above exists
};

template <class R>
struct Pending {
    std::mutex mutex;
    std::condition_variable done_cv;
    bool done = false;
    bool threw = false;
    R value{};
};

PlannerMetrics metrics_of(const Planner& p) {
    try {
        return p.metrics();
    } catch (...) {
        return PlannerMetrics{};
    }
}

void add(PlannerMetrics& sum, const PlannerMetrics& m) {
    sum.advance_calls += m.advance_calls;
    sum.emit_calls += m.emit_calls;
    sum.requests += m.requests;
    sum.replies_ok += m.replies_ok;
    sum.retries += m.retries;
    sum.dropped += m.dropped;
    sum.drafts_from_store += m.drafts_from_store;
    sum.bad_frames += m.bad_frames;
    sum.prompt_tokens += m.prompt_tokens;
    sum.completion_tokens += m.completion_tokens;
    for (std::size_t i = 0; i < failure_kind_count; ++i) sum.failures[i] += m.failures[i];
}

}  // namespace

struct FallbackPlanner::Member {
    std::unique_ptr<Planner> planner;
    std::size_t index = 0;
    std::uint64_t threw = 0;  ///< exceptions caught around its calls (counted as `exception` failures)
    // Declared after the planner: destroyed (joined) before it.
    std::unique_ptr<CallWorker> advance_worker;
    std::unique_ptr<CallWorker> emit_worker;

    std::string name() const { return "#" + std::to_string(index) + " (" + std::string(planner->kind()) + ")"; }
};

FallbackPlanner::FallbackPlanner(FallbackConfig config, std::vector<std::unique_ptr<Planner>> chain) : config_(config) {
    if (chain.empty()) throw ConfigError("", 0, "planner.chain", "a fallback chain needs at least one planner");
    if (config_.failures < 1) throw ConfigError("", 0, "planner.failures", "must be at least 1");
    for (std::size_t i = 0; i < chain.size(); ++i) {
        if (!chain[i]) throw ConfigError("", 0, "planner.chain", "planner #" + std::to_string(i) + " is missing");
        auto m = std::make_unique<Member>();
        m->planner = std::move(chain[i]);
        m->index = i;
        if (config_.latency_budget.count() > 0) {
            m->advance_worker = std::make_unique<CallWorker>();
            m->emit_worker = std::make_unique<CallWorker>();
        }
        chain_.push_back(std::move(m));
    }
}

FallbackPlanner::~FallbackPlanner() {
    interrupt();  // calls still running on the workers return promptly; the workers join below
    chain_.clear();
}

std::size_t FallbackPlanner::active() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return active_;
}

template <class R, class F>
FallbackPlanner::Outcome FallbackPlanner::call(Member& member, bool is_advance, F&& fn, R& out) {
    const PlannerMetrics before = metrics_of(*member.planner);
    bool threw = false;
    if (!member.advance_worker) {
        try {
            out = fn(*member.planner);
        } catch (...) {
            threw = true;
        }
    } else {
        auto pending = std::make_shared<Pending<R>>();
        Planner* planner = member.planner.get();
        CallWorker& worker = is_advance ? *member.advance_worker : *member.emit_worker;
        const bool posted = worker.post([pending, planner, fn] {
            R value{};
            bool failed = false;
            try {
                value = fn(*planner);
            } catch (...) {
                failed = true;
            }
            std::lock_guard<std::mutex> lock(pending->mutex);
            pending->value = std::move(value);
            pending->threw = failed;
            pending->done = true;
            pending->done_cv.notify_all();
        });
        if (!posted) return Outcome::Busy;
        std::unique_lock<std::mutex> lock(pending->mutex);
        if (!pending->done_cv.wait_for(lock, config_.latency_budget, [&] { return pending->done; })) {
            return Outcome::OverBudget;
        }
        threw = pending->threw;
        out = std::move(pending->value);
    }
    if (threw) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++member.threw;
        return Outcome::Failed;
    }
    const PlannerMetrics after = metrics_of(*member.planner);
    if (after.replies_ok > before.replies_ok) return Outcome::Ok;
    if (after.total_failures() > before.total_failures()) return Outcome::Failed;
    return Outcome::Neutral;
}

void FallbackPlanner::note(std::string event) {
    // Caller holds mutex_.
    if (events_.size() >= 64) events_.erase(events_.begin());
    events_.push_back(std::move(event));
}

bool FallbackPlanner::record(std::size_t index, Outcome outcome, const char* what) {
    std::string why;
    if (outcome == Outcome::Failed) why = chain_[index]->planner->last_failure();
    std::lock_guard<std::mutex> lock(mutex_);
    if (outcome == Outcome::OverBudget) ++over_budget_;
    if (outcome == Outcome::Ok) consecutive_failures_ = 0;
    if (outcome == Outcome::Ok || outcome == Outcome::Neutral) return false;
    const std::string name = chain_[index]->name();
    switch (outcome) {
        case Outcome::OverBudget:
            last_failure_ = name + " " + what + " ran past latency_budget " +
                            std::to_string(config_.latency_budget.count()) + " ms (abandoned)";
            break;
        case Outcome::Busy:
            last_failure_ = name + " " + what + ": its previous call is still running";
            break;
        default:
            last_failure_ = name + " " + what + " failed" + (why.empty() ? std::string() : ": " + why);
            break;
    }
    if (index != active_) return false;  // the chain has moved on meanwhile
    ++consecutive_failures_;
    const bool now = outcome == Outcome::OverBudget || outcome == Outcome::Busy;
    if (!now && consecutive_failures_ < config_.failures) return false;
    if (active_ + 1 >= chain_.size()) return false;  // the last planner stays in use
    ++active_;
    ++switches_;
    const std::string reason =
        now ? "a call over the latency budget" : std::to_string(consecutive_failures_) + " failed calls in a row";
    consecutive_failures_ = 0;
    next_probe_ = Clock::now() + config_.retry_primary;
    note("fallback: " + name + " replaced by " + chain_[active_]->name() + " after " + reason + " (" + last_failure_ +
         ")");
    return true;
}

AdvanceResult FallbackPlanner::advance(const PlannerContext& context) {
    auto run = [context](Planner& p) { return p.advance(context); };
    std::size_t index = 0;
    bool probe = false;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        index = active_;
        if (index > 0 && Clock::now() >= next_probe_) {
            probe = true;
            ++probes_;
            next_probe_ = Clock::now() + config_.retry_primary;
        }
    }
    if (probe) {
        AdvanceResult result;
        const Outcome o = call(*chain_[0], true, run, result);
        if (o == Outcome::Ok || o == Outcome::Neutral) {
            std::lock_guard<std::mutex> lock(mutex_);
            const std::string from = chain_[active_]->name();
            active_ = 0;
            consecutive_failures_ = 0;
            ++returns_;
            note("fallback: " + chain_[0]->name() + " answered a probe; back to it from " + from);
            return result;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        if (o == Outcome::OverBudget) ++over_budget_;
    }
    AdvanceResult result;
    record(index, call(*chain_[index], true, run, result), "advance");
    return result;
}

EmitResult FallbackPlanner::emit(const PlannerContext& context) {
    auto run = [context](Planner& p) { return p.emit(context); };
    // A planner replaced during this emit gets no second chance here: the next one answers at once.
    for (std::size_t attempt = 0; attempt < chain_.size(); ++attempt) {
        const std::size_t index = active();
        EmitResult result;
        Outcome o = call(*chain_[index], false, run, result);
        if (o == Outcome::Failed && result.instruction) o = Outcome::Neutral;
        const bool moved = record(index, o, "emit");
        if (result.instruction || !moved) return result;
    }
    return {};
}

PlannerMetrics FallbackPlanner::metrics() const {
    PlannerMetrics sum;
    for (const auto& m : chain_) add(sum, metrics_of(*m->planner));
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& m : chain_) sum.failures[static_cast<std::size_t>(FailureKind::Exception)] += m->threw;
    sum.failures[static_cast<std::size_t>(FailureKind::Timeout)] += over_budget_;
    sum.fallback_switches = switches_;
    sum.fallback_returns = returns_;
    sum.fallback_probes = probes_;
    sum.fallback_over_budget = over_budget_;
    sum.fallback_active = active_;
    return sum;
}

PlannerState FallbackPlanner::state() const { return chain_[active()]->planner->state(); }

void FallbackPlanner::interrupt() noexcept {
    for (const auto& m : chain_) m->planner->interrupt();
}

std::string FallbackPlanner::last_failure() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_failure_;
}

std::vector<std::string> FallbackPlanner::take_events() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    out.swap(events_);
    return out;
}

}  // namespace i2a::planner
