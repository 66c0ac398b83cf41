// bench_load — prints the load / soak figures of one vendor as JSON (load_bench.hpp):
//   bench_load [--vendor fastdds|cyclonedds] [--domain 231] [--agents 16] [--rate 100]
//              [--control-agents 32] [--control-rate 20] [--seconds 60]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "load_bench.hpp"

int main(int argc, char** argv) {
    i2a::bench::LoadOptions o;
    o.vendor = "fastdds";
    o.domain = 231;
    o.chat_agents = 16;
    o.duration = std::chrono::seconds(60);
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (i + 1 >= argc) {
            std::fprintf(stderr, "bench_load: %s needs a value\n", flag.c_str());
            return 2;
        }
        const char* v = argv[++i];
        char* end = nullptr;
        const double x = std::strtod(v, &end);
        const bool number = end != v && *end == '\0' && x >= 0;
        if (flag == "--vendor") {
            o.vendor = v;
        } else if (flag == "--domain" && number && x <= 232) {
            o.domain = static_cast<int>(x);
        } else if (flag == "--agents" && number && x >= 2 && x <= 64) {
            o.chat_agents = static_cast<std::size_t>(x);
        } else if (flag == "--rate" && number && x > 0 && x <= 10000) {
            o.chat_rate = x;
        } else if (flag == "--control-agents" && number && x >= 1 && x <= 1024) {
            o.control_agents = static_cast<std::size_t>(x);
        } else if (flag == "--control-rate" && number && x <= 100000) {
            o.control_rate = x;
        } else if (flag == "--seconds" && number && x > 0 && x <= 600) {
            o.duration = std::chrono::milliseconds(static_cast<long long>(x * 1000));
        } else {
            std::fprintf(stderr, "bench_load: bad flag or value: %s %s\n", flag.c_str(), v);
            return 2;
        }
    }
    o.room = "bench-load-" + o.vendor;
    try {
        const i2a::bench::LoadReport r = i2a::bench::run_load(o);
        std::printf("%s\n", i2a::bench::load_report_json(r).c_str());
        return r.error.empty() ? 0 : 4;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_load: %s\n", e.what());
        return 3;
    }
}
