// The Cyclone XML for --peers / --interface: the shipped config with only its interface and its
// peers replaced (pure string building; no DDS traffic).
#include "transport/network_config.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "transport/dds.h"

namespace bioforage::dds {
namespace {

TEST(NetworkConfigTest, EmptyOptionsGiveTheShippedConfigUnchanged) {
  EXPECT_EQ(NetworkConfigXml(LoopbackConfigXml(), {}), LoopbackConfigXml());
  EXPECT_EQ(DescribeNetwork({}), "interface lo, peers 127.0.0.1");
}

TEST(NetworkConfigTest, ReplacesInterfaceAndPeersAndKeepsTheRest) {
  NetworkOptions net{{"10.1.0.1", "10.1.0.2"}, "10.1.0.3", "10.1.0.3"};
  const std::string xml = NetworkConfigXml(LoopbackConfigXml(), net);
  EXPECT_NE(xml.find("<NetworkInterface address=\"10.1.0.3\"/>"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("name=\"lo\""), std::string::npos) << xml;
  EXPECT_EQ(xml.find("<Peer Address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  // Own address first, then the peers, each once.
  const size_t own = xml.find("<Peer Address=\"10.1.0.3\"/>");
  const size_t p1 = xml.find("<Peer Address=\"10.1.0.1\"/>");
  const size_t p2 = xml.find("<Peer Address=\"10.1.0.2\"/>");
  ASSERT_NE(own, std::string::npos);
  ASSERT_NE(p1, std::string::npos);
  ASSERT_NE(p2, std::string::npos);
  EXPECT_LT(own, p1);
  EXPECT_LT(p1, p2);
  // What the shipped config says besides the network stays.
  for (const char* kept :
       {"<AllowMulticast>false</AllowMulticast>", "<MaxMessageSize>65500B</MaxMessageSize>",
        "<MaxAutoParticipantIndex>110</MaxAutoParticipantIndex>",
        "<LeaseDuration>3s</LeaseDuration>", "<ParticipantIndex>auto",
        "<SPDPInterval>1s</SPDPInterval>"}) {
    EXPECT_NE(xml.find(kept), std::string::npos) << kept << "\n" << xml;
  }
}

TEST(NetworkConfigTest, AnInterfaceNameIsANameAndTheOwnAddressIsAddedOnce) {
  NetworkOptions net{{"10.1.0.3", "world-host"}, "eth0", "10.1.0.3"};
  const std::string xml = NetworkConfigXml(LoopbackConfigXml(), net);
  EXPECT_NE(xml.find("<NetworkInterface name=\"eth0\"/>"), std::string::npos) << xml;
  EXPECT_EQ(EffectivePeers(net), (std::vector<std::string>{"10.1.0.3", "world-host"}));
  EXPECT_EQ(DescribeNetwork(net), "interface eth0, peers 10.1.0.3, world-host");
  const std::string v6 = NetworkConfigXml(LoopbackConfigXml(), {{}, "fe80::1", ""});
  EXPECT_NE(v6.find("address=\"fe80::1\""), std::string::npos) << v6;
}

TEST(NetworkConfigTest, RejectsValuesThatWouldBreakTheXmlAndAConfigWithoutTheBlocks) {
  EXPECT_THROW(NetworkConfigXml(LoopbackConfigXml(), {{"a\"b"}, "", ""}), std::invalid_argument);
  EXPECT_THROW(NetworkConfigXml(LoopbackConfigXml(), {{}, "eth0<", ""}), std::invalid_argument);
  EXPECT_THROW(NetworkConfigXml("<CycloneDDS/>", {{"10.0.0.1"}, "", ""}), std::invalid_argument);
}

TEST(NetworkConfigTest, SharedMemoryAddsTheBlockInsideTheDomainAndKeepsTheRest) {
  const std::string& shipped = LoopbackConfigXml();
  const std::string xml = SharedMemoryConfigXml(shipped);
  const size_t block = xml.find("<SharedMemory>\n      <Enable>true</Enable>");
  ASSERT_NE(block, std::string::npos) << xml;
  EXPECT_LT(block, xml.rfind("</Domain>"));
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos) << xml;
  const std::string tail = shipped.substr(shipped.rfind("</Domain>"));
  EXPECT_EQ(xml.substr(xml.size() - tail.size()), tail);
  const size_t end = shipped.rfind("</Domain>");  // all before the shipped </Domain> is kept
  EXPECT_EQ(xml.substr(0, end), shipped.substr(0, end));
  EXPECT_THROW(SharedMemoryConfigXml("<CycloneDDS/>"), std::invalid_argument);
  EXPECT_THROW(SharedMemoryConfigXml(xml), std::invalid_argument);  // not twice
}

}  // namespace
}  // namespace bioforage::dds
