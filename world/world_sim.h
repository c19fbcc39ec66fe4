// The world's pure logic: Bullet dynamics of the arena and the differential-drive robots, the
// target discs, and each robot's sensor frame. No DDS here: world/main.cc adapts it.
// docs/world.md describes the model (bodies, drive, sensors, start placement, determinism).
#ifndef BIOFORAGE_WORLD_WORLD_SIM_H_
#define BIOFORAGE_WORLD_WORLD_SIM_H_

#include <array>
#include <memory>
#include <vector>

#include "core/proto/config.pb.h"
#include "core/proto/record.pb.h"
#include "core/start_poses.h"
#include "core/types.h"

namespace bioforage::world {

// Robot indices passed to WorldSim are 0 .. num_robots() - 1; an index out of range is ignored
// (setters do nothing and return false, getters return zero values). No method throws except
// the constructor.
class WorldSim {
 public:
  // Builds the arena walls, the targets and the robots. Start poses come from config.start, or
  // are drawn from config.seed (no overlaps, not on a target). Throws std::runtime_error if the
  // robots cannot be placed. The config is expected to be validated (bioforage::LoadExperiment).
  explicit WorldSim(const config::Experiment& config);
  ~WorldSim();
  WorldSim(const WorldSim&) = delete;
  WorldSim& operator=(const WorldSim&) = delete;

  const config::Experiment& config() const;
  int num_robots() const;
  int64_t tick() const;     // control periods stepped so far
  double sim_time() const;  // s, tick() * control_period_s

  // Which target (index into config.target) is active; -1 none. Only it is seen and sensed.
  // An index out of range means none. Under config.retrieval.rule RETRIEVAL_ENTER, robots whose
  // centre is on the disc when it becomes active cannot retrieve it until they have left it.
  void SetActiveTarget(int target_index);
  int active_target() const;

  // The wheel speeds to hold during the next Step. Non-finite values become 0 and values beyond
  // the robot's top speed are clamped; returns false if the command had to be changed.
  bool SetCommand(int robot, WheelSpeeds command);
  // A disabled robot (its agent is gone) ignores commands and stops (its wheels slow down at
  // the acceleration limit); it stays in the arena as an obstacle. Enabling it again starts it
  // from a zero command.
  void SetEnabled(int robot, bool enabled);
  bool enabled(int robot) const;
  // A robot taken out of the arena (present = false) collides with nothing, is seen by no
  // camera or ray, and retrieves nothing; put back, it reappears at its last pose.
  void SetPresent(int robot, bool present);
  bool present(int robot) const;
  // The wheel speeds driving the robot now (the command after the acceleration limit), before
  // the wheel slip.
  WheelSpeeds wheel_speeds(int robot) const;
  // The slip factors {left, right} of the last Step: each wheel moved the robot at this times
  // its speed (1 and 1 when robot.wheel_speed_noise is 0; docs/world.md, "Noise").
  std::array<double, 2> wheel_slip(int robot) const;

  // Puts a robot at `pose` with its wheels turning at `wheels` and `travelled_m` travelled (a
  // world restarted from its checkpoint, world/checkpoint.h); its command becomes zero.
  void Place(int robot, Pose2 pose, WheelSpeeds wheels, double travelled_m);
  // Sets the control periods stepped so far (a restarted world goes on from the run's tick).
  void SetTick(int64_t tick);

  // Advances one control period (config.physics.substeps Bullet steps).
  void Step();

  Pose2 pose(int robot) const;
  const std::vector<Pose2>& poses() const;  // every robot's pose, by id
  double travelled(int robot) const;        // m travelled by the robot's centre since the start

  // Robots whose centre lies inside the active target and that may retrieve it (enabled, and
  // under RETRIEVAL_ENTER entered since it became active or since they last retrieved it),
  // nearest to its centre first, ties by lower id. The first one retrieves it; under
  // RETRIEVAL_ENTER the next Step makes it leave the disc before it can retrieve it again.
  std::vector<int> RobotsOnActiveTarget() const;

  // The robot's sensor frame now: camera image, distance rays, contacts, target sensor (the
  // active colour for the first of RobotsOnActiveTarget() alone, the retriever; else 0).
  SensorData Sense(int robot) const;
  void Sense(int robot, SensorData* out) const;  // reuses out's buffers

  // C_L, C_C, C_R of the last Step (as in Sense).
  std::array<bool, 3> contacts(int robot) const;

  // Parts of Sense, for benchmarks and debugging: the camera image only (width, height, rgb),
  // and the distance rays only (range_m).
  void RenderCamera(int robot, SensorData* out) const;
  void MeasureRanges(int robot, SensorData* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The start poses WorldSim uses for a config: core/start_poses.h (the config's validation draws
// the same).
using bioforage::StartPoses;

// The world's ground truth now as a record entry (every robot alive), `cycle` Rw completed: for
// tools that record a run without the supervisor (the synthetic runs of bench_world and tests).
record::RecordEntry PosesEntry(const WorldSim& sim, int cycle);

}  // namespace bioforage::world

#endif  // BIOFORAGE_WORLD_WORLD_SIM_H_
