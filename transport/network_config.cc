#include "transport/network_config.h"

#include <algorithm>
#include <stdexcept>

namespace bioforage::dds {
namespace {

constexpr char kSpdpInterval[] = "1s";

// True for a dotted IPv4 address or anything with a colon (IPv6); interface names have neither.
bool LooksLikeAddress(const std::string& s) {
  if (s.find(':') != std::string::npos) return true;
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= '0' && c <= '9') || c == '.';
  }) && std::count(s.begin(), s.end(), '.') == 3;
}

std::string Attribute(const std::string& what, const std::string& value) {
  if (value.empty() || value.find_first_of("\"<>&' \t\n") != std::string::npos) {
    throw std::invalid_argument("network config: " + what + " '" + value +
                                "' is empty or holds a character not allowed here");
  }
  return value;
}

// Replaces the element <tag>...</tag> of `xml` by `replacement`.
std::string ReplaceBlock(const std::string& xml, const std::string& tag,
                         const std::string& replacement) {
  const std::string open = "<" + tag + ">";
  const std::string close = "</" + tag + ">";
  const size_t begin = xml.find(open);
  const size_t end = begin == std::string::npos ? begin : xml.find(close, begin);
  if (end == std::string::npos) {
    throw std::invalid_argument("network config: the shipped Cyclone config has no " + open +
                                " block");
  }
  return xml.substr(0, begin) + replacement + xml.substr(end + close.size());
}

}  // namespace

std::vector<std::string> EffectivePeers(const NetworkOptions& net) {
  std::vector<std::string> out;
  auto add = [&](const std::string& p) {
    if (!p.empty() && std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  add(net.own_address);
  for (const std::string& p : net.peers) add(p);
  return out;
}

std::string NetworkConfigXml(const std::string& shipped, const NetworkOptions& net) {
  if (net.empty()) return shipped;
  std::string interfaces = "<Interfaces>\n        ";
  if (net.interface.empty()) {
    interfaces += "<NetworkInterface autodetermine=\"true\"/>";
  } else {
    interfaces += std::string("<NetworkInterface ") +
                  (LooksLikeAddress(net.interface) ? "address" : "name") + "=\"" +
                  Attribute("interface", net.interface) + "\"/>";
  }
  interfaces += "\n      </Interfaces>";
  std::string peers = "<Peers>";
  for (const std::string& p : EffectivePeers(net)) {
    peers += "\n        <Peer Address=\"" + Attribute("peer", p) + "\"/>";
  }
  peers += "\n      </Peers>";
  // Participants announce themselves every second (Cyclone's default is 30 s), so that after an
  // outage longer than the lease, when each side has dropped the other, they find each other
  // again within a second of the link's return.
  peers += "\n      <SPDPInterval>" + std::string(kSpdpInterval) + "</SPDPInterval>";
  return ReplaceBlock(ReplaceBlock(shipped, "Interfaces", interfaces), "Peers", peers);
}

std::string SharedMemoryConfigXml(const std::string& xml) {
  const size_t end = xml.rfind("</Domain>");
  if (end == std::string::npos || xml.find("<SharedMemory>") != std::string::npos) {
    throw std::invalid_argument(
        "shared-memory config: the Cyclone config has no </Domain> or has a <SharedMemory> block");
  }
  return xml.substr(0, end) +
         "  <SharedMemory>\n      <Enable>true</Enable>\n      <LogLevel>warn</LogLevel>\n    "
         "</SharedMemory>\n  " +
         xml.substr(end);
}

std::string DescribeNetwork(const NetworkOptions& net) {
  if (net.empty()) return "interface lo, peers 127.0.0.1";
  std::string out = "interface " + (net.interface.empty() ? "chosen by Cyclone" : net.interface);
  const std::vector<std::string> peers = EffectivePeers(net);
  out += ", peers ";
  for (size_t i = 0; i < peers.size(); ++i) out += (i ? ", " : "") + peers[i];
  if (peers.empty()) out += "none";
  return out;
}

}  // namespace bioforage::dds
