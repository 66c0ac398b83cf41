// What the harnesses share: the input as a file for loaders that read a path, and the one kind of
// exception a loader may throw for bad input.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "i2a/core/error.hpp"

namespace i2a::fuzz {

/// A file of this process under TMPDIR (or /tmp), rewritten with each input.
class InputFile {
public:
    explicit InputFile(const std::string& name) {
        const char* dir = std::getenv("TMPDIR");
        path_ = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/i2a-fuzz-" +
                std::to_string(::getpid()) + "-" + name;
    }
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    ~InputFile() { std::remove(path_.c_str()); }

    const std::string& write(const std::uint8_t* data, std::size_t size) const {
        std::FILE* f = std::fopen(path_.c_str(), "wb");
        if (f == nullptr) std::abort();
        if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
        if (std::fclose(f) != 0) std::abort();
        return path_;
    }
    const std::string& path() const noexcept { return path_; }

private:
    std::string path_;
};

/// Runs `load`: an i2a::Error (a clear message about the input) is a good answer, and it must
/// name something; any other exception escapes and the fuzzer reports it.
template <class F>
void expect_error_or_value(F&& load) {
    try {
        load();
    } catch (const Error& e) {
        if (e.what()[0] == '\0') std::abort();  // an error that says nothing
    }
}

}  // namespace i2a::fuzz
