// The world's pure logic: Bullet dynamics of the arena and the differential-drive robots, the
// target discs, and each robot's sensor frame. No DDS here: world/main.cc adapts it.
#ifndef BIOFORAGE_WORLD_WORLD_SIM_H_
#define BIOFORAGE_WORLD_WORLD_SIM_H_

#include <memory>
#include <vector>

#include "bioforage/proto/config.pb.h"
#include "bioforage/types.h"

namespace bioforage::world {

class WorldSim {
 public:
  // Builds the arena walls, the targets and the robots. Start poses come from config.start, or
  // are drawn from config.seed (no overlaps, not on a target). Throws std::runtime_error if the
  // robots cannot be placed.
  explicit WorldSim(const config::Experiment& config);
  ~WorldSim();
  WorldSim(const WorldSim&) = delete;
  WorldSim& operator=(const WorldSim&) = delete;

  int num_robots() const;
  int64_t tick() const;    // control periods stepped so far
  double sim_time() const;  // s

  // Which target (index into config.target) is active; -1 none. Only it is seen and sensed.
  void SetActiveTarget(int target_index);
  int active_target() const;

  // The wheel speeds to hold during the next Step. Non-finite values become 0 and values beyond
  // the robot's top speed are clamped; returns false if the command had to be changed.
  bool SetCommand(int robot, WheelSpeeds command);
  // A disabled robot (its agent is gone) ignores commands and stops.
  void SetEnabled(int robot, bool enabled);
  bool enabled(int robot) const;

  // Advances one control period (config.physics.substeps Bullet steps).
  void Step();

  Pose2 pose(int robot) const;
  double travelled(int robot) const;  // m travelled by the robot's centre since the start

  // Robots whose centre lies inside the active target, nearest to its centre first.
  std::vector<int> RobotsOnActiveTarget() const;

  // The robot's sensor frame now: camera image, distance rays, contacts, target sensor.
  SensorData Sense(int robot) const;
  void Sense(int robot, SensorData* out) const;  // reuses out's buffers

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bioforage::world

#endif  // BIOFORAGE_WORLD_WORLD_SIM_H_
