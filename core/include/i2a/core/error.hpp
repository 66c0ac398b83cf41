// i2a — errors shared by every component.
//
// Construction and configuration throw (rule: throw at set-up, return status on hot paths).
// Every error message is complete on its own: it names the file, key, field, vendor or tensor
// at fault, so a caller can print what() and exit.
#pragma once

#include <stdexcept>
#include <string>

namespace i2a {

/// Base of every exception i2a throws.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A configuration file or value is wrong. `file()` and `line()` locate it (line 0 when unknown,
/// e.g. a value given on the command line); `key()` is the dotted key path, e.g. `qos.topics.chat.depth`.
class ConfigError : public Error {
public:
    ConfigError(std::string file, int line, std::string key, const std::string& message)
        : Error(format(file, line, key, message)), file_(std::move(file)), line_(line), key_(std::move(key)) {}

    const std::string& file() const noexcept { return file_; }
    int line() const noexcept { return line_; }
    const std::string& key() const noexcept { return key_; }

private:
    static std::string format(const std::string& file, int line, const std::string& key, const std::string& message) {
        std::string out;
        if (!file.empty()) {
            out += file;
            if (line > 0) out += ":" + std::to_string(line);
            out += ": ";
        }
        if (!key.empty()) out += "'" + key + "': ";
        out += message;
        return out;
    }

    std::string file_;
    int line_;
    std::string key_;
};

/// The DDS layer refused something: a participant, topic, writer or reader could not be created,
/// or a vendor configuration was rejected. The message names the vendor.
class TransportError : public Error {
public:
    using Error::Error;
};

}  // namespace i2a
