// i2a — the XCDR1 form of every neutral struct, written and read with fastcdr straight from and
// into the struct's own buffers: no generated class in between.
//
// Each type's fields are listed once (`fields` below) and walked by four archives: Size (the
// serialised length, as fastddsgen's getCdrSerializedSize computes it), Write (fastcdr serialise),
// Check (walks a received payload with bounds checks, copying nothing) and Read (deserialise into
// the caller's struct, reusing its capacity). The bytes are those fastddsgen's and
// idlc's types produce for idl/*.idl: plain CDR, @final, strings as NUL-terminated C strings (cut at
// an embedded NUL, as the generated code does), enums as 32-bit unsigned, booleans as one octet.
#pragma once

#include <fastcdr/Cdr.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "i2a/middleware/messages.hpp"

namespace i2a::mw::fastdds::codec {

namespace cdr = eprosima::fastcdr;

/// Thrown by the Check and Read archives for a payload that does not decode; caught by the type
/// support, never seen by Fast DDS.
struct Malformed {};

// ---- the field lists (N is the struct, const for Size and Write) ----

template <class N>
using bare = std::remove_const_t<N>;

template <class A, class N, std::enable_if_t<std::is_same_v<bare<N>, msg::Observation>, int> = 0>
void fields(A& a, N& n) {
    a.str(n.agent_id);
    a.prim(n.episode);
    a.prim(n.step);
    a.prim(n.stamp_ns);
    a.seq(n.features);
    a.enumeration(n.image_encoding, msg::ImageEncoding::Jpeg);
    a.prim(n.image_width);
    a.prim(n.image_height);
    a.seq(n.image_data);
    a.prim(n.reward);
    a.boolean(n.done);
    a.str(n.text_state);
}

template <class A, class N, std::enable_if_t<std::is_same_v<bare<N>, msg::Action>, int> = 0>
void fields(A& a, N& n) {
    a.str(n.agent_id);
    a.prim(n.episode);
    a.prim(n.step);
    a.prim(n.stamp_ns);
    a.boolean(n.has_discrete);
    a.prim(n.discrete);
    a.seq(n.continuous);
    a.prim(n.instruction_id);
    a.prim(n.p_stop);
}

template <class A, class N, std::enable_if_t<std::is_same_v<bare<N>, msg::Instruction>, int> = 0>
void fields(A& a, N& n) {
    a.str(n.agent_id);
    a.prim(n.epoch);
    a.prim(n.instruction_id);
    a.str(n.text);
    a.seq(n.embedding);
    a.prim(n.issued_step);
    a.str(n.planner);
    a.prim(n.stamp_ns);
}

template <class A, class N, std::enable_if_t<std::is_same_v<bare<N>, msg::StopEvent>, int> = 0>
void fields(A& a, N& n) {
    a.str(n.agent_id);
    a.prim(n.epoch);
    a.prim(n.instruction_id);
    a.prim(n.step);
    a.prim(n.p_stop);
    a.enumeration(n.cause, msg::StopCause::Stuck);
    a.prim(n.stamp_ns);
}

template <class A, class N, std::enable_if_t<std::is_same_v<bare<N>, msg::ChatMessage>, int> = 0>
void fields(A& a, N& n) {
    a.str(n.room);
    a.str(n.sender);
    a.str(n.recipient);
    a.prim(n.round);
    a.prim(n.sequence_number);
    a.str(n.text);
    a.prim(n.stamp_ns);
}

template <class A, class N, std::enable_if_t<std::is_same_v<bare<N>, msg::AgentStatus>, int> = 0>
void fields(A& a, N& n) {
    a.str(n.agent_id);
    a.enumeration(n.state, msg::AgentState::Error);
    a.prim(n.step);
    a.prim(n.stamp_ns);
    a.counters(n.counters);
}

template <class A, class N, std::enable_if_t<std::is_same_v<bare<N>, msg::Counter>, int> = 0>
void fields(A& a, N& n) {
    a.str(n.name);
    a.prim(n.value);
}

// ---- Size: the serialised length after the 4-byte encapsulation, as fastddsgen computes it ----

class SizeArchive {
public:
    /// With `bounds`, every string counts as 255 characters and every sequence as 100 elements:
    /// fastddsgen's getMaxCdrSerializedSize for unbounded types, which Fast DDS uses as the
    /// payload size its pools start from.
    explicit SizeArchive(bool bounds = false) : bounds_(bounds) {}

    std::size_t size() const noexcept { return pos_; }

    void str(const std::string& s) { add(4, 4 + (bounds_ ? 255 : s.size()) + 1); }
    template <class T>
    void prim(const T&) {
        add(sizeof(T), sizeof(T));
    }
    void boolean(const bool&) { add(1, 1); }
    template <class E>
    void enumeration(const E&, E) {
        add(4, 4);
    }
    template <class T>
    void seq(const std::vector<T>& v) {
        add(4, 4);
        const std::size_t n = bounds_ ? 100 : v.size();
        if (n > 0) add(sizeof(T), n * sizeof(T));
    }
    void counters(const std::vector<msg::Counter>& v) {
        add(4, 4);
        if (bounds_) {
            const msg::Counter c;
            for (int i = 0; i < 100; ++i) fields(*this, c);
        } else {
            for (const msg::Counter& c : v) fields(*this, c);
        }
    }

private:
    void add(std::size_t align, std::size_t bytes) { pos_ += cdr::Cdr::alignment(pos_, align) + bytes; }

    bool bounds_;
    std::size_t pos_ = 0;
};

template <class N>
std::size_t serialized_size(const N& n) {
    SizeArchive a;
    fields(a, n);
    return a.size();
}

// ---- Write ----

class WriteArchive {
public:
    explicit WriteArchive(cdr::Cdr& ser) : ser_(ser) {}

    void str(const std::string& s) { ser_ << s.c_str(); }
    template <class T>
    void prim(const T& v) {
        ser_ << v;
    }
    void boolean(const bool& b) { ser_ << b; }
    template <class E>
    void enumeration(const E& e, E) {
        ser_ << static_cast<std::uint32_t>(e);
    }
    template <class T>
    void seq(const std::vector<T>& v) {
        ser_ << static_cast<std::uint32_t>(v.size());
        ser_.serializeArray(v.data(), v.size());
    }
    void counters(const std::vector<msg::Counter>& v) {
        ser_ << static_cast<std::uint32_t>(v.size());
        for (const msg::Counter& c : v) fields(*this, c);
    }

private:
    cdr::Cdr& ser_;
};

// ---- Check and Read: a payload from the wire ----
//
// Decoded with a small cursor of our own rather than fastcdr's Cdr: skipping bytes with
// Cdr::jump leaves its alignment bookkeeping stale (the next field would be read unaligned), its
// string and vector reads allocate or resize before checking the length, and it throws
// BadParamException, which fastddsgen's deserialize does not catch.

/// A read position in an XCDR1 payload: alignment relative to the end of the encapsulation,
/// byte order from it, every read bounded by the payload's end.
class Cursor {
public:
    /// `data` starts at the 4-byte encapsulation. Accepts CDR_BE and CDR_LE only (a parameter
    /// list or XCDR2 is not what idl/ types are on the wire).
    Cursor(const unsigned char* data, std::size_t size) : end_(data + size) {
        if (size < 4 || data[0] != 0 || data[1] > 1) throw Malformed{};
        swap_ = (data[1] == 1) != (cdr::Cdr::DEFAULT_ENDIAN == cdr::Cdr::LITTLE_ENDIANNESS);
        origin_ = p_ = data + 4;
    }

    std::size_t left() const noexcept { return static_cast<std::size_t>(end_ - p_); }
    bool swapped() const noexcept { return swap_; }

    void align(std::size_t n) {
        const std::size_t off = static_cast<std::size_t>(p_ - origin_) % n;
        if (off != 0) take(n - off);
    }
    /// The next `n` bytes (unaligned), consumed.
    const unsigned char* take(std::size_t n) {
        if (n > left()) throw Malformed{};
        const unsigned char* q = p_;
        p_ += n;
        return q;
    }
    template <class T>
    T read() {
        align(sizeof(T));
        T v;
        std::memcpy(&v, take(sizeof(T)), sizeof(T));
        return swap_ ? byte_swapped(v) : v;
    }

    template <class T>
    static T byte_swapped(T v) noexcept {
        static_assert(std::is_trivially_copyable_v<T>);
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        std::memcpy(&v, b, sizeof(T));
        return v;
    }

private:
    const unsigned char* end_;
    const unsigned char* origin_ = nullptr;
    const unsigned char* p_ = nullptr;
    bool swap_ = false;
};

/// What both reading archives share.
class InputArchive {
protected:
    explicit InputArchive(Cursor& in) : in_(in) {}

    // A sequence length that the rest of the payload can hold at `element_bytes` each: checked
    // before anything is allocated for it, so a garbage length never reaches resize().
    std::uint32_t count(std::size_t element_bytes) {
        const auto n = in_.read<std::uint32_t>();
        if (n > in_.left() / element_bytes) throw Malformed{};
        return n;
    }

    // A CDR string: a length (the NUL included), then the characters. Returns them without a
    // trailing NUL; a sender that leaves the NUL out is tolerated, as fastcdr tolerates it.
    std::pair<const char*, std::size_t> chars() {
        const std::uint32_t length = count(1);
        if (length == 0) return {"", 0};
        const char* p = reinterpret_cast<const char*>(in_.take(length));
        return {p, p[length - 1] == '\0' ? length - 1 : length};
    }

    std::uint32_t enum_value(std::uint32_t max) {
        const auto v = in_.read<std::uint32_t>();
        if (v > max) throw Malformed{};
        return v;
    }

    bool boolean_value() {
        const auto v = in_.read<std::uint8_t>();
        if (v > 1) throw Malformed{};
        return v != 0;
    }

    Cursor& in_;
};

/// Walks a payload, checking every length against what is left and every enumerator and boolean
/// against its range; copies nothing. A payload it accepts, ReadArchive reads without failing.
class CheckArchive : private InputArchive {
public:
    explicit CheckArchive(Cursor& in) : InputArchive(in) {}

    void str(const std::string&) { (void)chars(); }
    template <class T>
    void prim(const T&) {
        (void)in_.read<T>();
    }
    void boolean(const bool&) { (void)boolean_value(); }
    template <class E>
    void enumeration(const E&, E max) {
        (void)enum_value(static_cast<std::uint32_t>(max));
    }
    template <class T>
    void seq(const std::vector<T>&) {
        const std::uint32_t n = count(sizeof(T));
        in_.align(sizeof(T));
        (void)in_.take(std::size_t{n} * sizeof(T));
    }
    void counters(const std::vector<msg::Counter>&) {
        const std::uint32_t n = count(4 + 1);  // no counter is shorter than its name's length and NUL
        const msg::Counter c;
        for (std::uint32_t i = 0; i < n; ++i) fields(*this, c);
    }
};

/// Deserialises into the caller's struct, reusing the capacity of its strings and vectors.
class ReadArchive : private InputArchive {
public:
    explicit ReadArchive(Cursor& in) : InputArchive(in) {}

    void str(std::string& s) {
        const auto [p, n] = chars();
        s.assign(p, n);
    }
    template <class T>
    void prim(T& v) {
        v = in_.read<T>();
    }
    void boolean(bool& b) { b = boolean_value(); }
    template <class E>
    void enumeration(E& e, E max) {
        e = static_cast<E>(enum_value(static_cast<std::uint32_t>(max)));
    }
    template <class T>
    void seq(std::vector<T>& v) {
        const std::uint32_t n = count(sizeof(T));
        in_.align(sizeof(T));
        v.resize(n);  // shrinking or within capacity: no allocation
        const unsigned char* src = in_.take(std::size_t{n} * sizeof(T));
        if (n == 0) return;
        std::memcpy(v.data(), src, std::size_t{n} * sizeof(T));
        if (in_.swapped() && sizeof(T) > 1) {
            for (T& x : v) x = Cursor::byte_swapped(x);
        }
    }
    void counters(std::vector<msg::Counter>& v) {
        const std::uint32_t n = count(4 + 1);
        v.resize(n);
        for (msg::Counter& c : v) fields(*this, c);
    }
};

}  // namespace i2a::mw::fastdds::codec
