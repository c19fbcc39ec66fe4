// The Cyclone DDS XML for a participant that talks to other hosts: the shipped config
// (configs/cyclonedds.xml: message size, lease, participant index range, multicast off) with its
// interface and unicast peers replaced. Pure string building: names are resolved by the caller
// (process/network_flags.h), so this is unit-tested without a network.
#ifndef BIOFORAGE_TRANSPORT_NETWORK_CONFIG_H_
#define BIOFORAGE_TRANSPORT_NETWORK_CONFIG_H_

#include <string>
#include <vector>

#include "core/network_options.h"

namespace bioforage::dds {

using ::bioforage::NetworkOptions;

// The peers Cyclone is given: `own_address` first (without it, two participants on the same host
// never find each other once multicast is off), then `peers` in order, each once.
std::vector<std::string> EffectivePeers(const NetworkOptions& net);

// `shipped` with its <Interfaces> block replaced by `net.interface` (an address when it parses as
// an IPv4 or IPv6 address, a name otherwise) and its <Peers> block by EffectivePeers(net), with
// an SPDPInterval of 1 s after it (rediscovery within a second after an outage).
// Returns `shipped` unchanged when `net` is empty. Throws std::invalid_argument when `shipped`
// lacks either block or a value holds a character that cannot stand in an XML attribute.
std::string NetworkConfigXml(const std::string& shipped, const NetworkOptions& net);

// `xml` with Cyclone's shared memory (iceoryx) enabled: a <SharedMemory> block (Enable true,
// LogLevel warn) before its </Domain>. Cyclone 0.10.2 then carries a sample between two
// processes of this host through iceoryx when its writer's and reader's QoS allow it (keep-last
// history, volatile or transient-local durability, automatic liveliness); iox-roudi must run.
// Throws std::invalid_argument when `xml` has no </Domain> or has a <SharedMemory> block.
std::string SharedMemoryConfigXml(const std::string& xml);

// One line for the log: "interface eth0, peers 10.1.0.2, 10.1.0.1" ("interface lo, peers
// 127.0.0.1" for the shipped config).
std::string DescribeNetwork(const NetworkOptions& net);

}  // namespace bioforage::dds

#endif  // BIOFORAGE_TRANSPORT_NETWORK_CONFIG_H_
