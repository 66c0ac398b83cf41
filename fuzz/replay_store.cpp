// Fuzzes the trainer's replay store reader (trainer/src/replay.cpp) with arbitrary file contents:
// the episodes it holds, each checked against the file's dimensions, or an i2a::Error naming the
// file and record. (The trainer's checkpoint is a safetensors file, which fuzz_safetensors covers,
// a JSON state and libtorch's own optimiser archive.)
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "i2a/trainer/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const i2a::fuzz::InputFile file("replay.i2arep");
    const std::string& path = file.write(data, size);
    i2a::fuzz::expect_error_or_value([&] {
        const i2a::trainer::ReplayStore store = i2a::trainer::ReplayStore::load(path, 64);
        (void)store.total_steps();
        (void)store.labelled_steps();
    });
    return 0;
}
