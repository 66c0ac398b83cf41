// i2a — the Fast DDS type support of each i2a message: a TopicDataType over the neutral struct.
//
// Fast DDS hands a type support nothing but `void*`. Every pointer i2a gives Fast DDS points at a
// slot: a WriteSlot (the sample being written), a TakeSlot (where a take or read deserialises to,
// with the reader's key filter) or a KeySlot (what createData makes: Fast DDS deserialises a
// received sample into it to learn its key, and only the key is read). A slot starts with a tag no
// other object can have at that place (a non-canonical address), so data of another type support
// that reaches this one — an application that created a topic of this name on a participant
// i2a shares — is refused (false) instead of misread.
#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <functional>
#include <string>
#include <tuple>
#include <type_traits>

#include "codec.hpp"
#include "i2a/middleware/messages.hpp"
#include "key_filter.hpp"

namespace i2a::mw::fastdds {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

/// The neutral struct of a kind (MessageKind's order).
template <MessageKind K>
using Neutral = std::tuple_element_t<static_cast<std::size_t>(K),
                                     std::tuple<msg::Observation, msg::Action, msg::Instruction, msg::StopEvent,
                                                msg::ChatMessage, msg::AgentStatus>>;
static_assert(message_traits<Neutral<MessageKind::Status>>::kind == MessageKind::Status);
static_assert(message_traits<Neutral<MessageKind::Chat>>::kind == MessageKind::Chat);

/// Calls `f(std::integral_constant<MessageKind, K>{})` for the K equal to `kind`: the one switch
/// from a run-time kind to the compile-time types.
template <class F>
decltype(auto) with_kind(MessageKind kind, F&& f) {
    using K = MessageKind;
    switch (kind) {
        case K::Observation: return f(std::integral_constant<K, K::Observation>{});
        case K::Action: return f(std::integral_constant<K, K::Action>{});
        case K::Instruction: return f(std::integral_constant<K, K::Instruction>{});
        case K::StopEvent: return f(std::integral_constant<K, K::StopEvent>{});
        case K::Chat: return f(std::integral_constant<K, K::Chat>{});
        case K::Status: break;
    }
    return f(std::integral_constant<K, K::Status>{});
}

// ---- slots ----

enum class SlotKind : std::uint32_t { Write = 1, Take = 2, Key = 3 };

struct SlotTag {
    // Bit 63 set and bits 48..62 clear: not a canonical x86-64 or AArch64 address, so never the
    // first word (a pointer) of another type's sample.
    static constexpr std::uint64_t magic = 0x8000'6932'615f'736cull;
    std::uint64_t tag = magic;
    SlotKind kind;
    explicit SlotTag(SlotKind k) noexcept : kind(k) {}
};

/// Whether `data` is a slot of `kind` (reads two words of whatever `data` is).
inline bool is_slot(const void* data, SlotKind kind) noexcept {
    if (data == nullptr) return false;
    const auto* t = static_cast<const SlotTag*>(data);
    return t->tag == SlotTag::magic && t->kind == kind;
}

template <class N>
struct WriteSlot : SlotTag {
    explicit WriteSlot(const N& s) noexcept : SlotTag(SlotKind::Write), sample(&s) {}
    const N* sample;
};

/// Where a take or read deserialises one sample to; counts what it dropped (Fast DDS moves on to
/// the next sample of the cache after each failed deserialisation, within the same take).
template <class N>
struct TakeSlot : SlotTag {
    TakeSlot() noexcept : SlotTag(SlotKind::Take) {}
    TakeSlot(N& o, const KeyFilter* f) noexcept : SlotTag(SlotKind::Take), out(&o), filter(f) {}
    N* out = nullptr;
    const KeyFilter* filter = nullptr;  ///< null or inactive: every key passes
    std::uint64_t filtered = 0;         ///< samples dropped for their key
    std::uint64_t malformed = 0;        ///< samples dropped because they did not decode
};

struct KeySlot : SlotTag {
    KeySlot() : SlotTag(SlotKind::Key) {}
    std::string key;
};

/// The 16-byte instance handle of a key, as fastddsgen computes it for every keyed i2a type (the
/// key's maximum CDR size exceeds 16 bytes, so always the MD5 of the big-endian CDR string: its
/// length including the NUL, the characters, the NUL). Cut at an embedded NUL, like the C string the
/// generated code serialises. Allocates only for keys over 250 characters.
void key_hash(const std::string& key, InstanceHandle_t& handle) noexcept;

/// The TopicDataType of kind K. One instance per participant and kind; stateless, so Fast DDS may
/// call it from any thread at once.
template <MessageKind K>
class NeutralTypeSupport final : public eprosima::fastdds::dds::TopicDataType {
public:
    using N = Neutral<K>;
    static constexpr bool keyed = message_traits<N>::keyed;

    NeutralTypeSupport();

    /// Writes a WriteSlot's sample: encapsulation (host byte order) and the fields.
    bool serialize(void* data, SerializedPayload_t* payload) override;
    /// Into a TakeSlot: checks the key against its filter first (from the raw bytes), then the
    /// whole payload, and only then deserialises into the slot's struct, which is left untouched
    /// on failure. Into a KeySlot: reads the key only. Never throws (Fast DDS calls it on its own
    /// receive threads for keys).
    bool deserialize(SerializedPayload_t* payload, void* data) override;
    std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
    void* createData() override { return new KeySlot(); }
    void deleteData(void* data) override;
    bool getKey(void* data, InstanceHandle_t* handle, bool force_md5) override;
};

}  // namespace i2a::mw::fastdds
