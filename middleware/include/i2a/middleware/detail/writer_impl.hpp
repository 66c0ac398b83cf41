// Template bodies of i2a::mw::Writer<T>. Included from writer.hpp only.
#pragma once

namespace i2a::mw {

template <class T>
Writer<T>::Writer(std::shared_ptr<ParticipantBackend> parent, const EndpointSpec& spec)
    : parent_(std::move(parent)),
      state_(std::make_unique<EndpointState>()),
      impl_(parent_->create_writer(spec, *state_)),
      topic_(spec.topic),
      qos_(spec.qos) {}

template <class T>
WriteResult Writer<T>::write(const T& sample) noexcept {
    WriteResult result;
    result.size_bytes = serialized_size_bound(sample);
    result.limit_bytes = static_cast<std::size_t>(qos_.max_sample_bytes);
    if (result.size_bytes > result.limit_bytes) {
        result.status = WriteStatus::TooLarge;
        return result;
    }
    result.status = impl_->write(&sample);
    return result;
}

template <class T>
bool Writer<T>::wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const {
    return state_->wait_matched(count, timeout);
}

template <class T>
bool Writer<T>::wait_for_acknowledgments(std::chrono::nanoseconds timeout) noexcept {
    return impl_->wait_for_acknowledgments(timeout);
}

}  // namespace i2a::mw
