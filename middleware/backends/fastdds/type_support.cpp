#include "type_support.hpp"

#include <fastrtps/utils/md5.h>

#include <cstring>
#include <exception>
#include <vector>

namespace i2a::mw::fastdds {

namespace cdr = eprosima::fastcdr;

void key_hash(const std::string& key, InstanceHandle_t& handle) noexcept {
    const std::size_t length = std::strlen(key.c_str()) + 1;  // the CDR length counts the NUL
    const std::size_t size = 4 + length;
    unsigned char small[256];
    std::vector<unsigned char> large;
    unsigned char* buffer = small;
    if (size > sizeof(small)) {
        try {
            large.resize(size);
        } catch (const std::exception&) {
            handle = InstanceHandle_t();  // out of memory: no usable key (HANDLE_NIL)
            return;
        }
        buffer = large.data();
    }
    buffer[0] = static_cast<unsigned char>(length >> 24);
    buffer[1] = static_cast<unsigned char>(length >> 16);
    buffer[2] = static_cast<unsigned char>(length >> 8);
    buffer[3] = static_cast<unsigned char>(length);
    std::memcpy(buffer + 4, key.c_str(), length);
    MD5 md5;
    md5.init();
    md5.update(buffer, static_cast<unsigned int>(size));
    md5.finalize();
    for (std::size_t i = 0; i < 16; ++i) handle.value[i] = md5.digest[i];
}

template <MessageKind K>
NeutralTypeSupport<K>::NeutralTypeSupport() {
    setName(std::string(type_name(K)).c_str());
    // fastddsgen's payload size for an unbounded type (strings of 255, sequences of 100: where
    // Fast DDS's payload pools start before they grow), plus 4 bytes: TypeSupport::operator==
    // compares sizes, and this must never count as equal to the generated type support, or Fast
    // DDS would let an application register that one under the same name on a participant i2a
    // shares and silently give its topics this one (see the README, "adopted participants").
    codec::SizeArchive bounds(true);
    const N model{};
    codec::fields(bounds, model);
    std::size_t size = bounds.size();
    size += cdr::Cdr::alignment(size, 4);
    m_typeSize = static_cast<std::uint32_t>(size + 4 + 4);
    m_isGetKeyDefined = keyed;
    // Cyclone 0.10 drops endpoints that announce type information or type objects.
    auto_fill_type_information(false);
    auto_fill_type_object(false);
}

template <MessageKind K>
bool NeutralTypeSupport<K>::serialize(void* data, SerializedPayload_t* payload) {
    if (!is_slot(data, SlotKind::Write)) return false;
    const N& sample = *static_cast<const WriteSlot<N>*>(data)->sample;
    try {
        cdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->max_size);
        cdr::Cdr ser(buffer, cdr::Cdr::DEFAULT_ENDIAN, cdr::Cdr::DDS_CDR);
        payload->encapsulation = ser.endianness() == cdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
        ser.serialize_encapsulation();
        codec::WriteArchive archive(ser);
        codec::fields(archive, sample);
        payload->length = static_cast<std::uint32_t>(ser.getSerializedDataLength());
        return true;
    } catch (...) {
        return false;  // the payload Fast DDS sized from getSerializedSizeProvider was too small
    }
}

template <MessageKind K>
bool NeutralTypeSupport<K>::deserialize(SerializedPayload_t* payload, void* data) {
    if (payload == nullptr) return false;
    static const unsigned char none[1] = {0};
    const unsigned char* bytes = payload->data != nullptr ? payload->data : none;
    const std::size_t size = payload->data != nullptr ? payload->length : 0;
    if (is_slot(data, SlotKind::Key)) {
        auto& slot = *static_cast<KeySlot*>(data);
        std::string_view key;
        if (!read_cdr_key(bytes, size, key)) {
            // getKey still hashes the empty key: the sample gets an instance, and the take that
            // reaches it drops it as malformed instead of Fast DDS keeping it outside every instance.
            slot.key.clear();
            return false;
        }
        try {
            slot.key.assign(key.data(), key.size());
        } catch (...) {
            slot.key.clear();
            return false;
        }
        return true;
    }
    if (!is_slot(data, SlotKind::Take)) return false;
    auto& slot = *static_cast<TakeSlot<N>*>(data);
    if constexpr (keyed) {
        if (slot.filter != nullptr && slot.filter->active()) {
            std::string_view key;
            if (!read_cdr_key(bytes, size, key)) {
                ++slot.malformed;
                return false;
            }
            if (!slot.filter->accepts(key)) {
                ++slot.filtered;
                return false;
            }
        }
    }
    try {
        {
            codec::Cursor in(bytes, size);
            codec::CheckArchive check(in);
            const N model{};
            codec::fields(check, model);
        }
        codec::Cursor in(bytes, size);
        codec::ReadArchive read(in);
        codec::fields(read, *slot.out);
        return true;
    } catch (const codec::Malformed&) {
        ++slot.malformed;
        return false;
    } catch (...) {
        ++slot.malformed;  // out of memory growing the caller's buffers: the sample is lost
        return false;
    }
}

template <MessageKind K>
std::function<std::uint32_t()> NeutralTypeSupport<K>::getSerializedSizeProvider(void* data) {
    if (!is_slot(data, SlotKind::Write)) return [] { return std::uint32_t{0}; };  // serialize refuses it
    const N* sample = static_cast<const WriteSlot<N>*>(data)->sample;
    return [sample] { return static_cast<std::uint32_t>(codec::serialized_size(*sample) + 4); };
}

template <MessageKind K>
void NeutralTypeSupport<K>::deleteData(void* data) {
    if (is_slot(data, SlotKind::Key)) delete static_cast<KeySlot*>(data);
}

template <MessageKind K>
bool NeutralTypeSupport<K>::getKey(void* data, InstanceHandle_t* handle, bool /*force_md5*/) {
    if constexpr (!keyed) {
        (void)data;
        (void)handle;
        return false;
    } else {
        if (is_slot(data, SlotKind::Write)) {
            key_hash(static_cast<const WriteSlot<N>*>(data)->sample->agent_id, *handle);
            return true;
        }
        if (is_slot(data, SlotKind::Key)) {
            key_hash(static_cast<const KeySlot*>(data)->key, *handle);
            return true;
        }
        return false;
    }
}

template class NeutralTypeSupport<MessageKind::Observation>;
template class NeutralTypeSupport<MessageKind::Action>;
template class NeutralTypeSupport<MessageKind::Instruction>;
template class NeutralTypeSupport<MessageKind::StopEvent>;
template class NeutralTypeSupport<MessageKind::Chat>;
template class NeutralTypeSupport<MessageKind::Status>;

}  // namespace i2a::mw::fastdds
