// The replay store's records: little-endian, length-prefixed and checksummed per episode (trainer/README.md).
#include "i2a/trainer/replay.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>

#include "i2a/core/error.hpp"

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the replay format is little-endian; this code copies bytes as they are"
#endif

namespace i2a::trainer {

namespace {

constexpr char kMagic[8] = {'I', '2', 'A', 'R', 'E', 'P', 'L', 'Y'};
// Version 2 added each step's stamp; version 1 files are still read (their stamps are 0).
constexpr std::uint32_t kVersion = 2;
constexpr std::uint32_t kOldestVersion = 1;
constexpr std::uint32_t kEpisodeTag = 0x53495045;  // "EPIS"
// Records beyond this are a corrupt length field, not an episode (a 1024-step episode of 64x64 RGB is 12 MiB).
constexpr std::uint64_t kMaxRecordBytes = 1ull << 32;
constexpr std::uint32_t kMaxText = 1u << 20;

enum Flag : std::uint8_t { kFirst = 1, kLast = 2, kTerminal = 4, kLabelled = 8, kComplete = 16 };

std::uint32_t fnv1a32(const unsigned char* p, std::size_t n) noexcept {
    std::uint32_t h = 2166136261u;
    for (std::size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 16777619u;
    }
    return h;
}

std::uint32_t dim_at(const ReplayDims& d, int i) {
    const std::uint32_t v[] = {d.obs_dim,          d.image_width,        d.image_height, d.image_channels,
                               d.discrete_actions, d.continuous_actions, d.embed_dim};
    return v[i];
}

const char* const kDimNames[] = {"obs_dim",          "image_width",        "image_height", "image_channels",
                                 "discrete_actions", "continuous_actions", "embed_dim"};

class Out {
  public:
    template <class T>
    void put(T v) {
        const auto* p = reinterpret_cast<const unsigned char*>(&v);
        bytes.insert(bytes.end(), p, p + sizeof(T));
    }
    void put_bytes(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        bytes.insert(bytes.end(), p, p + n);
    }
    void put_text(const std::string& s) {
        put(static_cast<std::uint32_t>(s.size()));
        put_bytes(s.data(), s.size());
    }
    std::vector<unsigned char> bytes;
};

class In {
  public:
    In(const std::string& path, const unsigned char* data, std::size_t size, std::size_t base)
        : path_(path), p_(data), size_(size), base_(base) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(path_ + ": offset " + std::to_string(base_ + pos_) + ": " + what);
    }
    void need(std::size_t n, const char* what) const {
        if (size_ - pos_ < n) {
            fail(std::string("truncated ") + what + ": needs " + std::to_string(n) + " bytes, " +
                 std::to_string(size_ - pos_) + " left");
        }
    }
    template <class T>
    T get(const char* what) {
        need(sizeof(T), what);
        T v;
        std::memcpy(&v, p_ + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    void get_floats(std::vector<float>& v, std::size_t n, const char* what) {
        need(n * 4, what);
        v.resize(n);
        if (n > 0) std::memcpy(v.data(), p_ + pos_, n * 4);  // an empty vector's data() may be null
        pos_ += n * 4;
    }
    std::string get_text(const char* what) {
        const auto n = get<std::uint32_t>(what);
        if (n > kMaxText) fail(std::string(what) + " length " + std::to_string(n) + " is not plausible");
        need(n, what);
        std::string s(reinterpret_cast<const char*>(p_ + pos_), n);
        pos_ += n;
        return s;
    }
    const unsigned char* here() const { return p_ + pos_; }
    void skip(std::size_t n) { pos_ += n; }
    std::size_t pos() const { return pos_; }
    std::size_t left() const { return size_ - pos_; }

  private:
    const std::string& path_;
    const unsigned char* p_;
    std::size_t size_;
    std::size_t base_;
    std::size_t pos_ = 0;
};

std::vector<unsigned char> header_bytes(const ReplayDims& dims) {
    Out o;
    o.put_bytes(kMagic, 8);
    o.put(kVersion);
    for (int i = 0; i < 7; ++i) o.put(dim_at(dims, i));
    return o.bytes;
}

std::vector<unsigned char> episode_bytes(const Episode& e, const ReplayDims& d) {
    Out o;
    o.put(e.id);
    o.put(e.seed);
    o.put(static_cast<std::uint32_t>(e.tracks.size()));
    for (const Track& t : e.tracks) {
        o.put(t.agent);
        o.put(static_cast<std::uint8_t>(t.annotated ? 1 : 0));
        o.put(static_cast<std::uint32_t>(t.steps.size()));
        for (const Step& s : t.steps) {
            o.put(s.stamp_ns);
            o.put_bytes(s.features.data(), s.features.size() * 4);
            o.put_bytes(s.image.data(), s.image.size());
            o.put(s.discrete);
            o.put_bytes(s.continuous.data(), s.continuous.size() * 4);
            o.put(s.reward);
            o.put(s.p_stop);
            std::uint8_t flags = 0;
            flags |= s.first ? kFirst : 0;
            flags |= s.last ? kLast : 0;
            flags |= s.terminal ? kTerminal : 0;
            flags |= s.labelled ? kLabelled : 0;
            flags |= s.complete ? kComplete : 0;
            o.put(flags);
            if (s.labelled) o.put_bytes(s.embedding.data(), static_cast<std::size_t>(d.embed_dim) * 4);
            o.put(s.subtask);
            o.put_text(s.instruction);
            o.put_text(s.text);
        }
    }
    Out rec;
    rec.put(kEpisodeTag);
    rec.put(static_cast<std::uint64_t>(o.bytes.size()));
    rec.put_bytes(o.bytes.data(), o.bytes.size());
    rec.put(fnv1a32(o.bytes.data(), o.bytes.size()));
    return rec.bytes;
}

ReplayDims parse_header(In& in, const std::string& path, const ReplayDims* expected, std::uint32_t& version) {
    in.need(8, "header (magic)");
    if (std::memcmp(in.here(), kMagic, 8) != 0) in.fail("not an i2a replay file (magic is not I2AREPLY)");
    in.skip(8);
    version = in.get<std::uint32_t>("header (version)");
    if (version < kOldestVersion || version > kVersion) {
        in.fail("format version " + std::to_string(version) + " is not supported (this reader reads versions " +
                std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) + ")");
    }
    ReplayDims d;
    std::uint32_t* fields[] = {&d.obs_dim,          &d.image_width,        &d.image_height, &d.image_channels,
                               &d.discrete_actions, &d.continuous_actions, &d.embed_dim};
    for (int i = 0; i < 7; ++i) *fields[i] = in.get<std::uint32_t>("header (dimensions)");
    try {
        d.validate();
    } catch (const Error& e) {
        throw Error(path + ": header: " + e.what());
    }
    if (expected != nullptr) {
        for (int i = 0; i < 7; ++i) {
            if (dim_at(d, i) != dim_at(*expected, i)) {
                throw Error(path + ": header: " + kDimNames[i] + " is " + std::to_string(dim_at(d, i)) +
                            " but the store expects " + std::to_string(dim_at(*expected, i)) + " (file has " +
                            to_string(d) + ")");
            }
        }
    }
    return d;
}

Episode parse_episode(In& in, const std::string& path, const ReplayDims& d, std::uint32_t version) {
    const std::size_t start = in.pos();
    const auto tag = in.get<std::uint32_t>("episode tag");
    if (tag != kEpisodeTag) in.fail("expected an episode record (tag EPIS), found another value: corrupt file");
    const auto len = in.get<std::uint64_t>("episode length");
    if (len > kMaxRecordBytes) in.fail("episode length " + std::to_string(len) + " is not plausible");
    in.need(static_cast<std::size_t>(len) + 4, "episode record");
    const std::uint32_t sum = fnv1a32(in.here(), static_cast<std::size_t>(len));
    // Parse inside the record's bounds so a wrong count cannot read the next record.
    const std::size_t body_start = in.pos();
    In r(path, in.here(), static_cast<std::size_t>(len), body_start);
    Episode e;
    e.id = r.get<std::uint64_t>("episode id");
    e.seed = r.get<std::uint64_t>("episode seed");
    const auto tracks = r.get<std::uint32_t>("track count");
    for (std::uint32_t k = 0; k < tracks; ++k) {
        Track t;
        t.agent = r.get<std::uint32_t>("track agent");
        t.annotated = r.get<std::uint8_t>("track flags") != 0;
        const auto steps = r.get<std::uint32_t>("step count");
        const std::size_t stamp_bytes = version >= 2 ? 8 : 0;
        const std::size_t min_step =
            static_cast<std::size_t>(d.obs_dim + d.continuous_actions) * 4 + d.image_bytes() + 4 + 8 + 1 + 4 + 8 + stamp_bytes;
        if (static_cast<std::size_t>(steps) * min_step > r.left()) {
            r.fail("step count " + std::to_string(steps) + " does not fit in the record (truncated or corrupt)");
        }
        t.steps.resize(steps);
        for (Step& s : t.steps) {
            if (version >= 2) s.stamp_ns = r.get<std::int64_t>("stamp");
            r.get_floats(s.features, d.obs_dim, "features");
            r.need(d.image_bytes(), "image");
            s.image.assign(r.here(), r.here() + d.image_bytes());
            r.skip(d.image_bytes());
            s.discrete = r.get<std::int32_t>("discrete action");
            if (d.discrete_actions > 0 && (s.discrete < 0 || s.discrete >= static_cast<std::int32_t>(d.discrete_actions)))
                r.fail("discrete action " + std::to_string(s.discrete) + " is out of [0, " +
                       std::to_string(d.discrete_actions) + ")");
            r.get_floats(s.continuous, d.continuous_actions, "continuous action");
            s.reward = r.get<float>("reward");
            s.p_stop = r.get<float>("p_stop");
            const auto flags = r.get<std::uint8_t>("flags");
            if (flags & ~0x1f) r.fail("unknown step flags " + std::to_string(flags));
            s.first = flags & kFirst;
            s.last = flags & kLast;
            s.terminal = flags & kTerminal;
            s.labelled = flags & kLabelled;
            s.complete = flags & kComplete;
            if (s.labelled) r.get_floats(s.embedding, d.embed_dim, "instruction embedding");
            s.subtask = r.get<std::int32_t>("sub-task id");
            s.instruction = r.get_text("instruction text");
            s.text = r.get_text("step text");
        }
        e.tracks.push_back(std::move(t));
    }
    if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes left over at the end of episode " + std::to_string(e.id));
    in.skip(static_cast<std::size_t>(len));
    const auto stored = in.get<std::uint32_t>("episode checksum");
    if (stored != sum) {
        throw Error(path + ": offset " + std::to_string(start) + ": episode " + std::to_string(e.id) +
                    ": checksum mismatch (corrupt record)");
    }
    return e;
}

std::vector<unsigned char> read_all(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(path + ": cannot open the replay file");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (f.bad()) throw Error(path + ": read error");
    return bytes;
}

void write_file(const std::string& path, const std::vector<unsigned char>& bytes) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(path + ": cannot open '" + tmp + "' for writing");
        out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) {
            std::remove(tmp.c_str());
            throw Error(path + ": write failed (disk full?)");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw Error(path + ": cannot move the written file into place");
    }
}

}  // namespace

void ReplayDims::validate() const {
    auto require = [](bool ok, const char* key, const char* msg) {
        if (!ok) throw ConfigError("", 0, key, msg);
    };
    require(obs_dim <= (1u << 20), "obs_dim", "must be at most 1048576");
    const bool image = image_width > 0 || image_height > 0 || image_channels > 0;
    require(!image || (image_width > 0 && image_height > 0 && image_channels > 0 && image_channels <= 4 &&
                       image_width <= 4096 && image_height <= 4096),
            "image", "width, height and channels (1..4) must all be set or all be 0");
    require(obs_dim > 0 || image, "obs_dim", "a step needs features, an image or both");
    require(discrete_actions > 0 || continuous_actions > 0, "actions", "a step needs a discrete or continuous action");
    require(discrete_actions <= (1u << 20) && continuous_actions <= 4096, "actions", "action sizes are not plausible");
    require(embed_dim > 0 && embed_dim <= 65536, "embed_dim", "must be in [1, 65536]");
}

bool operator==(const ReplayDims& a, const ReplayDims& b) noexcept {
    for (int i = 0; i < 7; ++i) {
        if (dim_at(a, i) != dim_at(b, i)) return false;
    }
    return true;
}

std::string to_string(const ReplayDims& d) {
    return "obs_dim " + std::to_string(d.obs_dim) + ", image " + std::to_string(d.image_width) + "x" +
           std::to_string(d.image_height) + "x" + std::to_string(d.image_channels) + ", discrete " +
           std::to_string(d.discrete_actions) + ", continuous " + std::to_string(d.continuous_actions) +
           ", embed_dim " + std::to_string(d.embed_dim);
}

std::size_t Episode::steps() const noexcept {
    std::size_t n = 0;
    for (const auto& t : tracks) n += t.steps.size();
    return n;
}

void validate_episode(const Episode& e, const ReplayDims& d, const std::string& origin) {
    for (const Track& t : e.tracks) {
        if (t.steps.empty()) {
            throw Error(origin + ": episode " + std::to_string(e.id) + ", agent " + std::to_string(t.agent) +
                        ": the track has no step");
        }
        for (std::size_t i = 0; i < t.steps.size(); ++i) {
            const Step& s = t.steps[i];
            auto fail = [&](const std::string& what) {
                throw Error(origin + ": episode " + std::to_string(e.id) + ", agent " + std::to_string(t.agent) +
                            ", step " + std::to_string(i) + ": " + what);
            };
            auto count = [&](std::size_t have, std::size_t want, const char* field) {
                if (have != want) {
                    fail(std::string(field) + " has " + std::to_string(have) + " values, the store expects " +
                         std::to_string(want));
                }
            };
            count(s.features.size(), d.obs_dim, "features");
            count(s.image.size(), d.image_bytes(), "image");
            count(s.continuous.size(), d.continuous_actions, "continuous action");
            count(s.embedding.size(), s.labelled ? d.embed_dim : 0, "embedding");
            if (d.discrete_actions > 0 ? (s.discrete < 0 || s.discrete >= static_cast<std::int32_t>(d.discrete_actions))
                                       : s.discrete != -1) {
                fail("discrete action " + std::to_string(s.discrete) + " is out of range");
            }
            if (s.complete && !s.labelled) fail("marked complete without an instruction label");
            if (s.instruction.size() > kMaxText || s.text.size() > kMaxText) fail("text longer than 1 MiB");
        }
    }
}

ReplayStore::ReplayStore(const ReplayDims& dims, std::size_t capacity) : dims_(dims), capacity_(capacity) {
    dims_.validate();
    if (capacity == 0) throw ConfigError("", 0, "capacity", "must be at least 1 episode");
}

void ReplayStore::add(Episode episode) {
    if (episode.id == 0) episode.id = next_id_;
    validate_episode(episode, dims_, "replay store");
    next_id_ = std::max(next_id_, episode.id + 1);
    episodes_.push_back(std::move(episode));
    while (episodes_.size() > capacity_) {
        episodes_.pop_front();
        ++dropped_;
    }
}

std::size_t ReplayStore::total_steps() const noexcept {
    std::size_t n = 0;
    for (const auto& e : episodes_) n += e.steps();
    return n;
}

std::size_t ReplayStore::labelled_steps() const noexcept {
    std::size_t n = 0;
    for (const auto& e : episodes_) {
        for (const auto& t : e.tracks) {
            for (const auto& s : t.steps) n += s.labelled ? 1 : 0;
        }
    }
    return n;
}

void ReplayStore::save(const std::string& path) const {
    std::vector<unsigned char> bytes = header_bytes(dims_);
    for (const auto& e : episodes_) {
        const auto rec = episode_bytes(e, dims_);
        bytes.insert(bytes.end(), rec.begin(), rec.end());
    }
    write_file(path, bytes);
}

ReplayStore ReplayStore::load(const std::string& path, std::size_t capacity, const ReplayDims* expected) {
    const auto bytes = read_all(path);
    In in(path, bytes.data(), bytes.size(), 0);
    std::uint32_t version = 0;
    const ReplayDims d = parse_header(in, path, expected, version);
    ReplayStore store(d, capacity);
    while (in.left() > 0) {
        Episode e = parse_episode(in, path, d, version);
        validate_episode(e, d, path);
        store.add(std::move(e));
    }
    return store;
}

struct ReplayWriter::File {
    std::ofstream out;
};

ReplayWriter::ReplayWriter(const std::string& path, const ReplayDims& dims) : path_(path), dims_(dims) {
    dims_.validate();
    std::ifstream probe(path, std::ios::binary);
    const bool exists = probe.good() && probe.peek() != std::ifstream::traits_type::eof();
    probe.close();
    if (exists) {
        // Every record must be whole before anything is appended after it, and of this writer's version.
        (void)ReplayStore::load(path, static_cast<std::size_t>(-1), &dims_);
        std::ifstream head(path, std::ios::binary);
        char bytes[12] = {};
        head.read(bytes, sizeof(bytes));
        std::uint32_t version = 0;
        std::memcpy(&version, bytes + 8, 4);
        if (version != kVersion) {
            throw Error(path + ": format version " + std::to_string(version) + " cannot be appended to (this writer "
                        "writes version " + std::to_string(kVersion) + "; load and save the store to convert it)");
        }
    }
    auto f = std::make_unique<File>();
    f->out.open(path, std::ios::binary | std::ios::app);
    if (!f->out) throw Error(path + ": cannot open the replay file for appending");
    if (!exists) {
        const auto h = header_bytes(dims_);
        f->out.write(reinterpret_cast<const char*>(h.data()), static_cast<std::streamsize>(h.size()));
        f->out.flush();
        if (!f->out) throw Error(path + ": cannot write the header");
    }
    file_ = f.release();
}

ReplayWriter::~ReplayWriter() { delete file_; }

void ReplayWriter::append(const Episode& episode) {
    validate_episode(episode, dims_, path_);
    const auto rec = episode_bytes(episode, dims_);
    file_->out.write(reinterpret_cast<const char*>(rec.data()), static_cast<std::streamsize>(rec.size()));
    file_->out.flush();
    if (!file_->out) throw Error(path_ + ": write failed (disk full?)");
}

}  // namespace i2a::trainer
