// Choosing the kernel path: I2A_SIMD and ModelOptions::simd override the automatic choice, and a path that cannot
// run is an error that names what is missing, never a silent fallback.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "i2a/controller/config.hpp"
#include "i2a/controller/controller.hpp"
#include "i2a/core/error.hpp"
#include "kernels.hpp"
#include "simd_paths.hpp"
#include "test_support.hpp"

namespace i2a::controller::test {
namespace {

detail::CpuFeatures avx2_only() {
    detail::CpuFeatures c;
    c.sse4_2 = c.avx = c.avx2 = c.fma = c.f16c = true;
    return c;
}

detail::CpuFeatures avx512_without_vnni() {
    detail::CpuFeatures c = avx2_only();
    c.avx512f = c.avx512bw = c.avx512dq = c.avx512vl = true;
    return c;
}

detail::CpuFeatures everything() {
    detail::CpuFeatures c = avx512_without_vnni();
    c.avx512_bf16 = c.avx512_vnni = true;
    return c;
}

// The message of the ConfigError `f` throws, with its key checked.
template <class F>
std::string config_error(F f, const std::string& key) {
    try {
        f();
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), key);
        return e.what();
    }
    ADD_FAILURE() << "no ConfigError";
    return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Pure logic, on described processors: the fastest path each precision can run.
TEST(SimdPath, AutomaticPicksTheFastestPathTheProcessorRuns) {
    using detail::resolve_simd_path;
    const bool avx2 = detail::compiled_in(SimdPath::avx2, Precision::fp32);
    for (Precision p : {Precision::fp32, Precision::bf16, Precision::int8}) {
        EXPECT_EQ(resolve_simd_path(SimdPath::automatic, p, nullptr, detail::CpuFeatures{}), SimdPath::portable);
        EXPECT_EQ(resolve_simd_path(SimdPath::automatic, p, nullptr, avx2_only()),
                  avx2 ? SimdPath::avx2 : SimdPath::portable);
        EXPECT_EQ(resolve_simd_path(SimdPath::automatic, p, "", avx2_only()),
                  avx2 ? SimdPath::avx2 : SimdPath::portable)
            << "an empty I2A_SIMD is unset";
        if (detail::compiled_in(SimdPath::avx512, p)) {
            EXPECT_EQ(resolve_simd_path(SimdPath::automatic, p, nullptr, everything()), SimdPath::avx512);
        }
    }
    // AVX-512 without VNNI/BF16 (e.g. Skylake-SP): fp32 on AVX-512, bf16 and int8 on AVX2.
    if (detail::compiled_in(SimdPath::avx512, Precision::fp32) && avx2) {
        EXPECT_EQ(resolve_simd_path(SimdPath::automatic, Precision::fp32, nullptr, avx512_without_vnni()),
                  SimdPath::avx512);
        EXPECT_EQ(resolve_simd_path(SimdPath::automatic, Precision::int8, nullptr, avx512_without_vnni()),
                  SimdPath::avx2);
        EXPECT_EQ(resolve_simd_path(SimdPath::automatic, Precision::bf16, nullptr, avx512_without_vnni()),
                  SimdPath::avx2);
    }
}

TEST(SimdPath, OverridesAndTheirErrors) {
    using detail::resolve_simd_path;
    // The environment decides only when the option is automatic.
    EXPECT_EQ(resolve_simd_path(SimdPath::automatic, Precision::fp32, "portable", everything()), SimdPath::portable);
    EXPECT_EQ(resolve_simd_path(SimdPath::portable, Precision::fp32, "avx512", everything()), SimdPath::portable);
    EXPECT_TRUE(contains(
        config_error([] { (void)resolve_simd_path(SimdPath::automatic, Precision::fp32, "sse9", everything()); },
                     "I2A_SIMD"),
        "unknown SIMD path 'sse9' (known: auto, portable, avx2, avx512)"));
    // A path the processor lacks: the error names the path, the precision and the missing instructions.
    const std::string no_vnni = config_error(
        [] { (void)resolve_simd_path(SimdPath::automatic, Precision::int8, "avx512", avx512_without_vnni()); },
        "I2A_SIMD");
    EXPECT_TRUE(contains(no_vnni, "avx512 path cannot run int8 weights")) << no_vnni;
    EXPECT_TRUE(contains(no_vnni, "lacks avx512_vnni")) << no_vnni;
    const std::string no_avx2 = config_error(
        [] { (void)resolve_simd_path(SimdPath::avx2, Precision::fp32, nullptr, detail::CpuFeatures{}); }, "simd");
    EXPECT_TRUE(contains(no_avx2, "lacks avx2, fma")) << no_avx2;
    EXPECT_EQ(detail::missing_instructions(SimdPath::avx512, Precision::bf16, avx2_only()),
              "avx512f, avx512bw, avx512dq, avx512vl, avx512_bf16");
    EXPECT_EQ(detail::missing_instructions(SimdPath::portable, Precision::int8, detail::CpuFeatures{}), "");
    EXPECT_EQ(parse_simd_path("avx2"), SimdPath::avx2);
    EXPECT_TRUE(contains(config_error([] { (void)parse_simd_path("AVX2"); }, "simd"), "unknown SIMD path"));
}

// Sets I2A_SIMD for one scope (each test runs in its own process under ctest; the value is restored anyway).
class ScopedSimdEnv {
  public:
    explicit ScopedSimdEnv(const char* value) {
        if (const char* old = std::getenv("I2A_SIMD")) saved_ = old, had_ = true;
        ::setenv("I2A_SIMD", value, 1);
    }
    ~ScopedSimdEnv() {
        if (had_) {
            ::setenv("I2A_SIMD", saved_.c_str(), 1);
        } else {
            ::unsetenv("I2A_SIMD");
        }
    }

  private:
    std::string saved_;
    bool had_ = false;
};

// On this machine, through the public API: the environment reaches Model::create, the option beats it, and a bad
// value is refused at creation.
TEST(SimdPath, EnvironmentReachesTheModel) {
    const HyperParams hp = sizes("tiny");
    const Weights w = perturbed_weights(hp, 1);
    {
        ScopedSimdEnv env("portable");
        const auto m = Model::create(hp, w, ModelOptions{Precision::int8});
        EXPECT_EQ(m->simd_path(), SimdPath::portable);
        EXPECT_STREQ(m->kernel_name(), "portable");
        for (SimdPath p : all_paths()) {
            if (!simd_path_available(p, Precision::int8)) continue;
            EXPECT_EQ(Model::create(hp, w, ModelOptions{Precision::int8, p})->simd_path(), p)
                << "the option beats the environment";
        }
    }
    {
        ScopedSimdEnv env("neon");
        const std::string e = config_error([&] { (void)Model::create(hp, w); }, "I2A_SIMD");
        EXPECT_TRUE(contains(e, "unknown SIMD path 'neon'")) << e;
    }
    for (SimdPath p : all_paths()) {
        std::string why;
        const bool available = simd_path_available(p, Precision::bf16, &why);
        ScopedSimdEnv env(to_string(p));
        if (available) {
            EXPECT_TRUE(why.empty());
            EXPECT_EQ(Model::create(hp, w, ModelOptions{Precision::bf16})->simd_path(), p);
        } else {
            EXPECT_FALSE(why.empty());
            EXPECT_THROW((void)Model::create(hp, w, ModelOptions{Precision::bf16}), ConfigError) << to_string(p);
        }
    }
}

TEST(SimdPath, YamlKeyChoosesThePath) {
    const std::string env = "  observation: {dim: 8}\n  actions: {discrete: 3}\n";
    const ControllerConfig cfg = parse_controller_config("controller:\n  simd: portable\n" + env, "s.yaml");
    EXPECT_EQ(cfg.model.simd, SimdPath::portable);
    EXPECT_EQ(load_model(cfg)->simd_path(), SimdPath::portable);
    EXPECT_EQ(parse_controller_config("controller:\n" + env, "s.yaml").model.simd, SimdPath::automatic);
    try {
        (void)parse_controller_config("controller:\n  simd: avx1024\n" + env, "s.yaml");
        ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), "s.yaml");
        EXPECT_EQ(e.line(), 2);
        EXPECT_EQ(e.key(), "controller.simd");
    }
    for (SimdPath p : {SimdPath::avx2, SimdPath::avx512}) {
        const std::string text = std::string("controller:\n  precision: int8\n  simd: ") + to_string(p) + "\n" + env;
        if (simd_path_available(p, Precision::int8)) {
            EXPECT_EQ(parse_controller_config(text, "s.yaml").model.simd, p);
        } else {
            EXPECT_THROW((void)parse_controller_config(text, "s.yaml"), ConfigError) << to_string(p);
        }
    }
}

TEST(SimdPath, FlagsOfThisProcessor) {
    const auto flags = cpu_simd_flags();
    const auto has = [&flags](const char* f) { return std::find(flags.begin(), flags.end(), f) != flags.end(); };
    // A path that runs here needs its flags to be listed.
    if (simd_path_available(SimdPath::avx2, Precision::fp32)) {
        EXPECT_TRUE(has("avx2") && has("fma"));
    }
    if (simd_path_available(SimdPath::avx512, Precision::int8)) {
        EXPECT_TRUE(has("avx512f") && has("avx512_vnni"));
    }
    std::string why;
    EXPECT_TRUE(simd_path_available(SimdPath::portable, Precision::int8, &why));
    EXPECT_TRUE(why.empty());
}

}  // namespace
}  // namespace i2a::controller::test
