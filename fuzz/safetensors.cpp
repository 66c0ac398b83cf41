// Fuzzes the safetensors reader (controller/src/safetensors.cpp) with arbitrary file contents:
// tensors whose byte ranges lie inside the file and match their shape and dtype, or an
// i2a::Error naming the tensor or header field.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const i2a::fuzz::InputFile file("weights.safetensors");
    const std::string& path = file.write(data, size);
    i2a::fuzz::expect_error_or_value([&] {
        const i2a::controller::detail::SafetensorsContents c = i2a::controller::detail::read_safetensors(path);
        for (const auto& [name, t] : c.tensors) {
            std::size_t elements = 1;
            for (const auto d : t.shape) {
                if (d < 0) std::abort();  // the reader promises non-negative dimensions
                elements *= static_cast<std::size_t>(d);
            }
            if (t.bytes.size() != elements * i2a::controller::detail::dtype_size(t.dtype)) std::abort();
        }
    });
    return 0;
}
