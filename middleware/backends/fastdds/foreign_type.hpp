// i2a — endpoints on an adopted participant whose application registered its own type support
// under an i2a type name (fastddsgen's, typically) before i2a did.
//
// Fast DDS keeps one type support per name and participant, and the name is what goes on the wire,
// so i2a cannot add its own there. It goes through the application's instead, by serialised form:
// a write serialises the neutral struct with i2a's codec and lets that type support deserialise it
// into a data object of its own, which is then written; a take lets it deserialise into its object,
// serialises that back and decodes it with i2a's codec. That costs two copies per sample more than
// i2a's own type support, and works with any type support that speaks the same wire form, whatever
// its classes look like. Not thread-safe: the endpoint serialises calls.
#pragma once

#include <fastdds/dds/topic/TypeSupport.hpp>

#include "i2a/core/error.hpp"
#include "type_support.hpp"

namespace i2a::mw::fastdds {

template <MessageKind K>
class ForeignBridge {
public:
    using N = Neutral<K>;

    /// Throws TransportError naming `what` when the type support cannot make a data object.
    ForeignBridge(eprosima::fastdds::dds::TypeSupport foreign, const std::string& what) : foreign_(std::move(foreign)) {
        object_ = foreign_->createData();
        if (object_ == nullptr) {
            throw TransportError(std::string("fastdds: ") + what + ": the application's type support for " +
                                 foreign_->getName() + " created no data object");
        }
    }
    ~ForeignBridge() { foreign_->deleteData(object_); }
    ForeignBridge(const ForeignBridge&) = delete;
    ForeignBridge& operator=(const ForeignBridge&) = delete;

    /// The data object the foreign type support writes from and takes into.
    void* object() noexcept { return object_; }

    /// Puts `sample` into object(). Returns false when either side fails (or memory runs out).
    bool to_foreign(const N& sample) noexcept {
        try {
            WriteSlot<N> slot(sample);
            scratch_.reserve(own_.getSerializedSizeProvider(&slot)());
            return own_.serialize(&slot, &scratch_) && foreign_->deserialize(&scratch_, object_);
        } catch (...) {
            return false;
        }
    }

    /// Decodes `object` (object(), or a sample the foreign type support loaned) into `slot` (its
    /// filter applies, its counters count). Returns false when the sample is dropped.
    bool from_foreign(void* object, TakeSlot<N>& slot) noexcept {
        try {
            scratch_.reserve(foreign_->getSerializedSizeProvider(object)());
            if (!foreign_->serialize(object, &scratch_)) {
                ++slot.malformed;
                return false;
            }
        } catch (...) {
            ++slot.malformed;
            return false;
        }
        return own_.deserialize(&scratch_, &slot);
    }

private:
    eprosima::fastdds::dds::TypeSupport foreign_;
    NeutralTypeSupport<K> own_;
    void* object_ = nullptr;
    SerializedPayload_t scratch_;
};

}  // namespace i2a::mw::fastdds
