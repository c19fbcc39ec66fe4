#include "process/network_flags.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>

#include "core/exit_codes.h"

namespace bioforage {
namespace {

// Cyclone's discovery port for domain 0 (any port does: a UDP connect sends nothing).
constexpr uint16_t kProbePort = 7400;

struct Interface {
  std::string name;
  std::string address;
};

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::string AddressText(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return buf;
}

// The host's IPv4 interfaces that are up.
std::vector<Interface> Interfaces() {
  std::vector<Interface> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    out.push_back({i->ifa_name, AddressText(*reinterpret_cast<const sockaddr_in*>(i->ifa_addr))});
  }
  freeifaddrs(list);
  return out;
}

// The peer's IPv4 address, or nullopt with the resolver's reason in *why.
std::optional<std::string> Resolve(const std::string& host, std::string* why) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || res == nullptr) {
    *why = rc != 0 ? gai_strerror(rc) : "no IPv4 address";
    return std::nullopt;
  }
  const std::string addr = AddressText(*reinterpret_cast<const sockaddr_in*>(res->ai_addr));
  freeaddrinfo(res);
  return addr;
}

// The local address the kernel would send from to reach `address`, or nullopt with the reason.
std::optional<std::string> RouteSource(const std::string& address, std::string* why) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {
    *why = std::strerror(errno);
    return std::nullopt;
  }
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(kProbePort);
  inet_pton(AF_INET, address.c_str(), &to.sin_addr);
  sockaddr_in from{};
  socklen_t len = sizeof from;
  std::optional<std::string> out;
  if (connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&from), &len) != 0) {
    *why = std::strerror(errno);
  } else {
    out = AddressText(from);
  }
  close(fd);
  return out;
}

std::optional<Interface> FindInterface(const std::vector<Interface>& all, const std::string& key) {
  for (const Interface& i : all) {
    if (i.name == key || i.address == key) return i;
  }
  return std::nullopt;
}

std::string Listing(const std::vector<Interface>& all) {
  std::vector<std::string> parts;
  for (const Interface& i : all) parts.push_back(i.name + " " + i.address);
  return parts.empty() ? "none" : Join(parts, ", ");
}

}  // namespace

std::vector<std::string> NetworkFlags::AsArgs() const {
  std::vector<std::string> out;
  if (!peers_given.empty()) out.insert(out.end(), {"--peers", Join(peers_given, ",")});
  if (!interface_given.empty()) out.insert(out.end(), {"--interface", interface_given});
  return out;
}

std::string NetworkFlags::Describe() const {
  if (!given()) return "loopback";
  return (resolved.peers.empty() ? std::string("no peers") : Join(resolved.peers, ", ")) + " via " +
         interface_name + " (" + resolved.own_address + ")";
}

void SplitPeers(NetworkFlags* f) {
  f->peers_given.clear();
  if (f->peers_text.empty()) return;
  size_t start = 0;
  while (true) {
    const size_t comma = f->peers_text.find(',', start);
    const std::string host = f->peers_text.substr(start, comma - start);
    if (host.find_first_not_of(" \t") == std::string::npos) {
      throw flags::ValidationError(
          "--peers", "an empty host in '" + f->peers_text + "' (HOST[,HOST...], e.g. hostA,hostB)");
    }
    f->peers_given.push_back(host);
    if (comma == std::string::npos) return;
    start = comma + 1;
  }
}

void ResolveNetworkFlags(NetworkFlags* f) {
  f->resolved = NetworkOptions{};
  f->interface_name.clear();
  if (!f->given()) return;
  const std::vector<Interface> all = Interfaces();
  std::string why;
  for (const std::string& p : f->peers_given) {
    std::optional<std::string> addr = Resolve(p, &why);
    if (!addr) throw flags::ValidationError("--peers", "cannot resolve '" + p + "': " + why);
    f->resolved.peers.push_back(*addr);
  }
  std::optional<Interface> iface;
  if (!f->interface_given.empty()) {
    iface = FindInterface(all, f->interface_given);
    if (!iface) {
      throw flags::ValidationError("--interface", "no IPv4 interface '" + f->interface_given +
                                                      "' on this host (it has: " + Listing(all) +
                                                      ")");
    }
  }
  for (size_t i = 0; i < f->resolved.peers.size(); ++i) {
    const std::string& p = f->resolved.peers[i];
    std::optional<std::string> src = RouteSource(p, &why);
    if (!src) {
      throw flags::ValidationError(
          "--peers", "no route from this host to '" + f->peers_given[i] + "' (" + p + "): " + why);
    }
    if (!iface) iface = FindInterface(all, *src);
    const bool local = FindInterface(all, p).has_value();
    if (iface && *src != iface->address && !local) {
      throw flags::ValidationError(
          "--peers", "'" + f->peers_given[i] + "' (" + p + ") is reached from " + *src +
                         ", not through --interface " + iface->name + " (" + iface->address +
                         "): DDS would never reach it");
    }
  }
  if (!iface) {
    throw flags::ValidationError(
        "--peers", "found no interface of this host toward " + Join(f->peers_given, ","));
  }
  f->resolved.interface = iface->address;
  f->resolved.own_address = iface->address;
  f->interface_name = iface->name;
}

WaitingNotice::WaitingNotice(std::string peer, int domain, const NetworkFlags& net, double every_s)
    : peer_(std::move(peer)), domain_(domain), where_(net.Describe()), every_s_(every_s) {}

void WaitingNotice::Poll(double now_s) {
  if (next_s_ >= 0 && now_s < next_s_) return;
  spdlog::info("waiting for the {} on domain {} (peers: {})", peer_, domain_, where_);
  next_s_ = now_s + every_s_;
}

int NeverHeard(const std::string& peer, int domain, const NetworkFlags& net, double waited_s) {
  if (!net.given()) {
    spdlog::error("no {} on domain {} after {:.0f} s: the {} is gone or was never started; exiting",
                  peer, domain, waited_s, peer);
    return kExitFailure;
  }
  spdlog::error(
      "--peers {}: no {} reached on domain {} in {:.0f} s ({}); check the peer list, "
      "the domain and the firewall (docs/deploy.md)",
      Join(net.peers_given, ","), peer, domain, waited_s, net.Describe());
  return kExitBadInput;
}

void AddNetworkFlags(flags::App& app, NetworkFlags* flags) {
  app.add_option("--peers", flags->peers_text,
                 "Hosts (names or addresses) to find the other processes on, comma-separated; "
                 "this host's own address is added; default: loopback only. CYCLONEDDS_URI, if "
                 "set, overrides")
      ->check(flags::NonEmpty)
      ->type_name("HOST[,HOST...]");
  app.add_option("--interface", flags->interface_given,
                 "Network interface (name or address) DDS uses; default: the one toward the "
                 "first peer, or lo without --peers")
      ->type_name("NAME|ADDRESS");
  app.parse_complete_callback([flags] {
    SplitPeers(flags);
    ResolveNetworkFlags(flags);
  });
}

}  // namespace bioforage
