// Unit: the YAML network section as Cyclone configuration, and the order of configuration sources.
// (That Cyclone accepts and acts on it is shown by backend_test and netns_test.)
#include "network_xml.hpp"

#include <gtest/gtest.h>

#include <string>

#include "i2a/core/error.hpp"

namespace i2a::mw::cyclonedds {
namespace {

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

TEST(NetworkXml, DefaultsLeaveInterfacesAndDiscoveryToCyclone) {
    const std::string xml = render_network_xml(NetworkConfig{});
    EXPECT_TRUE(contains(xml, "<AllowMulticast>default</AllowMulticast>")) << xml;
    EXPECT_TRUE(contains(xml, "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>")) << xml;
    EXPECT_FALSE(contains(xml, "<Interfaces>")) << xml;
    EXPECT_FALSE(contains(xml, "<Peers>")) << xml;
    EXPECT_FALSE(contains(xml, "<ParticipantIndex>")) << xml;
    EXPECT_EQ(xml.rfind("<CycloneDDS><Domain id=\"any\">", 0), 0u) << xml;
}

TEST(NetworkXml, UnicastOnlyWithoutPeersProbesLoopbackAtKnownPorts) {
    NetworkConfig n;
    n.multicast = false;
    const std::string xml = render_network_xml(n);
    EXPECT_TRUE(contains(xml, "<AllowMulticast>false</AllowMulticast>")) << xml;
    EXPECT_TRUE(contains(xml, "<ParticipantIndex>auto</ParticipantIndex>")) << xml;
    EXPECT_TRUE(contains(xml, "<Peers><Peer address=\"127.0.0.1\"/></Peers>")) << xml;
}

TEST(NetworkXml, PeersWithMulticastAreAddedAndEscaped) {
    NetworkConfig n;
    n.initial_peers = {"robot-7.local", "10.0.0.2", "a&b"};
    n.max_participant_index = 40;
    const std::string xml = render_network_xml(n);
    EXPECT_TRUE(contains(xml, "<AllowMulticast>default</AllowMulticast>")) << xml;
    EXPECT_TRUE(contains(xml, "<ParticipantIndex>auto</ParticipantIndex>")) << xml;
    EXPECT_TRUE(contains(xml,
                         "<Peers><Peer address=\"robot-7.local\"/><Peer address=\"10.0.0.2\"/>"
                         "<Peer address=\"a&amp;b\"/></Peers>"))
        << xml;
    EXPECT_TRUE(contains(xml, "<MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>")) << xml;
    EXPECT_FALSE(contains(xml, "127.0.0.1")) << xml;
}

TEST(NetworkXml, InterfacesGoByAddressOrByName) {
    NetworkConfig n;
    n.interfaces = {"lo", "192.168.7.3", "eth\"0"};
    const std::string xml = render_network_xml(n);
    EXPECT_TRUE(contains(xml,
                         "<Interfaces><NetworkInterface name=\"lo\"/><NetworkInterface address=\"192.168.7.3\"/>"
                         "<NetworkInterface name=\"eth&quot;0\"/></Interfaces>"))
        << xml;
}

TEST(NetworkXml, EmptyEntriesAndBadIndicesNameTheKey) {
    NetworkConfig n;
    n.interfaces = {"lo", ""};
    try {
        (void)render_network_xml(n);
        FAIL() << "an empty interface was accepted";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "transport.network.interfaces[1]");
    }
    n = NetworkConfig{};
    n.initial_peers = {""};
    EXPECT_THROW((void)render_network_xml(n), ConfigError);
    n = NetworkConfig{};
    n.max_participant_index = 121;
    try {
        (void)render_network_xml(n);
        FAIL() << "participant index 121 was accepted";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "transport.network.max_participant_index");
        EXPECT_TRUE(contains(e.what(), "121")) << e.what();
    }
}

TEST(DomainConfig, SourcesGoEnvironmentThenYamlThenVendorFile) {
    EXPECT_EQ(compose_domain_config("", "<CycloneDDS/>", ""), "<CycloneDDS/>");
    EXPECT_EQ(compose_domain_config("", "<CycloneDDS/>", "conf/cyclone.xml"), "<CycloneDDS/>,file://conf/cyclone.xml");
    EXPECT_EQ(compose_domain_config("file:///etc/cyclone.xml", "<CycloneDDS/>", "/srv/x.xml"),
              "file:///etc/cyclone.xml,<CycloneDDS/>,file:///srv/x.xml");
}

TEST(DomainConfig, AVendorFileNameWithACommaIsRefused) {
    try {
        (void)compose_domain_config("", "<CycloneDDS/>", "a,b.xml");
        FAIL() << "a file name with a comma was accepted";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), "a,b.xml");
        EXPECT_EQ(e.key(), "transport.vendor_xml");
    }
}

}  // namespace
}  // namespace i2a::mw::cyclonedds
