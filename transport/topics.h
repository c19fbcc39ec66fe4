// Topic names and QoS of the contract in idl/bioforage.idl, shared by every process.
#ifndef BIOFORAGE_TOPICS_H_
#define BIOFORAGE_TOPICS_H_

#include <string>

#include "transport/dds.h"

namespace bioforage::topics {

inline constexpr char kSensorFrame[] = "bioforage_SensorFrame";
inline constexpr char kMotorCommand[] = "bioforage_MotorCommand";
inline constexpr char kTargetState[] = "bioforage_TargetState";
inline constexpr char kReward[] = "bioforage_Reward";
inline constexpr char kTargetContact[] = "bioforage_TargetContact";
inline constexpr char kWorldState[] = "bioforage_WorldState";
inline constexpr char kAgentTelemetry[] = "bioforage_AgentTelemetry";

// Sensor frames travel in one partition per robot, so an agent's reader only ever matches the
// world's writer for its own robot: agents never receive each other's frames.
inline std::string RobotPartition(int robot) { return "robot" + std::to_string(robot); }

// The lockstep topics are reliable and transient-local with depth 1: a late joiner (an agent
// started after the world, a restarted agent) gets the latest sample, so no sample is lost to
// discovery, and within a tick there is never more than one sample to keep.
inline dds::QosSpec LockstepQos() { return dds::QosSpec{true, true, 1, "", 0}; }
inline dds::QosSpec SensorFrameQos(int robot) {
  return dds::QosSpec{true, true, 1, RobotPartition(robot), 0};
}
// Every Rw must reach every agent; a few are kept for agents that lag a tick behind.
inline dds::QosSpec RewardQos() { return dds::QosSpec{true, true, 16, "", 0}; }
// Telemetry and contact events are kept whole for observers.
inline dds::QosSpec EventQos() { return dds::QosSpec{true, true, 64, "", 0}; }

}  // namespace bioforage::topics

#endif  // BIOFORAGE_TOPICS_H_
