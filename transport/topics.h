// Every topic of the contract in idl/bioforage.idl, declared once: its name, its sample type and
// descriptor, its QoS, its partition rule, and why. A node declares an endpoint by naming the
// topic's traits only:
//
//   topics::Topic<topics::SensorFrameTopic> frames(participant);
//   topics::Writer<topics::SensorFrameTopic> w(participant, frames, robot);  // partition of robot
//   topics::Reader<topics::RewardTopic> rewards(participant, reward_topic);
//   topics::Subscription<topics::RewardTopic> rewards(participant);  // its own topic + reader
//
// The QoS building blocks (LockstepQos, ...) and the k* names stay for tools and tests that
// declare a raw dds::Topic; they are the same values the traits use.
#ifndef BIOFORAGE_TOPICS_H_
#define BIOFORAGE_TOPICS_H_

#include <bioforage.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "transport/dds.h"

namespace bioforage::topics {

// Sensor frames and motor commands travel in one partition per robot, so an agent's reader only
// ever matches the world's writer for its own robot (agents never receive each other's frames),
// and under DDS Security the permissions of agent N grant exactly the partition "robot<N>" of
// both topics (`bioforage certs`): agent N can neither read robot M's frames nor move robot M.
inline std::string RobotPartition(int robot) { return "robot" + std::to_string(robot); }

// The lockstep topics are reliable and transient-local with depth 1: a late joiner (an agent
// started after the world, a restarted agent) gets the latest sample, so no sample is lost to
// discovery, and within a tick there is never more than one sample to keep.
inline dds::QosSpec LockstepQos() { return dds::QosSpec{true, true, 1, "", 0}; }
inline dds::QosSpec RobotLockstepQos(int robot) {
  dds::QosSpec q = LockstepQos();
  q.partition = RobotPartition(robot);
  return q;
}
inline dds::QosSpec SensorFrameQos(int robot) { return RobotLockstepQos(robot); }
// Every Rw must reach every agent; a few are kept for agents that lag a tick behind.
inline dds::QosSpec RewardQos() { return dds::QosSpec{true, true, 16, "", 0}; }
// Telemetry and contact events are kept whole for observers.
inline dds::QosSpec EventQos() { return dds::QosSpec{true, true, 64, "", 0}; }

// world -> agent N, one per robot per tick, in the partition RobotPartition(N).
struct SensorFrameTopic {
  using Sample = bioforage_msg_SensorFrame;
  static constexpr const char* kName = "bioforage_SensorFrame";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_msg_SensorFrame_desc; }
  static dds::QosSpec Qos(int robot) { return SensorFrameQos(robot); }
};

// agent N -> world: the answer to each frame, and a hello (tick -1) at start, in the partition
// RobotPartition(N). Lockstep QoS.
struct MotorCommandTopic {
  using Sample = bioforage_msg_MotorCommand;
  static constexpr const char* kName = "bioforage_MotorCommand";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_msg_MotorCommand_desc; }
  static dds::QosSpec Qos(int robot) { return RobotLockstepQos(robot); }
};

// supervisor -> world, once per world tick: the active target, and the tick's ack. Lockstep QoS.
struct TargetStateTopic {
  using Sample = bioforage_msg_TargetState;
  static constexpr const char* kName = "bioforage_TargetState";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_msg_TargetState_desc; }
  static dds::QosSpec Qos(int = 0) { return LockstepQos(); }
};

// world -> supervisor, observers: ground truth of each tick. Lockstep QoS.
struct WorldStateTopic {
  using Sample = bioforage_msg_WorldState;
  static constexpr const char* kName = "bioforage_WorldState";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_msg_WorldState_desc; }
  static dds::QosSpec Qos(int = 0) { return LockstepQos(); }
};

// supervisor -> agents, observers: the global Rw (RewardQos: none may be lost).
struct RewardTopic {
  using Sample = bioforage_msg_Reward;
  static constexpr const char* kName = "bioforage_Reward";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_msg_Reward_desc; }
  static dds::QosSpec Qos(int = 0) { return RewardQos(); }
};

// world -> observers: a robot entered the active target (EventQos).
struct TargetContactTopic {
  using Sample = bioforage_msg_TargetContact;
  static constexpr const char* kName = "bioforage_TargetContact";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_msg_TargetContact_desc; }
  static dds::QosSpec Qos(int = 0) { return EventQos(); }
};

// agent N -> supervisor, observers: what it learned after each Rw (EventQos).
struct AgentTelemetryTopic {
  using Sample = bioforage_msg_AgentTelemetry;
  static constexpr const char* kName = "bioforage_AgentTelemetry";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_msg_AgentTelemetry_desc; }
  static dds::QosSpec Qos(int = 0) { return EventQos(); }
};

// The names, for code that declares a raw dds::Topic.
inline constexpr const char* kSensorFrame = SensorFrameTopic::kName;
inline constexpr const char* kMotorCommand = MotorCommandTopic::kName;
inline constexpr const char* kTargetState = TargetStateTopic::kName;
inline constexpr const char* kReward = RewardTopic::kName;
inline constexpr const char* kTargetContact = TargetContactTopic::kName;
inline constexpr const char* kWorldState = WorldStateTopic::kName;
inline constexpr const char* kAgentTelemetry = AgentTelemetryTopic::kName;

// The topic of traits Tr on a participant.
template <typename Tr>
class Topic : public dds::Topic<typename Tr::Sample> {
 public:
  explicit Topic(const dds::Participant& participant)
      : dds::Topic<typename Tr::Sample>(participant, Tr::Descriptor(), Tr::kName) {}
};

// A writer of Tr's samples with Tr's QoS (`robot` picks the partition where Tr has one).
template <typename Tr>
class Writer : public dds::Writer<typename Tr::Sample> {
 public:
  Writer(const dds::Participant& participant, const Topic<Tr>& topic, int robot = 0)
      : dds::Writer<typename Tr::Sample>(participant, topic, Tr::Qos(robot)) {}
};

// A reader of Tr's samples with Tr's QoS.
template <typename Tr>
class Reader : public dds::Reader<typename Tr::Sample> {
 public:
  Reader(const dds::Participant& participant, const Topic<Tr>& topic, int robot = 0)
      : dds::Reader<typename Tr::Sample>(participant, topic, Tr::Qos(robot)) {}
};

// A topic and one writer of it, for a node that writes the topic from one place.
template <typename Tr>
struct TopicMember {
  explicit TopicMember(const dds::Participant& participant) : topic(participant) {}
  Topic<Tr> topic;
};
template <typename Tr>
class Publication : private TopicMember<Tr>, public Writer<Tr> {
 public:
  explicit Publication(const dds::Participant& participant, int robot = 0)
      : TopicMember<Tr>(participant), Writer<Tr>(participant, this->topic, robot) {}
};
// A topic and one reader of it.
template <typename Tr>
class Subscription : private TopicMember<Tr>, public Reader<Tr> {
 public:
  explicit Subscription(const dds::Participant& participant, int robot = 0)
      : TopicMember<Tr>(participant), Reader<Tr>(participant, this->topic, robot) {}
};

// One reader of Tr (a topic with one partition per robot) per robot, for the world reading every
// agent's commands: each sample comes with the robot whose partition it arrived in, so the world
// step can refuse a sample that claims another robot (an agent writing for a robot its DDS
// Security permissions do not grant it).
template <typename Tr>
class PerRobotSubscription {
 public:
  using Sample = typename Tr::Sample;
  PerRobotSubscription(const dds::Participant& participant, int robots) : topic_(participant) {
    for (int r = 0; r < robots; ++r) {
      readers_.push_back(std::make_unique<Reader<Tr>>(participant, topic_, r));
    }
  }
  void AttachTo(dds::WaitSet& waitset) const {
    for (const auto& r : readers_) waitset.Attach(*r);
  }
  // Calls f(int partition_robot, const Sample* sample_or_null, const dds::SampleInfo&,
  // const std::optional<Sample>& gone) for each sample of every partition, `gone` as
  // dds::Reader::GoneInstanceKey gives it.
  template <typename F>
  void TakeAll(F&& f) {
    for (int r = 0; r < static_cast<int>(readers_.size()); ++r) {
      Reader<Tr>& reader = *readers_[r];
      reader.TakeAll([&](const Sample* s, const dds::SampleInfo& info) {
        f(r, s, info, reader.GoneInstanceKey(info));
      });
    }
  }

 private:
  Topic<Tr> topic_;
  std::vector<std::unique_ptr<Reader<Tr>>> readers_;
};

}  // namespace bioforage::topics

#endif  // BIOFORAGE_TOPICS_H_
