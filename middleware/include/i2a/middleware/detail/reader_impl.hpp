// Template bodies of i2a::mw::Reader<T>. Included from reader.hpp only.
#pragma once

namespace i2a::mw {

template <class T>
Reader<T>::Reader(std::shared_ptr<ParticipantBackend> parent, const EndpointSpec& spec)
    : parent_(std::move(parent)),
      state_(std::make_unique<EndpointState>()),
      impl_(parent_->create_reader(spec, *state_)),
      topic_(spec.topic),
      qos_(spec.qos) {}

template <class T>
bool Reader<T>::take_one(T& out, SampleInfo* info) noexcept {
    return impl_->take_one(&out, info);
}

template <class T>
std::optional<T> Reader<T>::take_one() {
    T sample;
    if (!impl_->take_one(&sample, nullptr)) return std::nullopt;
    return sample;
}

template <class T>
std::vector<T> Reader<T>::take(std::size_t max) {
    std::vector<T> out;
    T sample;
    while (out.size() < max && impl_->take_one(&sample, nullptr)) out.push_back(std::move(sample));
    return out;
}

template <class T>
std::vector<T> Reader<T>::read(std::size_t max) {
    std::vector<T> out;
    impl_->read_all(&out, max);
    return out;
}

template <class T>
bool Reader<T>::wait_for_data(std::chrono::nanoseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        // Read the generation before looking at the cache so a notification in between wakes us.
        const std::uint64_t generation = state_->data_generation();
        if (impl_->available() > 0) return true;
        const auto left = deadline - std::chrono::steady_clock::now();
        if (left <= std::chrono::nanoseconds::zero()) return false;
        if (!state_->wait_data_since(generation, left)) return impl_->available() > 0;
    }
}

template <class T>
bool Reader<T>::wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const {
    return state_->wait_matched(count, timeout);
}

}  // namespace i2a::mw
