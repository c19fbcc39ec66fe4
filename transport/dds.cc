#include "transport/dds.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <map>
#include <mutex>

#include "transport/cyclone_log.h"

namespace bioforage::dds {

extern const char* const kLoopbackConfigXml;

namespace {

// Domains created with the loopback config, shared by the participants of this process: the
// domain's handle (0 if it existed already) and the number of participants using it.
struct DomainRegistry {
  std::mutex mu;
  std::map<dds_domainid_t, std::pair<dds_entity_t, int>> domains;
};

DomainRegistry& Registry() {
  static DomainRegistry* registry = new DomainRegistry;
  return *registry;
}

}  // namespace

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error("DDS: " + what + ": " + dds_strretcode(rc)), rc_(rc) {}

dds_return_t Check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

const std::string& LoopbackConfigXml() {
  static const std::string xml(kLoopbackConfigXml);
  return xml;
}

Qos::Qos(const QosSpec& spec) : qos_(dds_create_qos()) {
  if (spec.reliable) {
    dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  } else {
    dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(
      qos_, spec.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (spec.depth > 0) {
    dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, spec.depth);
    if (spec.transient_local) {
      dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_LAST, spec.depth, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    }
  } else {
    dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, 0);
    if (spec.transient_local) {
      dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_ALL, 0, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    }
  }
  if (spec.liveliness_lease_s > 0) {
    dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC,
                        static_cast<dds_duration_t>(spec.liveliness_lease_s * 1e9));
  }
}

Participant::DomainUse::DomainUse(dds_domainid_t domain, const ParticipantOptions& options)
    : domain_(domain) {
  const NetworkOptions& network = options.network;
  InstallCycloneLogSummary();
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') {
    spdlog::log(network.empty() ? spdlog::level::debug : spdlog::level::info,
                "DDS domain {}: CYCLONEDDS_URI={} configures the network{}", domain, uri,
                network.empty() ? "" : " (--peers and --interface are ignored)");
    return;
  }
  DomainRegistry& reg = Registry();
  std::lock_guard<std::mutex> lock(reg.mu);
  auto it = reg.domains.find(domain);
  if (it == reg.domains.end()) {
    std::string xml = NetworkConfigXml(LoopbackConfigXml(), network);
    if (options.shared_memory) xml = SharedMemoryConfigXml(xml);
    spdlog::log(network.empty() ? spdlog::level::debug : spdlog::level::info, "DDS domain {}: {}",
                domain, DescribeNetwork(network));
    const dds_entity_t d = dds_create_domain(domain, xml.c_str());
    // PRECONDITION_NOT_MET: the domain exists already (made by code outside this class); use it.
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {
      Check(d, "create domain " + std::to_string(domain) + " (" + DescribeNetwork(network) + ")");
    }
    reg.domains[domain] = {d > 0 ? d : 0, 1};
  } else {
    ++it->second.second;
  }
  counted_ = true;
}

Participant::DomainUse::~DomainUse() {
  if (!counted_) return;
  DomainRegistry& reg = Registry();
  std::lock_guard<std::mutex> lock(reg.mu);
  auto it = reg.domains.find(domain_);
  if (it == reg.domains.end() || --it->second.second > 0) return;
  if (it->second.first > 0) dds_delete(it->second.first);
  reg.domains.erase(it);
}

namespace {

dds_entity_t CreateParticipant(dds_domainid_t domain, const ParticipantOptions& options) {
  const std::string what = "create participant on domain " + std::to_string(domain);
  const SecurityOptions& sec = options.security;
  dds_qos_t* qos = nullptr;
  if (!options.user_data.empty() || sec.enabled()) qos = dds_create_qos();
  if (!options.user_data.empty()) {
    dds_qset_userdata(qos, options.user_data.data(), options.user_data.size());
  }
  if (sec.enabled()) {
    const SecurityFiles files = FilesIn(sec.dir, sec.identity);
    CheckCredentials(files);
    SetSecurityProperties(qos, files);
  }
  const dds_entity_t p = dds_create_participant(domain, qos, nullptr);
  if (qos != nullptr) dds_delete_qos(qos);
  if (p < 0 && sec.enabled()) {
    throw SecurityError(sec.dir, "DDS Security refused the credentials of " + sec.identity + " (" +
                                     what + ": " + dds_strretcode(p) +
                                     "; Cyclone's log above says why)");
  }
  return Check(p, what);
}

}  // namespace

Participant::Participant(dds_domainid_t domain, const ParticipantOptions& options)
    : domain_(domain),
      domain_use_(domain, options),
      participant_(CreateParticipant(domain, options)) {}

Entity MakePublisher(const Participant& participant, const std::string& partition) {
  if (partition.empty()) return Entity();
  const char* parts[] = {partition.c_str()};
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition(q, 1, parts);
  const dds_entity_t pub = dds_create_publisher(participant.handle(), q, nullptr);
  dds_delete_qos(q);
  return Entity(Check(pub, "create publisher for partition " + partition));
}

Entity MakeSubscriber(const Participant& participant, const std::string& partition) {
  if (partition.empty()) return Entity();
  const char* parts[] = {partition.c_str()};
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition(q, 1, parts);
  const dds_entity_t sub = dds_create_subscriber(participant.handle(), q, nullptr);
  dds_delete_qos(q);
  return Entity(Check(sub, "create subscriber for partition " + partition));
}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(Check(dds_create_waitset(participant.handle()), "create waitset")) {}

WaitSet::~WaitSet() {
  for (dds_entity_t c : attached_) dds_waitset_detach(waitset_.handle(), c);
}

void WaitSet::AttachCondition(dds_entity_t condition) {
  Check(dds_waitset_attach(waitset_.handle(), condition, condition), "attach condition");
  attached_.push_back(condition);
}

bool WaitSet::Wait(std::chrono::nanoseconds timeout) const {
  const dds_return_t rc = dds_waitset_wait(waitset_.handle(), nullptr, 0, timeout.count());
  Check(rc, "wait");
  return rc > 0;
}

}  // namespace bioforage::dds
