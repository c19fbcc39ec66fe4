// The other participants of a domain as DDS discovery knows them, by their USER_DATA
// (ParticipantOptions::user_data): how an agent finds out that another process already drives
// its robot (agent/agent_claim.h). Reads the built-in DCPSParticipant topic; only participants
// alive now are listed, this process's own ones excepted.
#ifndef BIOFORAGE_TRANSPORT_PARTICIPANT_DIRECTORY_H_
#define BIOFORAGE_TRANSPORT_PARTICIPANT_DIRECTORY_H_

#include <string>
#include <vector>

#include "transport/dds.h"

namespace bioforage::dds {

class ParticipantDirectory {
 public:
  explicit ParticipantDirectory(const Participant& participant);
  // The non-empty USER_DATA of every other participant alive on the domain.
  std::vector<std::string> OthersUserData();

 private:
  dds_entity_t participant_;
  Entity reader_;
};

}  // namespace bioforage::dds

#endif  // BIOFORAGE_TRANSPORT_PARTICIPANT_DIRECTORY_H_
