// Plain (DDS-free) forms of the samples of idl/bioforage.idl, for the step classes of world/,
// agent/ and supervisor/. transport/convert.h converts between these and the DDS samples; the
// IDL's comments give each field's meaning and unit.
#ifndef BIOFORAGE_CORE_MESSAGES_H_
#define BIOFORAGE_CORE_MESSAGES_H_

#include <cstdint>
#include <vector>

#include "core/types.h"

namespace bioforage {

// bioforage_MotorCommand: an agent's answer to the frame of `tick` (-1: its hello).
struct MotorCommandMsg {
  int robot = 0;
  int64_t tick = -1;
  WheelSpeeds speeds;
};

// bioforage_SensorFrame: the frame itself, plus what the world tells the agent with it.
struct SensorFrameMsg {
  int robot = 0;
  int cycle = 0;          // Rw completed before the frame's tick
  bool finished = false;  // the run is over
  SensorData data;
};

// bioforage_TargetState: the supervisor's acknowledgement of a world tick.
struct TargetStateMsg {
  int64_t tick = -1;  // -1: the supervisor is up, the run not started
  int cycle = 0;
  int active_target = -1;
  int active_colour = 0;
  int sequence_pos = 0;
  bool finished = false;
};

// bioforage_Reward: the global reward Rw.
struct RewardMsg {
  int cycle = 0;
  int64_t tick = 0;
  double sim_time = 0.0;   // s
  double rw_time_s = 0.0;  // s since the previous Rw or the start
};

// bioforage_TargetContact: a robot's centre entered the active target.
struct TargetContactMsg {
  int64_t tick = 0;
  int robot = 0;
  int target = -1;
  int colour = 0;
  int cycle = 0;
};

// bioforage_WorldState: ground truth of one tick.
struct RobotStateMsg {
  int robot = 0;
  Pose2 pose;
  double travelled_m = 0.0;
  bool alive = false;
};
struct WorldStateMsg {
  int64_t tick = 0;
  double sim_time = 0.0;
  int active_target = -1;
  std::vector<RobotStateMsg> robots;
  std::vector<int> on_target;  // nearest first
};

// bioforage_AgentTelemetry: what an agent learned at Rw `cycle`.
struct TelemetryMsg {
  int robot = 0;
  int cycle = 0;
  int64_t tick = 0;
  std::vector<int> colours;
  std::vector<float> thresholds;  // after learning
  std::vector<uint32_t> spikes;   // of the cycle, before learning
  std::vector<int> retrieved;     // the cycle's STM, before learning
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_MESSAGES_H_
