// A small safetensors reader/writer (the format: 8-byte little-endian header length, a JSON header naming
// each tensor's dtype, shape and byte range, then the raw little-endian data).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace i2a::controller::detail {

struct RawTensor {
    std::string dtype;  ///< "F32", "BF16", ...
    std::vector<std::int64_t> shape;
    std::vector<unsigned char> bytes;
};

struct SafetensorsContents {
    std::map<std::string, RawTensor> tensors;
    std::map<std::string, std::string> metadata;
};

/// Bytes per element of a safetensors dtype, or 0 when the dtype is unknown.
std::size_t dtype_size(const std::string& dtype) noexcept;

/// Reads and checks the container (header, byte ranges, sizes). Throws i2a::Error "<path>: ..." naming the
/// tensor or header field at fault.
SafetensorsContents read_safetensors(const std::string& path);

/// Writes tensors in name order with a space-padded header (8-byte aligned data), through a temporary file
/// renamed into place so that a failed write never leaves a partial file at `path`. Throws i2a::Error.
void write_safetensors(const std::string& path, const SafetensorsContents& contents);

}  // namespace i2a::controller::detail
