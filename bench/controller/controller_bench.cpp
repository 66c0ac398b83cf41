// The controller benchmark: rows of (preset, precision, batch) with their roofline bound.
#include "controller_bench.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <ostream>
#include <random>
#include <sstream>

#include "i2a/controller/controller.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/core/error.hpp"
#include "machine_peaks.hpp"

namespace i2a::bench {

namespace ctl = i2a::controller;

namespace {

constexpr int kRepeats = 5;
// The environment a benchmark model is sized for: 64 vector features, 18 discrete actions (Atari's full set).
constexpr int kObsDim = 64;
constexpr int kActions = 18;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// CPU time of this thread: on a shared machine it leaves out the time the scheduler gave to others.
double thread_cpu_now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A measurement in wall-clock and thread-CPU terms (medians of kRepeats).
struct Rate {
    double wall = 0.0;
    double cpu = 0.0;
};

// Calls run() kRepeats times; `amount` per call (bytes or operations) over the time taken, in units of 1e9/s.
template <class Run>
Rate measure_rate(double amount, Run run) {
    std::vector<double> wall, cpu;
    for (int r = 0; r < kRepeats; ++r) {
        const double t0 = now(), c0 = thread_cpu_now();
        run();
        wall.push_back(amount / (now() - t0) / 1e9);
        cpu.push_back(amount / std::max(1e-9, thread_cpu_now() - c0) / 1e9);
    }
    return {median(wall), median(cpu)};
}

// Triad bandwidth in GB/s over three arrays totalling `bytes` (at least 48 KiB), with the widest loads `path` has.
Rate triad_gbps(std::size_t bytes, ctl::SimdPath path) {
    detail::TriadFn fn = detail::triad_portable;
#if defined(I2A_BENCH_AVX2)
    if (path == ctl::SimdPath::avx2) fn = detail::triad_avx2;
#endif
#if defined(I2A_BENCH_AVX512)
    if (path == ctl::SimdPath::avx512) fn = detail::triad_avx512;
#endif
    (void)path;
    const std::size_t n = std::max<std::size_t>(4096, bytes / 12 / 16 * 16);
    struct Free {
        void operator()(float* p) const { std::free(p); }
    };
    auto alloc = [n] { return std::unique_ptr<float, Free>(static_cast<float*>(std::aligned_alloc(64, n * 4))); };
    auto a = alloc(), b = alloc(), c = alloc();
    std::fill_n(a.get(), n, 0.0f);
    std::fill_n(b.get(), n, 1.0f);
    std::fill_n(c.get(), n, 2.0f);
    // Enough passes for ~20 ms per repeat.
    fn(a.get(), b.get(), c.get(), n, 1);
    const double t0 = now();
    fn(a.get(), b.get(), c.get(), n, 1);
    const int reps = std::max(1, static_cast<int>(0.02 / std::max(1e-7, now() - t0)));
    return measure_rate(12.0 * static_cast<double>(n) * reps, [&] { fn(a.get(), b.get(), c.get(), n, reps); });
}

Rate peak_gops(detail::PeakFn fn) {
    constexpr long kIters = 2000000;
    const double ops = fn(100000) / 100000 * kIters;
    return measure_rate(ops, [&] { (void)fn(kIters); });
}

// The single-core peaks of the arithmetic one path's kernels use, measured when a row first needs them.
struct Peaks {
    Rate fp32, bf16, int8;
    std::string fp32_kind, bf16_kind, int8_kind;
};

Peaks measure_peaks(ctl::SimdPath path) {
    Peaks p;
    switch (path) {
        case ctl::SimdPath::avx512:
#if defined(I2A_BENCH_AVX512)
            p.fp32 = peak_gops(detail::fma_peak_avx512), p.fp32_kind = "avx512-fma";
            // The bf16 and int8 kernels of the AVX-512 path need AVX512_BF16 and AVX512_VNNI (the model refused them
            // otherwise); their peaks are measured only where they run.
            p.bf16 = p.int8 = p.fp32, p.bf16_kind = p.int8_kind = p.fp32_kind;
            if (ctl::simd_path_available(path, ctl::Precision::bf16)) {
                p.bf16 = peak_gops(detail::bf16_peak_avx512), p.bf16_kind = "avx512-bf16-dot";
            }
            if (ctl::simd_path_available(path, ctl::Precision::int8)) {
                p.int8 = peak_gops(detail::vnni_peak_avx512), p.int8_kind = "avx512-vnni-dot";
            }
            return p;
#else
            break;
#endif
        case ctl::SimdPath::avx2:
#if defined(I2A_BENCH_AVX2)
            // bf16 weights are widened to fp32 and multiplied by FMA: the FMA peak is theirs too.
            p.fp32 = p.bf16 = peak_gops(detail::fma_peak_avx2);
            p.fp32_kind = "avx2-fma", p.bf16_kind = "avx2-fma (bf16 widened)";
            p.int8 = peak_gops(detail::int8_peak_avx2), p.int8_kind = "avx2-maddubs";
            return p;
#else
            break;
#endif
        case ctl::SimdPath::portable:
        case ctl::SimdPath::automatic:
            break;
    }
    p.fp32 = p.bf16 = p.int8 = peak_gops(detail::fma_peak_portable);
    p.fp32_kind = p.bf16_kind = p.int8_kind = "portable-scalar-fma";
    return p;
}

// Each path's peaks, measured once per run.
class PeakCache {
  public:
    const Peaks& at(ctl::SimdPath path) {
        auto& slot = peaks_[static_cast<int>(path)];
        if (!slot.measured) slot = {true, measure_peaks(path)};
        return slot.peaks;
    }

  private:
    struct Slot {
        bool measured = false;
        Peaks peaks;
    };
    Slot peaks_[4];
};

// The processor's model name (Linux: /proc/cpuinfo), "unknown" elsewhere.
std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
        }
    }
    return "unknown";
}

// The reference the kernels are measured against: the step's matrix-vector products (every layer a step
// reads, batch 1) as plain Eigen fp32 row-major GEMV, compiled with the project's default flags. It leaves out
// the element-wise work, so it is a lower bound on a plain Eigen step.
nlohmann::json eigen_gemv_baseline(const std::string& preset, const ctl::HyperParams& hp, const ctl::Weights& w,
                                   double seconds) {
    using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    std::vector<Matrix> mats;
    for (const auto& spec : ctl::tensor_specs(hp)) {
        const std::string& n = spec.name;
        if (n.size() < 7 || n.compare(n.size() - 7, 7, ".weight") != 0 || n.rfind("value.", 0) == 0) continue;
        const ctl::Tensor& t = w.at(n);
        // Dense [out, in]; block-diagonal [G, out, in] as G matrices; conv [out, in, 4, 4] as [out, in * 16].
        const std::int64_t groups = t.shape.size() == 3 ? t.shape[0] : 1;
        const std::int64_t rows = t.shape.size() == 3 ? t.shape[1] : t.shape[0];
        const auto cols = static_cast<std::int64_t>(t.numel() / static_cast<std::size_t>(groups * rows));
        for (std::int64_t g = 0; g < groups; ++g) {
            mats.push_back(Eigen::Map<const Matrix>(t.data.data() + g * rows * cols, rows, cols));
        }
    }
    std::vector<Eigen::VectorXf> xs, ys;
    for (const auto& m : mats) {
        xs.push_back(Eigen::VectorXf::Ones(m.cols()));
        ys.push_back(Eigen::VectorXf::Zero(m.rows()));
    }
    auto step = [&] {
        for (std::size_t i = 0; i < mats.size(); ++i) ys[i].noalias() = mats[i] * xs[i];
    };
    step();
    const double t0 = now();
    step();
    const long n = std::max(3L, static_cast<long>(seconds / kRepeats / std::max(1e-7, now() - t0)));
    std::vector<double> wall, cpu;
    for (int r = 0; r < kRepeats; ++r) {
        const double w0 = now(), c0 = thread_cpu_now();
        for (long i = 0; i < n; ++i) step();
        wall.push_back((now() - w0) / static_cast<double>(n) * 1e3);
        cpu.push_back((thread_cpu_now() - c0) / static_cast<double>(n) * 1e3);
    }
    return {{"preset", preset},
            {"what", "plain Eigen fp32 GEMV of every layer a step reads, batch 1 (no element-wise work)"},
            {"ms_per_step", median(wall)},
            {"cpu_ms_per_step", median(cpu)}};
}

// Every preset but size800m, whose fp32 weights alone take several GB (it runs when asked for by name).
std::vector<std::string> default_presets() {
    std::vector<std::string> out;
    for (const auto& p : ctl::preset_names()) {
        if (p != "size800m") out.push_back(p);
    }
    return out;
}

ctl::HyperParams bench_sizes(const std::string& preset) {
    ctl::HyperParams hp = ctl::hparams_preset(preset);
    hp.obs_dim = kObsDim;
    hp.discrete_actions = kActions;
    return hp;
}

struct Timing {
    double ms_per_step;      // wall clock, median of the repeats
    double cpu_ms_per_step;  // thread CPU time, median of the repeats
    std::vector<double> repeats_ms;
};

Timing time_steps(ctl::Controller& c, const std::vector<ctl::Observation>& obs, const std::vector<ctl::Setpoint>& sps,
                  double seconds) {
    std::vector<ctl::StepResult> out(obs.size());
    auto step = [&] {
        if (c.step_batch(obs.data(), sps.data(), out.data(), obs.size()) != ctl::StepStatus::ok) {
            throw Error("bench: a controller step was refused");
        }
    };
    const double w0 = now();
    int warm = 0;
    while (warm < 5 || now() - w0 < 0.05 * seconds) step(), ++warm;
    const double per = (now() - w0) / warm;
    const long n = std::max(3L, static_cast<long>(seconds / kRepeats / per));
    Timing t{};
    std::vector<double> cpu;
    for (int r = 0; r < kRepeats; ++r) {
        const double t0 = now(), c0 = thread_cpu_now();
        for (long i = 0; i < n; ++i) step();
        t.repeats_ms.push_back((now() - t0) / static_cast<double>(n) * 1e3);
        cpu.push_back((thread_cpu_now() - c0) / static_cast<double>(n) * 1e3);
    }
    t.ms_per_step = median(t.repeats_ms);
    t.cpu_ms_per_step = median(cpu);
    return t;
}

}  // namespace

nlohmann::json run_controller_bench(const ControllerBenchOptions& options, std::ostream* progress) {
    const std::vector<std::string> presets = options.presets.empty() ? default_presets() : options.presets;
    const std::vector<std::string> precisions =
        options.precisions.empty() ? std::vector<std::string>{"fp32", "bf16", "int8"} : options.precisions;
    const std::vector<int> batches = options.batches.empty() ? std::vector<int>{1, 8} : options.batches;
    for (const auto& p : presets) (void)ctl::hparams_preset(p);
    for (const auto& p : precisions) (void)ctl::parse_precision(p);
    for (int b : batches) {
        if (b < 1 || b > 64) throw Error("bench controller: batch " + std::to_string(b) + " is outside [1, 64]");
    }
    if (!(options.seconds_per_row > 0.0)) throw Error("bench controller: seconds per row must be positive");
    const ctl::SimdPath requested =
        options.simd.empty() ? ctl::SimdPath::automatic : ctl::parse_simd_path(options.simd);
    // Every precision's path first (I2A_SIMD or the option naming one this machine cannot run fails here, not after
    // minutes of rows).
    std::vector<ctl::SimdPath> paths;
    for (const auto& p : precisions) paths.push_back(ctl::resolve_simd_path(requested, ctl::parse_precision(p)));
    const bool one_path = std::all_of(paths.begin(), paths.end(), [&](ctl::SimdPath p) { return p == paths[0]; });

    PeakCache peak_cache;
    const Peaks& peaks = peak_cache.at(paths[0]);
    nlohmann::json result;
    const char* env = std::getenv("I2A_SIMD");
    result["simd"] = one_path ? ctl::to_string(paths[0]) : "mixed (see rows)";
    result["simd_requested"] = requested != ctl::SimdPath::automatic ? ctl::to_string(requested)
                               : env != nullptr && *env != '\0'      ? std::string("I2A_SIMD=") + env
                                                                     : std::string("auto");
    result["cpu_model"] = cpu_model();
    result["cpu_flags"] = ctl::cpu_simd_flags();
    result["peak_gflops"] = peaks.fp32.wall;
    result["peak_gflops_cpu"] = peaks.fp32.cpu;
    result["peak_kind"] = peaks.fp32_kind;
    result["peak_gflops_bf16_dot"] = peaks.bf16.wall;
    result["peak_kind_bf16"] = peaks.bf16_kind;
    result["peak_gops_int8_dot"] = peaks.int8.wall;
    result["peak_kind_int8"] = peaks.int8_kind;
    result["threads"] = 1;
    result["observation_dim"] = kObsDim;
    result["discrete_actions"] = kActions;
    result["value_head"] = false;
    result["bound_note"] =
        "bound_ms = max(weight_bytes / bandwidth, flops / peak); the bandwidth is a STREAM triad over a working set "
        "of weight_bytes, measured just before the row; the peak is that of the arithmetic the kernel uses "
        "on the row's SIMD path (fp32 FMA, bf16 dot product or int8 dot product on avx512; FMA for fp32 and widened "
        "bf16 and VPMADDUBSW/VPMADDWD for int8 on avx2; scalar FMA on portable). ms_per_step, bandwidth and peaks are "
        "wall-clock; the *_cpu "
        "fields are the same measured in this thread's CPU time (they differ when the machine is shared).";
    result["rows"] = nlohmann::json::array();
    double largest_ws = 0.0;

    ctl::HashingEncoder encoder;
    result["baseline_rows"] = nlohmann::json::array();
    for (const auto& preset : presets) {
        const ctl::HyperParams hp = bench_sizes(preset);
        const ctl::Weights weights = ctl::Weights::random(hp, options.seed);
        if (options.eigen_baseline) {
            result["baseline_rows"].push_back(eigen_gemv_baseline(preset, hp, weights, options.seconds_per_row));
            if (progress) {
                const auto& b = result["baseline_rows"].back();
                *progress << preset << " plain Eigen fp32 GEMV baseline, batch 1: " << b["ms_per_step"].get<double>()
                          << " ms/step (cpu " << b["cpu_ms_per_step"].get<double>() << ")\n";
            }
        }
        for (const auto& precision_name : precisions) {
            ctl::ModelOptions mo;
            mo.precision = ctl::parse_precision(precision_name);
            mo.simd = requested;
            const auto model = ctl::Model::create(hp, weights, mo);
            const std::size_t bytes = model->step_weight_bytes(false);
            const Rate bw = triad_gbps(bytes, model->simd_path());
            if (static_cast<double>(bytes) >= largest_ws) {
                largest_ws = static_cast<double>(bytes);
                result["bandwidth_gbps"] = bw.wall;
                result["bandwidth_gbps_cpu"] = bw.cpu;
                result["bandwidth_working_set_bytes"] = bytes;
            }
            const Peaks& row_peaks = peak_cache.at(model->simd_path());
            const bool fp32 = mo.precision == ctl::Precision::fp32, bf16 = mo.precision == ctl::Precision::bf16;
            const Rate peak = fp32 ? row_peaks.fp32 : bf16 ? row_peaks.bf16 : row_peaks.int8;
            const std::string& peak_kind = fp32   ? row_peaks.fp32_kind
                                           : bf16 ? row_peaks.bf16_kind
                                                  : row_peaks.int8_kind;
            for (int batch : batches) {
                ctl::ControllerOptions co;
                co.seed = options.seed;
                ctl::Controller c(model, co, static_cast<std::size_t>(batch));
                std::mt19937_64 gen(options.seed + static_cast<std::uint64_t>(batch));
                std::normal_distribution<float> nd(0.0f, 1.0f);
                std::vector<std::vector<float>> features(batch, std::vector<float>(kObsDim));
                std::vector<ctl::Observation> obs(batch);
                std::vector<ctl::Setpoint> sps(batch);
                for (int b = 0; b < batch; ++b) {
                    for (auto& v : features[b]) v = nd(gen);
                    obs[b].features = features[b].data();
                    obs[b].size = features[b].size();
                    ctl::InstructionEncoder ie(encoder);
                    if (!ie.update(static_cast<std::uint64_t>(b + 1), "pick up the key and open the door").ok()) {
                        throw Error("bench controller: the hashing encoder failed");
                    }
                    sps[b] = ie.setpoint();
                }
                const Timing t = time_steps(c, obs, sps, options.seconds_per_row);
                const double flops = static_cast<double>(model->step_flops(false)) * batch;
                // Each agent reads its own latents' one-hot columns: a batch reads a little more than one agent.
                const std::size_t row_bytes = model->step_weight_bytes(false, static_cast<std::size_t>(batch));
                auto bound = [&](double gbps, double gops) {
                    return std::max(static_cast<double>(row_bytes) / (gbps * 1e9), flops / (gops * 1e9)) * 1e3;
                };
                const double bound_ms = bound(bw.wall, peak.wall);
                const double bound_cpu_ms = bound(bw.cpu, peak.cpu);
                nlohmann::json row = {{"preset", preset},
                                      {"precision", precision_name},
                                      {"batch", batch},
                                      {"simd", ctl::to_string(model->simd_path())},
                                      {"kernel", model->kernel_name()},
                                      {"ms_per_step", t.ms_per_step},
                                      {"cpu_ms_per_step", t.cpu_ms_per_step},
                                      {"steps_per_s", batch * 1e3 / t.ms_per_step},
                                      {"weight_bytes", row_bytes},
                                      {"flops", flops},
                                      {"bandwidth_gbps", bw.wall},
                                      {"peak_gflops", peak.wall},
                                      {"peak_kind", peak_kind},
                                      {"bound_ms", bound_ms},
                                      {"ratio_to_bound", t.ms_per_step / bound_ms},
                                      {"bandwidth_gbps_cpu", bw.cpu},
                                      {"peak_gflops_cpu", peak.cpu},
                                      {"bound_cpu_ms", bound_cpu_ms},
                                      {"ratio_to_bound_cpu", t.cpu_ms_per_step / bound_cpu_ms},
                                      {"repeats_ms", t.repeats_ms}};
                if (progress) *progress << format_controller_bench({{"rows", {row}}}) << std::flush;
                result["rows"].push_back(std::move(row));
            }
        }
    }
    return result;
}

std::string format_controller_bench(const nlohmann::json& result) {
    std::ostringstream out;
    char line[256];
    if (result.contains("simd")) {
        std::string flags;
        for (const auto& f : result.value("cpu_flags", nlohmann::json::array())) flags += " " + f.get<std::string>();
        out << "simd " << result.value("simd", "") << " (requested: " << result.value("simd_requested", "") << "); cpu "
            << result.value("cpu_model", "") << "; flags:" << flags << "\n";
    }
    if (result.contains("bandwidth_gbps")) {
        std::snprintf(line, sizeof line,
                      "bandwidth %.1f GB/s (triad, %.1f MB), peaks: fp32 %.1f GFLOP/s (%s), bf16 %.1f (%s), int8 %.1f "
                      "GOP/s (%s)\n",
                      result.value("bandwidth_gbps", 0.0), result.value("bandwidth_working_set_bytes", 0.0) / 1e6,
                      result.value("peak_gflops", 0.0), result.value("peak_kind", "").c_str(),
                      result.value("peak_gflops_bf16_dot", 0.0), result.value("peak_kind_bf16", "").c_str(),
                      result.value("peak_gops_int8_dot", 0.0), result.value("peak_kind_int8", "").c_str());
        out << line;
        std::snprintf(line, sizeof line, "%-8s %-5s %-8s %5s %9s %9s %8s %8s %7s %8s %6s %9s %6s\n", "preset", "prec",
                      "simd", "batch", "ms/step", "steps/s", "MB", "MFLOP", "GB/s", "bound", "ratio", "cpu ms",
                      "cpu r");
        out << line;
    }
    for (const auto& r : result.value("rows", nlohmann::json::array())) {
        std::snprintf(line, sizeof line, "%-8s %-5s %-8s %5d %9.4f %9.0f %8.2f %8.2f %7.1f %8.4f %6.2f %9.4f %6.2f\n",
                      r.value("preset", "").c_str(), r.value("precision", "").c_str(), r.value("simd", "").c_str(),
                      r.value("batch", 0), r.value("ms_per_step", 0.0), r.value("steps_per_s", 0.0),
                      r.value("weight_bytes", 0.0) / 1e6, r.value("flops", 0.0) / 1e6, r.value("bandwidth_gbps", 0.0),
                      r.value("bound_ms", 0.0), r.value("ratio_to_bound", 0.0), r.value("cpu_ms_per_step", 0.0),
                      r.value("ratio_to_bound_cpu", 0.0));
        out << line;
    }
    for (const auto& b : result.value("baseline_rows", nlohmann::json::array())) {
        std::snprintf(line, sizeof line, "%-8s plain Eigen fp32 GEMV reference, batch 1: %.4f ms/step (cpu %.4f)\n",
                      b.value("preset", "").c_str(), b.value("ms_per_step", 0.0), b.value("cpu_ms_per_step", 0.0));
        out << line;
    }
    return out.str();
}

}  // namespace i2a::bench
