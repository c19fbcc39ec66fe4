#include "transport/participant_directory.h"

#include <cstring>

namespace bioforage::dds {

ParticipantDirectory::ParticipantDirectory(const Participant& participant)
    : participant_(participant.handle()),
      reader_(Check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT,
                                      nullptr, nullptr),
                    "create reader for DCPSParticipant")) {}

std::vector<std::string> ParticipantDirectory::OthersUserData() {
  dds_guid_t own;
  Check(dds_get_guid(participant_, &own), "get own participant guid");
  std::vector<std::string> out;
  constexpr int kBatch = 64;
  void* samples[kBatch] = {nullptr};
  dds_sample_info_t infos[kBatch];
  const dds_return_t n = Check(
      dds_read_mask(reader_.handle(), samples, infos, kBatch, kBatch, DDS_ALIVE_INSTANCE_STATE),
      "read DCPSParticipant");
  for (int i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
    if (std::memcmp(&p->key, &own, sizeof own) == 0) continue;
    void* value = nullptr;
    size_t size = 0;
    if (p->qos != nullptr && dds_qget_userdata(p->qos, &value, &size) && value != nullptr) {
      if (size > 0) out.emplace_back(static_cast<const char*>(value), size);
      dds_free(value);
    }
  }
  if (n > 0) dds_return_loan(reader_.handle(), samples, n);
  return out;
}

}  // namespace bioforage::dds
