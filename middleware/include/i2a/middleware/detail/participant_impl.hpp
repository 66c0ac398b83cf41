// Template bodies of i2a::mw::Participant. Included from participant.hpp only.
#pragma once

namespace i2a::mw {

template <class T>
Writer<T> Participant::create_writer(const QosProfile& qos, std::string_view topic) {
    return Writer<T>(backend_, make_spec(message_traits<T>::kind, qos, topic));
}

template <class T>
Reader<T> Participant::create_reader(const QosProfile& qos, std::string_view topic) {
    return Reader<T>(backend_, make_spec(message_traits<T>::kind, qos, topic));
}

template <class T>
Reader<T> Participant::create_reader(const QosProfile& qos, std::string_view topic, const ReaderOptions& options) {
    return Reader<T>(backend_, make_spec(message_traits<T>::kind, qos, topic, &options));
}

}  // namespace i2a::mw
