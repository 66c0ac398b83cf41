// Fuzzes the Cyclone DDS backend's deserialisation of every i2a wire type: the path a received
// sample takes. Cyclone makes a serdata from the payload (ddsi_serdata_from_ser_iov: the
// encapsulation check and dds_stream_normalize, which validates the CDR against the idlc-generated
// type's ops, and the key), and a take deserialises it into the reader's reused C sample
// (ddsi_serdata_to_sample) and converts it to the neutral struct with the backend's type support
// (convert.cpp: copy_out, or lend_in/settle_in for the observation image), as reader.cpp does.
// The first byte picks the message kind and whether the payload is a whole sample or a key only
// (a dispose); the rest is the payload, encapsulation included.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "convert.hpp"
#include "i2a/middleware/messages.hpp"

namespace {

using i2a::mw::MessageKind;
namespace cy = i2a::mw::cyclonedds;

void check(bool ok) {
    if (!ok) std::abort();
}

/// A neutral sample of each kind, and a writer/reader pair per kind that gives the topic's sertype
/// (the one a received sample of that topic is deserialised with).
struct Kind {
    const cy::TypeSupport* type = nullptr;
    const ddsi_sertype* sertype = nullptr;
    void* wire = nullptr;  ///< the reader's C sample, reused across inputs
};

template <class N>
void* neutral_of() {
    static N n;
    return &n;
}

void* neutral(MessageKind k) {
    switch (k) {
        case MessageKind::Observation: return neutral_of<i2a::msg::Observation>();
        case MessageKind::Action: return neutral_of<i2a::msg::Action>();
        case MessageKind::Instruction: return neutral_of<i2a::msg::Instruction>();
        case MessageKind::StopEvent: return neutral_of<i2a::msg::StopEvent>();
        case MessageKind::Chat: return neutral_of<i2a::msg::ChatMessage>();
        case MessageKind::Status: break;
    }
    return neutral_of<i2a::msg::AgentStatus>();
}

std::array<Kind, i2a::mw::message_kind_count> kinds;

void set_up() {
    // Loopback only, no multicast: the harness talks to nobody.
    const dds_domainid_t domain = 230;
    const dds_entity_t d = dds_create_domain(
        domain,
        "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
        "<AllowMulticast>false</AllowMulticast></General>");
    check(d > 0);
    const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
    check(participant > 0);
    for (std::size_t i = 0; i < kinds.size(); ++i) {
        const auto k = static_cast<MessageKind>(i);
        Kind& kind = kinds[i];
        kind.type = &cy::type_support(k);
        const std::string name = "i2a_fuzz_" + std::to_string(i);
        const dds_entity_t topic = dds_create_topic(participant, kind.type->descriptor, name.c_str(), nullptr, nullptr);
        check(topic > 0);
        const dds_entity_t writer = dds_create_writer(participant, topic, nullptr, nullptr);
        const dds_entity_t reader = dds_create_reader(participant, topic, nullptr, nullptr);
        check(writer > 0 && reader > 0);
        check(kind.type->write(writer, neutral(k)) == DDS_RETCODE_OK);
        ddsi_serdata* sd = nullptr;
        dds_sample_info_t si;
        check(dds_takecdr(reader, &sd, 1, &si, DDS_ANY_STATE) == 1);  // local delivery is synchronous
        kind.sertype = sd->type;
        ddsi_serdata_unref(sd);
        kind.wire = dds_alloc(kind.type->wire_size);
        std::memset(kind.wire, 0, kind.type->wire_size);
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    set_up();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    Kind& kind = kinds[data[0] % kinds.size()];
    const bool key_only = (data[0] / kinds.size()) % 2 == 1;
    std::vector<unsigned char> payload(data + 1, data + size);  // Cyclone normalises in place
    ddsrt_iovec_t iov;
    iov.iov_base = payload.data();
    iov.iov_len = static_cast<ddsrt_iov_len_t>(payload.size());
    ddsi_serdata* sd =
        ddsi_serdata_from_ser_iov(kind.sertype, key_only ? SDK_KEY : SDK_DATA, 1, &iov, payload.size());
    if (sd == nullptr) return 0;  // refused: what Cyclone does with a malformed sample
    if (!key_only) {
        void* out = neutral(static_cast<MessageKind>(data[0] % kinds.size()));
        if (kind.type->lend_in == nullptr) {
            if (ddsi_serdata_to_sample(sd, kind.wire, nullptr, nullptr)) kind.type->copy_out(kind.wire, out);
        } else {
            kind.type->lend_in(out, kind.wire, ddsi_serdata_size(sd));
            (void)ddsi_serdata_to_sample(sd, kind.wire, nullptr, nullptr);
            kind.type->settle_in(kind.wire, out);
        }
    }
    ddsi_serdata_unref(sd);
    return 0;
}
