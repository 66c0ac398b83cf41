// The kernel paths: which instructions this processor has, which paths this build compiled in, and the one
// path a model runs on (no silent fallback: a path that cannot run is an error naming what is missing).
#include <cstdlib>
#include <string>

#if defined(__x86_64__) && defined(__clang__) && __clang_major__ < 15
#include <cpuid.h>
#define I2A_CPUID_FALLBACK 1
#endif

#include "i2a/controller/controller.hpp"
#include "i2a/core/error.hpp"
#include "kernels.hpp"

namespace i2a::controller {

namespace detail {

SimdPath parse_simd_path(std::string_view text, const std::string& key) {
    for (SimdPath p : {SimdPath::automatic, SimdPath::portable, SimdPath::avx2, SimdPath::avx512}) {
        if (text == to_string(p)) return p;
    }
    throw ConfigError("", 0, key,
                      "unknown SIMD path '" + std::string(text) + "' (known: auto, portable, avx2, avx512)");
}

const CpuFeatures& cpu_features() noexcept {
    static const CpuFeatures f = [] {
        CpuFeatures c;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
        // libgcc's checks include the operating system's support (XSAVE state) for the wider registers.
        __builtin_cpu_init();
        c.sse4_2 = __builtin_cpu_supports("sse4.2");
        c.avx = __builtin_cpu_supports("avx");
        c.avx2 = __builtin_cpu_supports("avx2");
        c.fma = __builtin_cpu_supports("fma");
#ifdef I2A_CPUID_FALLBACK
        // clang before 15 knows neither "f16c" nor "avxvnni" here: the CPUID bits (CPUID.1:ECX[29],
        // CPUID.(7,1):EAX[4]), usable only where the AVX state is (which `avx` says).
        unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
        c.f16c = c.avx && __get_cpuid(1, &eax, &ebx, &ecx, &edx) && (ecx >> 29 & 1u);
        c.avx_vnni = c.avx && __get_cpuid_count(7, 1, &eax, &ebx, &ecx, &edx) && (eax >> 4 & 1u);
#else
        c.f16c = __builtin_cpu_supports("f16c");
#endif
        c.avx512f = __builtin_cpu_supports("avx512f");
        c.avx512bw = __builtin_cpu_supports("avx512bw");
        c.avx512dq = __builtin_cpu_supports("avx512dq");
        c.avx512vl = __builtin_cpu_supports("avx512vl");
        c.avx512_bf16 = __builtin_cpu_supports("avx512bf16");
        c.avx512_vnni = __builtin_cpu_supports("avx512vnni");
#ifndef I2A_CPUID_FALLBACK
        c.avx_vnni = __builtin_cpu_supports("avxvnni");
#endif
#endif
        return c;
    }();
    return f;
}

std::vector<std::pair<const char*, bool>> CpuFeatures::named() const {
    return {{"sse4_2", sse4_2},
            {"avx", avx},
            {"avx2", avx2},
            {"fma", fma},
            {"f16c", f16c},
            {"avx512f", avx512f},
            {"avx512bw", avx512bw},
            {"avx512dq", avx512dq},
            {"avx512vl", avx512vl},
            {"avx512_bf16", avx512_bf16},
            {"avx512_vnni", avx512_vnni},
            {"avx_vnni", avx_vnni}};
}

bool compiled_in(SimdPath path, Precision precision) noexcept {
    (void)precision;
    switch (path) {
        case SimdPath::automatic:
        case SimdPath::portable:
            return true;
        case SimdPath::avx2:
#if defined(I2A_HAVE_AVX2)
            return true;
#else
            return false;
#endif
        case SimdPath::avx512:
#if defined(I2A_HAVE_AVX512_F32)
            if (precision == Precision::fp32) return true;
#endif
#if defined(I2A_HAVE_AVX512_F32) && defined(I2A_HAVE_AVX512_BF16)
            if (precision == Precision::bf16) return true;
#endif
#if defined(I2A_HAVE_AVX512_F32) && defined(I2A_HAVE_AVX512_INT8)
            if (precision == Precision::int8) return true;
#endif
            return false;
    }
    return false;
}

std::string missing_instructions(SimdPath path, Precision precision, const CpuFeatures& cpu) {
    std::vector<std::pair<const char*, bool>> need;
    if (path == SimdPath::avx2) need = {{"avx2", cpu.avx2}, {"fma", cpu.fma}};
    if (path == SimdPath::avx512) {
        need = {{"avx512f", cpu.avx512f},
                {"avx512bw", cpu.avx512bw},
                {"avx512dq", cpu.avx512dq},
                {"avx512vl", cpu.avx512vl},
                {"fma", cpu.fma}};
        if (precision == Precision::bf16) need.emplace_back("avx512_bf16", cpu.avx512_bf16);
        if (precision == Precision::int8) need.emplace_back("avx512_vnni", cpu.avx512_vnni);
    }
    std::string missing;
    for (const auto& [name, present] : need) {
        if (!present) missing += (missing.empty() ? "" : ", ") + std::string(name);
    }
    return missing;
}

std::string unavailable_reason(SimdPath path, Precision precision, const CpuFeatures& cpu) {
    if (const std::string missing = missing_instructions(path, precision, cpu); !missing.empty()) {
        return "this processor lacks " + missing;
    }
    if (!compiled_in(path, precision)) {
        return std::string("the ") + to_string(path) + " kernels for " + to_string(precision) +
               " weights were not compiled in (the compiler lacked the instruction-set flags)";
    }
    return "";
}

SimdPath resolve_simd_path(SimdPath requested, Precision precision, const char* environment, const CpuFeatures& cpu) {
    std::string key = "simd";
    if (requested == SimdPath::automatic && environment != nullptr && *environment != '\0') {
        key = "I2A_SIMD";
        requested = parse_simd_path(environment, key);
    }
    if (requested == SimdPath::automatic) {
        for (SimdPath p : {SimdPath::avx512, SimdPath::avx2}) {
            if (unavailable_reason(p, precision, cpu).empty()) return p;
        }
        return SimdPath::portable;
    }
    if (const std::string why = unavailable_reason(requested, precision, cpu); !why.empty()) {
        throw ConfigError("", 0, key,
                          std::string("the ") + to_string(requested) + " path cannot run " + to_string(precision) +
                              " weights here: " + why);
    }
    return requested;
}

}  // namespace detail

const char* to_string(SimdPath path) noexcept {
    switch (path) {
        case SimdPath::automatic:
            return "auto";
        case SimdPath::portable:
            return "portable";
        case SimdPath::avx2:
            return "avx2";
        case SimdPath::avx512:
            return "avx512";
    }
    return "?";
}

SimdPath parse_simd_path(std::string_view text) { return detail::parse_simd_path(text, "simd"); }

bool simd_path_available(SimdPath path, Precision precision, std::string* why) {
    const std::string reason = detail::unavailable_reason(path, precision, detail::cpu_features());
    if (why != nullptr) *why = reason;
    return reason.empty();
}

SimdPath resolve_simd_path(SimdPath requested, Precision precision) {
    return detail::resolve_simd_path(requested, precision, std::getenv("I2A_SIMD"), detail::cpu_features());
}

std::vector<std::string> cpu_simd_flags() {
    std::vector<std::string> out;
    for (const auto& [name, present] : detail::cpu_features().named()) {
        if (present) out.emplace_back(name);
    }
    return out;
}

}  // namespace i2a::controller
