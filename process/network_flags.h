// --peers and --interface for every process that joins a DDS domain, and for the launcher:
//
//   NetworkFlags net;
//   AddNetworkFlags(app, &net);
//   ... dds::Participant participant(domain, dds::OnNetwork(net.resolved));
//
// After parsing, `resolved.peers` holds the peers' addresses (names resolved once, at start),
// `resolved.interface` the interface's address and `resolved.own_address` this host's address on
// it (Cyclone needs it among the peers, or two processes on the same host never find each other
// with multicast off). Without either flag `resolved` stays empty: loopback only. Bad input exits
// kExitBadInput (2) at start, naming the flag and value: an unresolvable peer, an unknown
// interface, a peer this host has no route to.
#ifndef BIOFORAGE_PROCESS_NETWORK_FLAGS_H_
#define BIOFORAGE_PROCESS_NETWORK_FLAGS_H_

#include <string>
#include <vector>

#include "core/network_options.h"
#include "process/flags.h"

namespace bioforage {

struct NetworkFlags {
  std::string peers_text;                // --peers as typed: HOST[,HOST...]
  std::vector<std::string> peers_given;  // its hosts (names or addresses), none empty
  std::string interface_given;           // --interface as typed (a name or an address)
  // Resolved after parsing: the peers' addresses, the interface's address, this host's address.
  NetworkOptions resolved;
  std::string interface_name;  // the interface's name ("eth0"), for messages
  bool given() const { return !peers_given.empty() || !interface_given.empty(); }
  // "--peers a,b --interface eth0" (what was typed, for a child's command line), or "".
  std::vector<std::string> AsArgs() const;
  // "10.1.0.1, 10.1.0.2 via eth0 (10.1.0.3)", or "loopback" without the flags.
  std::string Describe() const;
};

// Adds --peers HOST[,HOST...] and --interface NAME|ADDRESS; resolves them when parsing completes.
void AddNetworkFlags(flags::App& app, NetworkFlags* flags);

// Splits flags->peers_text into flags->peers_given; throws flags::ValidationError naming --peers
// for an empty host (",,", "a,", "").
void SplitPeers(NetworkFlags* flags);

// Resolves flags->peers_given and flags->interface_given into the other fields. Throws
// flags::ValidationError naming the flag and value. AddNetworkFlags calls it after parsing.
void ResolveNetworkFlags(NetworkFlags* flags);

// While a node has not heard its peer yet: logs "waiting for the world on domain 7 (peers:
// 10.1.0.1, 10.1.0.2 via eth0 (10.1.0.3))" at once and every `every_s` after.
class WaitingNotice {
 public:
  WaitingNotice(std::string peer, int domain, const NetworkFlags& net, double every_s = 5.0);
  void Poll(double now_s);

 private:
  std::string peer_;
  int domain_;
  std::string where_;
  double every_s_;
  double next_s_ = -1.0;
};

// When the startup timeout passes without ever hearing `peer`: logs why and returns the exit
// code: kExitBadInput naming --peers when the peers were given (they cannot reach it), else
// kExitFailure.
int NeverHeard(const std::string& peer, int domain, const NetworkFlags& net, double waited_s);

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_NETWORK_FLAGS_H_
