// i2a-bench-controller: runs the controller benchmark and prints a table or JSON.
#include <CLI/CLI.hpp>
#include <iostream>

#include "controller_bench.hpp"

int main(int argc, char** argv) {
    try {
        CLI::App app{"Controller step time against its roofline (single thread)"};
        i2a::bench::ControllerBenchOptions options;
        bool json = false;
        app.add_flag("--json", json, "print the result as JSON");
        app.add_option("--preset", options.presets,
                       "tiny, size1m, size12m, size25m, size50m, size200m or size800m (default: all but size800m)");
        app.add_option("--simd", options.simd, "auto, portable, avx2 or avx512 (default: I2A_SIMD, else the fastest)");
        app.add_option("--precision", options.precisions, "fp32, bf16 or int8 (default: all)");
        app.add_option("--batch", options.batches, "agents stepped together (default: 1 and 8)");
        app.add_option("--seconds", options.seconds_per_row, "timing per row")->check(CLI::PositiveNumber);
        app.add_option("--seed", options.seed, "weights and observations seed");
        bool no_baseline = false;
        app.add_flag("--no-baseline", no_baseline, "skip the plain Eigen fp32 GEMV reference");
        CLI11_PARSE(app, argc, argv);
        options.eigen_baseline = !no_baseline;
        const auto result = i2a::bench::run_controller_bench(options, json ? &std::cerr : &std::cout);
        if (json) {
            std::cout << result.dump(2) << "\n";
        } else {
            std::cout << "\n" << i2a::bench::format_controller_bench(result);
        }
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "i2a-bench-controller: " << e.what() << "\n";
        return 1;
    }
}
