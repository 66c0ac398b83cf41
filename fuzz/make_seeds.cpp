// Writes the binary seeds of fuzz/corpus/: a sample of every wire type as the Fast DDS type support
// serialises it (the XCDR1 bytes both vendors put on the wire), a safetensors file and a replay
// store as the project's own writers make them. Usage: make_fuzz_seeds <fuzz/corpus folder>.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "i2a/trainer/replay.hpp"
#include "safetensors.hpp"
#include "type_support.hpp"

namespace {

using i2a::mw::MessageKind;
using namespace i2a::mw::fastdds;

void write(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
        std::fprintf(stderr, "%s: cannot write\n", path.c_str());
        std::exit(1);
    }
}

// The payload with the harness's first byte: the kind, plus 6 for Cyclone's key-only form.
template <MessageKind K>
void wire_seed(const std::string& dir, const std::string& name, const Neutral<K>& sample) {
    static NeutralTypeSupport<K> ts;
    WriteSlot<Neutral<K>> slot(sample);
    SerializedPayload_t payload(ts.getSerializedSizeProvider(&slot)());
    if (!ts.serialize(&slot, &payload)) std::exit(1);
    std::vector<unsigned char> bytes{static_cast<unsigned char>(K)};
    bytes.insert(bytes.end(), payload.data, payload.data + payload.length);
    write(dir + "/fastdds_wire/" + name, bytes);
    write(dir + "/cyclonedds_wire/" + name, bytes);
    if constexpr (NeutralTypeSupport<K>::keyed) {
        bytes[0] = static_cast<unsigned char>(static_cast<unsigned>(K) + 6);
        write(dir + "/cyclonedds_wire/" + name + "_key", bytes);
    }
}

void wire_seeds(const std::string& dir) {
    using namespace i2a::msg;
    Observation o;
    o.agent_id = "rover_0";
    o.episode = 2;
    o.step = 17;
    o.stamp_ns = 1'700'000'000'123'456'789;
    o.features = {0.25f, -0.5f, 0.1f, 0.75f};
    o.image_encoding = ImageEncoding::Gray8;
    o.image_width = 4;
    o.image_height = 2;
    o.image_data = {0, 16, 32, 64, 128, 192, 224, 255};
    o.reward = 1.0f;
    o.text_state = "goal reached";
    wire_seed<MessageKind::Observation>(dir, "observation", o);
    wire_seed<MessageKind::Observation>(dir, "observation_empty", Observation{});
    Action a;
    a.agent_id = "rover_0";
    a.episode = 2;
    a.step = 17;
    a.has_discrete = true;
    a.discrete = 3;
    a.continuous = {0.5f, -0.25f};
    a.instruction_id = 4;
    a.p_stop = 0.12f;
    wire_seed<MessageKind::Action>(dir, "action", a);
    Instruction i;
    i.agent_id = "chef_1";
    i.epoch = 1'700'000'000;
    i.instruction_id = 5;
    i.text = "Walk to the left onion dispenser";
    i.embedding = {0.1f, 0.2f, -0.3f};
    i.issued_step = 40;
    i.planner = "openai";
    wire_seed<MessageKind::Instruction>(dir, "instruction", i);
    StopEvent s;
    s.agent_id = "chef_1";
    s.epoch = 1'700'000'000;
    s.instruction_id = 5;
    s.step = 61;
    s.p_stop = 0.91f;
    s.cause = StopCause::Timer;
    wire_seed<MessageKind::StopEvent>(dir, "stop_event", s);
    ChatMessage c;
    c.room = "kitchen";
    c.sender = "chef_0";
    c.recipient = "chef_1";
    c.round = 3;
    c.sequence_number = 12;
    c.text = "I take the plates";
    wire_seed<MessageKind::Chat>(dir, "chat", c);
    AgentStatus st;
    st.agent_id = "a0";
    st.state = AgentState::Running;
    st.step = 99;
    st.counters = {{"instructions", 4}, {"stops", 3}, {"dropped", 0}};
    wire_seed<MessageKind::Status>(dir, "status", st);
}

void safetensors_seeds(const std::string& dir) {
    using namespace i2a::controller::detail;
    SafetensorsContents c;
    c.tensors["encoder.w"] = RawTensor{"F32", {2, 3}, std::vector<unsigned char>(24, 0x3f)};
    c.tensors["encoder.b"] = RawTensor{"BF16", {3}, std::vector<unsigned char>(6, 0x40)};
    c.tensors["stop.head"] = RawTensor{"I8", {4}, {1, 2, 3, 4}};
    c.metadata["i2a.preset"] = "tiny";
    c.metadata["i2a.obs_dim"] = "4";
    write_safetensors(dir + "/safetensors/three_tensors.safetensors", c);
    write_safetensors(dir + "/safetensors/empty.safetensors", SafetensorsContents{});
}

void replay_seeds(const std::string& dir) {
    using namespace i2a::trainer;
    ReplayDims d;
    d.obs_dim = 4;
    d.image_width = 2;
    d.image_height = 2;
    d.image_channels = 1;
    d.discrete_actions = 5;
    d.embed_dim = 3;
    ReplayStore store(d, 8);
    Episode e;
    e.seed = 7;
    Track t;
    t.agent = 0;
    t.annotated = true;
    for (int k = 0; k < 3; ++k) {
        Step s;
        s.features = {0.f, 0.1f * k, 0.5f, -0.5f};
        s.image = {1, 2, 3, static_cast<std::uint8_t>(k)};
        s.discrete = k + 1;
        s.reward = k == 2 ? 1.f : 0.f;
        s.first = k == 0;
        s.last = k == 2;
        s.terminal = k == 2;
        s.labelled = true;
        s.complete = k == 2;
        s.embedding = {0.1f, 0.2f, 0.3f};
        s.instruction = "go to the goal";
        s.subtask = 0;
        s.text = k == 2 ? "goal reached" : "";
        s.p_stop = 0.1f * k;
        t.steps.push_back(s);
    }
    e.tracks.push_back(t);
    store.add(e);
    store.save(dir + "/replay_store/one_episode.i2arep");
    ReplayStore(d, 8).save(dir + "/replay_store/empty.i2arep");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_fuzz_seeds <fuzz/corpus folder>\n");
        return 2;
    }
    const std::string dir = argv[1];
    wire_seeds(dir);
    safetensors_seeds(dir);
    replay_seeds(dir);
    return 0;
}
