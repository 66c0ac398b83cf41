// A key that is not a name (a sequence or mapping as a key, which YAML allows) threw yaml-cpp's own
// conversion exception out of the loader; it is now a ConfigError at the mapping's line and key.
// Values that do not fit: a duration beyond 64-bit nanoseconds, a byte count beyond 64 bits and a
// byte count with a leading blank and minus sign wrapped around instead of being refused (the
// last two silently: `17179869185GiB` was taken as 1 GiB). Each now gets an error that names the
// file, line and key; the inputs are in fuzz/corpus/middleware_config/.
#include <gtest/gtest.h>

#include <string>

#include "i2a/core/error.hpp"
#include "i2a/middleware/config.hpp"

namespace {

using i2a::mw::parse_middleware_config;

std::string error_of(const std::string& yaml) {
    try {
        (void)parse_middleware_config(yaml, "fuzz.yaml");
    } catch (const i2a::ConfigError& e) {
        return e.what();
    }
    return "accepted";
}

TEST(FuzzRegression, DurationBeyondSixtyFourBitNanosecondsIsRefused) {
    for (const char* field : {"deadline", "lifespan", "lease"}) {
        const std::string what = error_of(std::string("qos:\n  topics:\n    chat: {") + field + ": 1e12s}\n");
        EXPECT_EQ(what.rfind("fuzz.yaml:3: ", 0), 0u) << what;
        EXPECT_NE(what.find(std::string("qos.topics.chat.") + field), std::string::npos) << what;
        EXPECT_NE(what.find("too long"), std::string::npos) << what;
    }
    // The longest that fits still loads.
    const auto c = parse_middleware_config("qos:\n  topics:\n    chat: {lifespan: 9e9s}\n", "fuzz.yaml");
    EXPECT_EQ(c.qos.for_topic(i2a::mw::MessageKind::Chat).lifespan->count(), 9'000'000'000'000'000'000);
}

TEST(FuzzRegression, ByteCountBeyondSixtyFourBitsIsRefused) {
    const std::string what = error_of("qos:\n  topics:\n    chat: {max_sample_bytes: 17179869185GiB}\n");
    EXPECT_EQ(what.rfind("fuzz.yaml:3: ", 0), 0u) << what;
    EXPECT_NE(what.find("qos.topics.chat.max_sample_bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("does not fit in 64 bits"), std::string::npos) << what;
    const auto c = parse_middleware_config("qos:\n  topics:\n    chat: {max_sample_bytes: 3GiB}\n", "fuzz.yaml");
    EXPECT_EQ(c.qos.for_topic(i2a::mw::MessageKind::Chat).max_sample_bytes, 3ull << 30);
}

TEST(FuzzRegression, NegativeByteCountBehindABlankIsRefused) {
    const std::string what = error_of("qos:\n  topics:\n    chat: {max_sample_bytes: \" -5\"}\n");
    EXPECT_NE(what.find("qos.topics.chat.max_sample_bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("expected a byte count"), std::string::npos) << what;
}

TEST(FuzzRegression, KeyThatIsNotANameIsAConfigError) {
    for (const char* yaml : {"transport:\n  network: {&lo: [127.0.0.1]}\n", "transport:\n  network: {? [lo]: 1}\n",
                             "qos:\n  topics:\n    ? {chat: 1}\n    : {depth: 2}\n", "{[transport]: 1}\n"}) {
        const std::string what = error_of(yaml);
        EXPECT_EQ(what.rfind("fuzz.yaml:", 0), 0u) << yaml << " -> " << what;
        EXPECT_NE(what.find("a key must be a plain name"), std::string::npos) << yaml << " -> " << what;
    }
}

}  // namespace
