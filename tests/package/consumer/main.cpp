// Creates a participant of every compiled-in vendor through an installed i2a.
#include <i2a/middleware/backend_registry.hpp>
#include <i2a/middleware/participant.hpp>
#include <iostream>

int main() {
    for (const std::string& vendor : i2a::mw::compiled_vendors()) {
        i2a::mw::TransportConfig t;
        t.vendor = vendor;
        t.domain_id = 229;
        i2a::mw::Participant p(t);
        auto w = p.create_writer<i2a::msg::Action>(i2a::mw::default_qos(i2a::mw::MessageKind::Action));
        std::cout << vendor << " " << w.topic() << "\n";
    }
    return i2a::mw::compiled_vendors().empty() ? 1 : 0;
}
