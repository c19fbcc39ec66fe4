// What DDS discovery knows of a domain's endpoints and participants, read from Cyclone's built-in
// topics (DCPSPublication, DCPSSubscription, DCPSParticipant), in our own terms: what
// `bioforage topics` lists. This participant's own endpoints and itself are left out.
#ifndef BIOFORAGE_TRANSPORT_DISCOVERY_H_
#define BIOFORAGE_TRANSPORT_DISCOVERY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "transport/dds.h"

namespace bioforage::dds {

// One writer or reader as announced, or its going away (alive false).
struct DiscoveredEndpoint {
  std::string topic;  // the DDS topic name
  std::string type;   // the DDS type name
  std::string guid;   // the endpoint's GUID in hex
  std::vector<std::string> partitions;
  bool writer = false;
  bool alive = false;
};

// A participant as announced, or its going away.
struct DiscoveredParticipant {
  std::string guid;
  bool alive = false;
};

class Discovery {
 public:
  explicit Discovery(const Participant& participant);
  // The endpoints announced (or gone) since the last call, writers first.
  std::vector<DiscoveredEndpoint> TakeEndpoints();
  // The participants announced (or gone) since the last call.
  std::vector<DiscoveredParticipant> TakeParticipants();

 private:
  dds_guid_t own_{};
  Entity publications_;
  Entity subscriptions_;
  Entity participants_;
};

// DDS's clock (the clock of SampleInfo::source_timestamp_ns), ns since the Unix epoch.
int64_t NowNs();

}  // namespace bioforage::dds

#endif  // BIOFORAGE_TRANSPORT_DISCOVERY_H_
