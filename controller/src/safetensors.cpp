// safetensors container: every malformed case is reported once, naming the tensor or header field.
#include "safetensors.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "i2a/core/error.hpp"

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "safetensors data is little-endian; this reader copies bytes as they are"
#endif

namespace i2a::controller::detail {

namespace {

// Headers beyond this are not a weights file the controller could use; refusing them avoids huge allocations
// on a corrupted length field.
constexpr std::uint64_t kMaxHeaderBytes = 100ull << 20;

[[noreturn]] void fail(const std::string& path, const std::string& message) { throw Error(path + ": " + message); }

std::string shape_text(const std::vector<std::int64_t>& shape) {
    std::string out = "[";
    for (std::size_t i = 0; i < shape.size(); ++i) out += (i ? ", " : "") + std::to_string(shape[i]);
    return out + "]";
}

}  // namespace

std::size_t dtype_size(const std::string& dtype) noexcept {
    if (dtype == "F64" || dtype == "I64" || dtype == "U64") return 8;
    if (dtype == "F32" || dtype == "I32" || dtype == "U32") return 4;
    if (dtype == "F16" || dtype == "BF16" || dtype == "I16" || dtype == "U16") return 2;
    if (dtype == "I8" || dtype == "U8" || dtype == "BOOL" || dtype == "F8_E4M3" || dtype == "F8_E5M2") return 1;
    return 0;
}

SafetensorsContents read_safetensors(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open the file");
    in.seekg(0, std::ios::end);
    const auto file_size = static_cast<std::uint64_t>(in.tellg());
    in.seekg(0);
    if (file_size < 8) fail(path, "truncated file: " + std::to_string(file_size) + " bytes, no header length");
    unsigned char len_bytes[8];
    in.read(reinterpret_cast<char*>(len_bytes), 8);
    std::uint64_t header_len = 0;
    for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | len_bytes[i];
    if (header_len > kMaxHeaderBytes) fail(path, "header length " + std::to_string(header_len) + " is not plausible");
    if (header_len > file_size - 8) {
        fail(path, "truncated file: the header needs " + std::to_string(header_len) + " bytes, the file has " +
                       std::to_string(file_size - 8) + " after the length");
    }
    std::string header(header_len, '\0');
    in.read(header.data(), static_cast<std::streamsize>(header_len));
    if (!in) fail(path, "cannot read the header");

    nlohmann::json json;
    try {
        json = nlohmann::json::parse(header);
    } catch (const nlohmann::json::exception& e) {
        fail(path, std::string("header is not valid JSON: ") + e.what());
    }
    if (!json.is_object()) fail(path, "header is not a JSON object");

    const std::uint64_t data_size = file_size - 8 - header_len;
    SafetensorsContents out;
    struct Range {
        std::uint64_t begin, end;
        std::string name;
    };
    std::vector<Range> ranges;
    for (auto it = json.begin(); it != json.end(); ++it) {
        const std::string& name = it.key();
        if (name == "__metadata__") {
            if (!it->is_object()) fail(path, "__metadata__ is not an object of strings");
            for (auto m = it->begin(); m != it->end(); ++m) {
                if (!m->is_string()) fail(path, "__metadata__ '" + m.key() + "' is not a string");
                out.metadata[m.key()] = m->get<std::string>();
            }
            continue;
        }
        const std::string where = "tensor '" + name + "': ";
        const auto& t = *it;
        if (!t.is_object()) fail(path, where + "header entry is not an object");
        if (!t.contains("dtype") || !t["dtype"].is_string()) fail(path, where + "no dtype string");
        if (!t.contains("shape") || !t["shape"].is_array()) fail(path, where + "no shape array");
        if (!t.contains("data_offsets") || !t["data_offsets"].is_array() || t["data_offsets"].size() != 2 ||
            !t["data_offsets"][0].is_number_unsigned() || !t["data_offsets"][1].is_number_unsigned()) {
            fail(path, where + "data_offsets is not a pair of non-negative integers");
        }
        RawTensor raw;
        raw.dtype = t["dtype"].get<std::string>();
        const std::size_t elem = dtype_size(raw.dtype);
        if (elem == 0) fail(path, where + "unknown dtype '" + raw.dtype + "'");
        std::uint64_t numel = 1;
        for (const auto& d : t["shape"]) {
            if (!d.is_number_unsigned()) fail(path, where + "shape holds a value that is not a non-negative integer");
            const auto v = d.get<std::uint64_t>();
            if (v != 0 && numel > std::numeric_limits<std::uint64_t>::max() / 8 / v)
                fail(path, where + "shape too large");
            numel *= v;
            raw.shape.push_back(static_cast<std::int64_t>(v));
        }
        const auto begin = t["data_offsets"][0].get<std::uint64_t>();
        const auto end = t["data_offsets"][1].get<std::uint64_t>();
        if (begin > end)
            fail(path,
                 where + "data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) + "] are reversed");
        if (end > data_size) {
            fail(path, where + "data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) +
                           "] run past the end of the data (" + std::to_string(data_size) + " bytes): truncated file");
        }
        if (end - begin != numel * elem) {
            fail(path, where + "shape " + shape_text(raw.shape) + " of " + raw.dtype + " needs " +
                           std::to_string(numel * elem) + " bytes but data_offsets give " +
                           std::to_string(end - begin));
        }
        raw.bytes.resize(end - begin);
        in.seekg(static_cast<std::streamoff>(8 + header_len + begin));
        in.read(reinterpret_cast<char*>(raw.bytes.data()), static_cast<std::streamsize>(raw.bytes.size()));
        if (!in) fail(path, where + "cannot read its data");
        ranges.push_back({begin, end, name});
        out.tensors.emplace(name, std::move(raw));
    }
    std::sort(ranges.begin(), ranges.end(), [](const Range& a, const Range& b) { return a.begin < b.begin; });
    for (std::size_t i = 1; i < ranges.size(); ++i) {
        if (ranges[i].begin < ranges[i - 1].end) {
            fail(path, "tensor '" + ranges[i].name + "': data overlaps tensor '" + ranges[i - 1].name + "'");
        }
    }
    return out;
}

void write_safetensors(const std::string& path, const SafetensorsContents& contents) {
    nlohmann::json header = nlohmann::json::object();
    std::uint64_t offset = 0;
    for (const auto& [name, t] : contents.tensors) {
        header[name] = {{"dtype", t.dtype}, {"shape", t.shape}, {"data_offsets", {offset, offset + t.bytes.size()}}};
        offset += t.bytes.size();
    }
    if (!contents.metadata.empty()) header["__metadata__"] = contents.metadata;
    std::string text = header.dump();
    // The format recommends 8-byte alignment of the data section; pad the header with spaces.
    text.append((8 - (8 + text.size()) % 8) % 8, ' ');

    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) fail(path, "cannot open '" + tmp + "' for writing");
        unsigned char len_bytes[8];
        std::uint64_t len = text.size();
        for (auto& b : len_bytes) {
            b = static_cast<unsigned char>(len & 0xff);
            len >>= 8;
        }
        out.write(reinterpret_cast<const char*>(len_bytes), 8);
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        for (const auto& [name, t] : contents.tensors) {
            out.write(reinterpret_cast<const char*>(t.bytes.data()), static_cast<std::streamsize>(t.bytes.size()));
        }
        out.flush();
        if (!out) {
            std::remove(tmp.c_str());
            fail(path, "write failed (disk full?)");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        fail(path, "cannot move the written file into place");
    }
}

}  // namespace i2a::controller::detail
