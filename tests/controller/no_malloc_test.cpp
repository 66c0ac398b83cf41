// Steps allocate nothing: Eigen's run-time malloc guard (live in this build of the library) and a counting
// global operator new both watch every step.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

#include "i2a/controller/controller.hpp"
#include "simd_paths.hpp"
#include "test_support.hpp"

// The replacements below pair malloc with free on purpose; GCC flags that pairing in general.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
    const std::size_t al = static_cast<std::size_t>(a);
    if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace i2a::controller::test {
namespace {

// Turns both guards on for a scope.
struct NoAllocation {
    NoAllocation() {
        g_allocations = 0;
        Eigen::internal::set_is_malloc_allowed(false);
        g_counting = true;
    }
    ~NoAllocation() {
        g_counting = false;
        Eigen::internal::set_is_malloc_allowed(true);
    }
};

TEST(NoMalloc, GuardsAreLive) {
    {
        NoAllocation guard;
        // A direct call (a new-expression could be elided by the optimiser).
        void* p = ::operator new(16);
        __asm__ volatile("" : : "r"(p) : "memory");
        ::operator delete(p);
        EXPECT_EQ(g_allocations.load(), 1) << "the counting operator new sees allocations";
    }
    EXPECT_DEATH(
        {
            Eigen::internal::set_is_malloc_allowed(false);
            Eigen::VectorXf v(1000);
            v.setZero();
        },
        "heap allocation is forbidden");
}

TEST(NoMalloc, StepsAllocateNothing) {
    const HyperParams hp = sizes("tiny", 24, 6, 2, true);
    for (Precision p : {Precision::fp32, Precision::bf16, Precision::int8}) {
        for (SimdPath path : all_paths()) {
            if (!runs_here(path, p)) continue;
            const auto model = Model::create(hp, perturbed_weights(hp, 2), ModelOptions{p, path});
            ControllerOptions co;
            co.compute_value = true;
            co.strict = true;
            co.stop_threshold = 0.6f;
            constexpr int n = 10;  // beyond one chunk of 8
            Controller batch(model, co, n);
            Controller single(model, co);
            const auto obs = observations(hp.obs_dim, n, 3);
            std::vector<std::vector<std::uint8_t>> imgs;
            for (int i = 0; i < n; ++i) imgs.push_back(image(hp, i));
            std::vector<Observation> views;
            std::vector<Setpoint> sps;
            for (int i = 0; i < n; ++i) {
                views.push_back(view(obs[i], &imgs[i], &hp));
                sps.push_back(i % 2 ? instruction(i, hp.embed_dim, i) : Setpoint{});
            }
            views[3].size = 1;  // one refused agent on the way
            std::vector<StepResult> out(n);
            long steps = 0;
            {
                NoAllocation guard;
                for (int t = 0; t < 20; ++t) {
                    if (t == 7) sps[1] = instruction(100 + t, hp.embed_dim, t);
                    (void)batch.step_batch(views.data(), sps.data(), out.data(), n);
                    const StepResult r = single.step(views[0], sps[1]);
                    steps += r.ok();
                    if (t == 10) {
                        batch.reset(2);
                        single.reset_all();
                    }
                }
            }
            EXPECT_EQ(g_allocations.load(), 0) << to_string(p) << " " << to_string(path);
            EXPECT_EQ(steps, 20);
            EXPECT_EQ(out[3].status, StepStatus::observation_size);
        }
    }
}

}  // namespace
}  // namespace i2a::controller::test
