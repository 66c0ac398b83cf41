// Fuzzes the Fast DDS backend's deserialisation of every i2a wire type
// (middleware/backends/fastdds/type_support.cpp, codec.hpp): the type support Fast DDS calls for
// each received payload. The first byte picks the message kind, the rest is the payload
// (encapsulation included), as Fast DDS hands it over. Each payload is read twice, as a take
// does (into a TakeSlot) and as Fast DDS does for the key (into a KeySlot). What decodes must
// write back and decode again to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <vector>

#include "type_support.hpp"

namespace {

using i2a::mw::MessageKind;
using namespace i2a::mw::fastdds;

void check(bool ok) {
    if (!ok) std::abort();
}

template <MessageKind K>
std::vector<unsigned char> written(NeutralTypeSupport<K>& ts, const Neutral<K>& sample) {
    WriteSlot<Neutral<K>> slot(sample);
    SerializedPayload_t payload(ts.getSerializedSizeProvider(&slot)());
    check(ts.serialize(&slot, &payload));
    return {payload.data, payload.data + payload.length};
}

template <MessageKind K>
bool read(NeutralTypeSupport<K>& ts, const unsigned char* bytes, std::size_t size, Neutral<K>& out) {
    SerializedPayload_t payload(static_cast<std::uint32_t>(size));
    if (size > 0) std::memcpy(payload.data, bytes, size);
    payload.length = static_cast<std::uint32_t>(size);
    TakeSlot<Neutral<K>> take(out, nullptr);
    const bool ok = ts.deserialize(&payload, &take);
    check(ok == (take.malformed == 0));
    KeySlot key;
    if (ts.deserialize(&payload, &key)) {
        InstanceHandle_t handle;
        check(ts.getKey(&key, &handle, true) == NeutralTypeSupport<K>::keyed);
    }
    return ok;
}

template <MessageKind K>
void one(const unsigned char* bytes, std::size_t size) {
    static NeutralTypeSupport<K> ts;
    static Neutral<K> out;  // reused, as a reader reuses the caller's sample
    if (!read(ts, bytes, size, out)) return;
    const std::vector<unsigned char> first = written(ts, out);
    Neutral<K> again;
    check(read(ts, first.data(), first.size(), again));
    check(written(ts, again) == first);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const auto kind = static_cast<MessageKind>(data[0] % 6);
    with_kind(kind, [&](auto k) { one<decltype(k)::value>(data + 1, size - 1); });
    return 0;
}
