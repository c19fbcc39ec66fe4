// Thin C++ RAII over Cyclone DDS's C API: every entity is deleted by its owner's destructor,
// and every failing call throws DdsError with what was being done.
#ifndef BIOFORAGE_DDS_H_
#define BIOFORAGE_DDS_H_

#include <dds/dds.h>
#include <dds/ddsc/dds_loan_api.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "transport/network_config.h"
#include "transport/security.h"

namespace bioforage::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  dds_return_t code() const { return rc_; }

 private:
  dds_return_t rc_;
};

// Throws DdsError if rc < 0; returns rc otherwise.
dds_return_t Check(dds_return_t rc, const std::string& what);
// The same for a call made every tick: the message "<what> <name>" is built only on failure, so
// a successful call allocates nothing.
inline dds_return_t Check(dds_return_t rc, const char* what, const std::string& name) {
  if (rc < 0) throw DdsError(std::string(what) + " " + name, rc);
  return rc;
}

// The Cyclone DDS XML the project ships (configs/cyclonedds.xml, compiled in): loopback only,
// unicast peer 127.0.0.1, no multicast, automatic participant index with room for 110.
const std::string& LoopbackConfigXml();

// Owns one DDS entity handle.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { Reset(); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      Reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  dds_entity_t handle() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void Reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

// QoS as the project uses it.
struct QosSpec {
  bool reliable = true;
  bool transient_local = true;
  int depth = 1;                  // KEEP_LAST depth; <= 0 means KEEP_ALL
  std::string partition;          // empty: the default partition
  double liveliness_lease_s = 0;  // > 0: AUTOMATIC liveliness with this lease
};

// Owns a dds_qos_t.
class Qos {
 public:
  explicit Qos(const QosSpec& spec);
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// How a participant joins its domain.
struct ParticipantOptions {
  // Network: interface and unicast peers; empty: loopback only (the shipped config).
  NetworkOptions network;
  // The participant's USER_DATA QoS, seen by every other participant (ParticipantDirectory);
  // empty: none.
  std::string user_data;
  // DDS Security (transport/security.h): the credentials of one identity; none by default.
  SecurityOptions security;
  // Cyclone's shared-memory transport (iceoryx) between the participants of this host
  // (SharedMemoryConfigXml); iceoryx's daemon iox-roudi must run. Off by default; only
  // bench_pingpong --shm turns it on (docs/performance.md, section 3).
  bool shared_memory = false;
};

// Options with the network and security parts set (the mains' one-liner).
inline ParticipantOptions OnNetwork(NetworkOptions network, SecurityOptions security = {}) {
  ParticipantOptions options;
  options.network = std::move(network);
  options.security = std::move(security);
  return options;
}

// A domain participant on `domain`. Unless CYCLONEDDS_URI is set, the domain is first created
// with LoopbackConfigXml(), or with NetworkConfigXml(LoopbackConfigXml(), options.network) when
// the options name peers or an interface, so nothing leaves loopback by default (and with
// SharedMemoryConfigXml over it when options.shared_memory). The first
// participant of a process on a domain logs which interface and peers it uses (at info when
// options name peers or an interface, at debug otherwise). Cyclone's own log goes
// through a sink that summarises repeated warnings (transport/cyclone_log.h). With
// options.security, the credentials are checked first (SecurityError if bad) and the participant
// authenticates, encrypts and is access-controlled as its permissions say.
class Participant {
 public:
  explicit Participant(dds_domainid_t domain, const ParticipantOptions& options = {});
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t handle() const { return participant_.handle(); }
  dds_domainid_t domain() const { return domain_; }

 private:
  // This participant's use of the loopback domain: the domain created with the loopback config
  // is shared by the participants of this process and deleted when the last one goes.
  class DomainUse {
   public:
    DomainUse(dds_domainid_t domain, const ParticipantOptions& options);
    ~DomainUse();
    DomainUse(const DomainUse&) = delete;
    DomainUse& operator=(const DomainUse&) = delete;

   private:
    dds_domainid_t domain_;
    bool counted_ = false;  // false when CYCLONEDDS_URI configures the domain instead
  };

  dds_domainid_t domain_;
  DomainUse domain_use_;  // released after the participant (members die in reverse order)
  Entity participant_;
};

// A topic of sample type T (an idlc-generated C struct) with its descriptor.
template <typename T>
class Topic {
 public:
  Topic(const Participant& participant, const dds_topic_descriptor_t* desc, const std::string& name)
      : name_(name),
        topic_(Check(dds_create_topic(participant.handle(), desc, name.c_str(), nullptr, nullptr),
                     "create topic " + name)) {}
  dds_entity_t handle() const { return topic_.handle(); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Entity topic_;
};

// Creates a publisher or subscriber carrying a partition, or none (handle = participant).
Entity MakePublisher(const Participant& participant, const std::string& partition);
Entity MakeSubscriber(const Participant& participant, const std::string& partition);

// What a reader knows of a sample besides its data, in our own terms, so that no caller of
// transport needs a Cyclone type.
struct SampleInfo {
  enum class Instance {
    kAlive,      // the instance has a live writer
    kDisposed,   // its writer disposed it (an agent that ended in order)
    kNoWriters,  // its writers are gone (an agent that died)
  };
  Instance instance = Instance::kAlive;
  bool valid_data = false;
  int64_t source_timestamp_ns = 0;  // the writer's clock when it wrote
  uint64_t publication_handle = 0;  // the writer, unique per writer in this participant
  uint64_t instance_handle = 0;
};
inline SampleInfo ToSampleInfo(const dds_sample_info_t& i) {
  SampleInfo out;
  out.instance = i.instance_state == DDS_IST_ALIVE ? SampleInfo::Instance::kAlive
                 : i.instance_state == DDS_IST_NOT_ALIVE_DISPOSED
                     ? SampleInfo::Instance::kDisposed
                     : SampleInfo::Instance::kNoWriters;
  out.valid_data = i.valid_data;
  out.source_timestamp_ns = i.source_timestamp;
  out.publication_handle = i.publication_handle;
  out.instance_handle = i.instance_handle;
  return out;
}

template <typename T>
class Writer {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const QosSpec& spec)
      : topic_name_(topic.name()), publisher_(MakePublisher(participant, spec.partition)) {
    Qos qos(spec);
    writer_ =
        Entity(Check(dds_create_writer(publisher_ ? publisher_.handle() : participant.handle(),
                                       topic.handle(), qos.get(), nullptr),
                     "create writer for " + topic_name_));
  }
  void Write(const T& sample) const {
    Check(dds_write(writer_.handle(), &sample), "write", topic_name_);
  }
  // A sample lent by Cyclone in shared memory, to fill and pass to Write (which hands it to the
  // readers on this host without a copy), or nullptr where Cyclone lends none: shared memory
  // off (ParticipantOptions::shared_memory) or a type not of fixed size.
  T* Loan() const {
    void* sample = nullptr;
    if (dds_loan_sample(writer_.handle(), &sample) != DDS_RETCODE_OK) return nullptr;
    return static_cast<T*>(sample);
  }
  // Number of readers currently matched.
  uint32_t MatchedReaders() const {
    dds_publication_matched_status_t st;
    Check(dds_get_publication_matched_status(writer_.handle(), &st), "matched status");
    return st.current_count;
  }
  // Waits up to `timeout` until every matched reliable reader has acknowledged what was written
  // (before a process ends, so that its last samples are not lost); false if it timed out.
  bool WaitForAcks(std::chrono::nanoseconds timeout) const {
    return dds_wait_for_acks(writer_.handle(), timeout.count()) == DDS_RETCODE_OK;
  }
  dds_entity_t handle() const { return writer_.handle(); }

 private:
  std::string topic_name_;
  Entity publisher_;
  Entity writer_;
};

template <typename T>
class Reader {
 public:
  Reader(const Participant& participant, const Topic<T>& topic, const QosSpec& spec)
      : topic_name_(topic.name()), subscriber_(MakeSubscriber(participant, spec.partition)) {
    Qos qos(spec);
    reader_ =
        Entity(Check(dds_create_reader(subscriber_ ? subscriber_.handle() : participant.handle(),
                                       topic.handle(), qos.get(), nullptr),
                     "create reader for " + topic_name_));
    waitset_ = Entity(Check(dds_create_waitset(participant.handle()), "create waitset"));
    condition_ = Entity(
        Check(dds_create_readcondition(reader_.handle(), DDS_ANY_STATE), "create read condition"));
    Check(dds_waitset_attach(waitset_.handle(), condition_.handle(), 0), "attach condition");
  }
  ~Reader() {
    // Detach before the condition and the reader go.
    if (waitset_ && condition_) dds_waitset_detach(waitset_.handle(), condition_.handle());
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes every available sample; calls f(const T* sample_or_null, const SampleInfo&) for each
  // (sample is null when the info carries no valid data, e.g. a writer went away).
  // Returns the number of infos handled.
  template <typename F>
  int TakeAll(F&& f) {
    constexpr int kBatch = 16;
    int total = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n =
          Check(dds_take(reader_.handle(), samples, infos, kBatch, kBatch), "take", topic_name_);
      for (int i = 0; i < n; ++i) {
        f(infos[i].valid_data ? static_cast<const T*>(samples[i]) : nullptr,
          ToSampleInfo(infos[i]));
      }
      if (n > 0) dds_return_loan(reader_.handle(), samples, n);
      total += n;
      if (n < kBatch) return total;
    }
  }

  // For an info without valid data: the key fields of the instance that was disposed or lost
  // its writers (an agent gone), or nothing.
  std::optional<T> GoneInstanceKey(const SampleInfo& info) const {
    if (info.valid_data || info.instance == SampleInfo::Instance::kAlive) return std::nullopt;
    T key{};
    if (dds_instance_get_key(reader_.handle(), info.instance_handle, &key) != DDS_RETCODE_OK) {
      return std::nullopt;
    }
    return key;
  }

  // Blocks until data (or an instance-state change) is available or the timeout passes.
  bool Wait(std::chrono::nanoseconds timeout) const {
    const dds_return_t rc = dds_waitset_wait(waitset_.handle(), nullptr, 0, timeout.count());
    Check(rc, "wait on", topic_name_);
    return rc > 0;
  }

  // Number of writers currently matched (under DDS Security: authenticated and permitted).
  uint32_t MatchedWriters() const {
    dds_subscription_matched_status_t st;
    Check(dds_get_subscription_matched_status(reader_.handle(), &st), "matched status");
    return st.current_count;
  }

  dds_entity_t handle() const { return reader_.handle(); }
  dds_entity_t read_condition() const { return condition_.handle(); }

 private:
  std::string topic_name_;
  Entity subscriber_;
  Entity reader_;
  Entity waitset_;
  Entity condition_;
};

// A waitset over several readers' read conditions, for a process that waits on many topics.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  ~WaitSet();
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;
  template <typename T>
  void Attach(const Reader<T>& reader) {
    AttachCondition(reader.read_condition());
  }
  // Returns true if something triggered before the timeout.
  bool Wait(std::chrono::nanoseconds timeout) const;

 private:
  void AttachCondition(dds_entity_t condition);
  Entity waitset_;
  std::vector<dds_entity_t> attached_;
};

// Copies a std::vector into a dds sequence that borrows its storage (valid while v lives).
template <typename Seq, typename V>
void Borrow(Seq* seq, V& v) {
  seq->_buffer = v.data();
  seq->_length = static_cast<uint32_t>(v.size());
  seq->_maximum = static_cast<uint32_t>(v.size());
  seq->_release = false;
}

}  // namespace bioforage::dds

#endif  // BIOFORAGE_DDS_H_
