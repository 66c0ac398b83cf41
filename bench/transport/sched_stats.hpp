// What the scheduler did to the benchmark's threads: the figures that tell apart two paths whose
// round trips differ (how often the ping thread slept, moved CPU, waited for one; how much CPU each
// process spent). Linux /proc; zeros where a file cannot be read.
#pragma once

#include <sys/types.h>

#include <cstdint>

namespace i2a::bench {

struct ThreadSched {
    std::uint64_t voluntary_switches = 0;    ///< the thread blocked (waits)
    std::uint64_t involuntary_switches = 0;  ///< the thread was preempted
    std::uint64_t migrations = 0;            ///< the thread moved to another CPU
    std::uint64_t run_ns = 0;                ///< time on a CPU
    std::uint64_t wait_ns = 0;               ///< time runnable but waiting for a CPU
};

/// The calling thread's counters (/proc/thread-self/sched and schedstat).
ThreadSched this_thread_sched();

/// CPU time of every thread of process `pid` so far, in nanoseconds (/proc/<pid>/task/*/schedstat).
std::uint64_t process_run_ns(pid_t pid);

}  // namespace i2a::bench
