// Where a DDS participant's traffic goes: filled from --peers / --interface by
// process/network_flags.h, turned into Cyclone XML by transport/network_config.h. A plain struct,
// so neither of those layers needs the other.
#ifndef BIOFORAGE_CORE_NETWORK_OPTIONS_H_
#define BIOFORAGE_CORE_NETWORK_OPTIONS_H_

#include <string>
#include <vector>

namespace bioforage {

// Empty (the default): the shipped loopback config as is.
struct NetworkOptions {
  std::vector<std::string> peers;  // unicast peers (addresses or names Cyclone resolves)
  std::string interface;           // interface name ("eth0") or address ("10.1.0.2"); empty: lo
  std::string own_address;         // this host's address on that interface, added to the peers
  bool empty() const { return peers.empty() && interface.empty() && own_address.empty(); }
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_NETWORK_OPTIONS_H_
