// i2a — what a reader accepts beyond its QoS.
#pragma once

#include <string>
#include <vector>

namespace i2a::mw {

/// Options of one reader. Plain struct; the defaults accept every sample.
struct ReaderOptions {
    /// Accept only samples whose key (agent_id) is one of these; empty = every sample. Samples of
    /// other agents still reach the reader's cache (the filter is local to this reader: writers and
    /// other readers are unaffected), but they are dropped before deserialisation, counted in
    /// EndpointCounters::filtered and never returned. Only keyed types (every i2a message but chat)
    /// take it: creating a chat reader with keys throws i2a::ConfigError.
    std::vector<std::string> keys;
};

}  // namespace i2a::mw
