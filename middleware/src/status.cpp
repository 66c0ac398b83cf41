#include "i2a/middleware/status.hpp"

namespace i2a::mw {

std::string WriteResult::message() const {
    switch (status) {
        case WriteStatus::Ok: return "ok";
        case WriteStatus::TooLarge:
            return "sample of " + std::to_string(size_bytes) + " bytes exceeds max_sample_bytes " +
                   std::to_string(limit_bytes);
        case WriteStatus::Timeout: return "write timed out: the reliable history stayed full";
        case WriteStatus::Error: return "the DDS vendor refused the write";
    }
    return "?";
}

}  // namespace i2a::mw
