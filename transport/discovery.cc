#include "transport/discovery.h"

#include <algorithm>
#include <cstdio>

namespace bioforage::dds {
namespace {

std::string GuidText(const dds_guid_t& g) {
  std::string out;
  char byte[3];
  for (unsigned char b : g.v) {
    std::snprintf(byte, sizeof byte, "%02x", b);
    out += byte;
  }
  return out;
}

bool SameGuid(const dds_guid_t& a, const dds_guid_t& b) {
  return std::equal(a.v, a.v + sizeof a.v, b.v);
}

// Every sample of a built-in topic's reader: f(sample, alive) for each with valid data.
template <typename T, typename F>
void TakeBuiltin(dds_entity_t reader, const char* what, F&& f) {
  constexpr int kBatch = 32;
  void* samples[kBatch] = {nullptr};
  dds_sample_info_t infos[kBatch];
  for (;;) {
    const dds_return_t n = Check(dds_take(reader, samples, infos, kBatch, kBatch), what);
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        f(*static_cast<const T*>(samples[i]), infos[i].instance_state == DDS_IST_ALIVE);
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

std::vector<std::string> Partitions(const dds_qos_t* qos) {
  std::vector<std::string> out;
  uint32_t n = 0;
  char** parts = nullptr;
  if (qos != nullptr && dds_qget_partition(qos, &n, &parts) && n > 0) {
    for (uint32_t i = 0; i < n; ++i) {
      out.emplace_back(parts[i]);
      dds_free(parts[i]);
    }
    dds_free(parts);
  }
  return out;
}

Entity BuiltinReader(const Participant& p, dds_entity_t topic, const char* what) {
  return Entity(Check(dds_create_reader(p.handle(), topic, nullptr, nullptr), what));
}

}  // namespace

Discovery::Discovery(const Participant& participant)
    : publications_(
          BuiltinReader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, "read DCPSPublication")),
      subscriptions_(
          BuiltinReader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, "read DCPSSubscription")),
      participants_(
          BuiltinReader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, "read DCPSParticipant")) {
  Check(dds_get_guid(participant.handle(), &own_), "own GUID");
}

std::vector<DiscoveredEndpoint> Discovery::TakeEndpoints() {
  std::vector<DiscoveredEndpoint> out;
  for (const bool writer : {true, false}) {
    TakeBuiltin<dds_builtintopic_endpoint_t>(
        (writer ? publications_ : subscriptions_).handle(),
        writer ? "take DCPSPublication" : "take DCPSSubscription",
        [&](const dds_builtintopic_endpoint_t& e, bool alive) {
          if (SameGuid(e.participant_key, own_)) return;
          out.push_back(
              {e.topic_name, e.type_name, GuidText(e.key), Partitions(e.qos), writer, alive});
        });
  }
  return out;
}

std::vector<DiscoveredParticipant> Discovery::TakeParticipants() {
  std::vector<DiscoveredParticipant> out;
  TakeBuiltin<dds_builtintopic_participant_t>(
      participants_.handle(), "take DCPSParticipant",
      [&](const dds_builtintopic_participant_t& p, bool alive) {
        if (!SameGuid(p.key, own_)) out.push_back({GuidText(p.key), alive});
      });
  return out;
}

int64_t NowNs() { return dds_time(); }

}  // namespace bioforage::dds
