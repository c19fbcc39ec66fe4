// A robot's controller, pure: the robot's own sensor frame and the global reward Rw in, wheel
// speeds, the thresholds for telemetry and the state to save out. The paper's spiking brain
// (agent/brain.h) is one; the response-threshold model (agent/response_threshold.h) another; a
// user's own is a third (docs/controllers.md, examples/). AgentStep (agent/agent_step.h) drives
// one with the lockstep's rules, and both executors drive AgentStep: the agent process
// (agent/node.h over DDS) and the one-process executor.
//
// A controller sees nothing but what these calls hand it: no other robot's frames, no shared
// state, no positions. It must be deterministic for a given config and seed (draw any randomness
// from a seeded stream of its own), so that lockstep runs repeat bit for bit.
#ifndef BIOFORAGE_AGENT_CONTROLLER_H_
#define BIOFORAGE_AGENT_CONTROLLER_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/proto/config.pb.h"
#include "core/types.h"

namespace bioforage::agent {

struct ForagingParams;

// What telemetry() reports: the thresholds now, and the cycle in progress since the last
// OnReward (or the start). `thresholds` are on the scale of the paper's g_a V_th (attracted by a
// colour at >= brain.i_ina, within [vth_min, vth_max]), so S(w), D(k) and the summaries read
// every controller alike; a controller with no such threshold maps its own onto it (say how in
// docs/controllers.md). For the spiking brain `spikes` holds, per colour (config order), the
// spikes of its three vision neurons V_L + V_C + V_R, then those of O_L and of O_R (empty for a
// controller without neurons); `retrieved` is the colours retrieved since the last reward (the
// STM). Read it just before OnReward for the cycle's STM and spikes, just after for the new
// thresholds.
struct Telemetry {
  std::vector<int> colours;       // config::Colour of each target colour, in the config's order
  std::vector<float> thresholds;  // per colour, on the g_a V_th scale (see above)
  std::vector<uint32_t> spikes;   // spike counts since the last reward (see above)
  std::vector<int> retrieved;     // colours retrieved since the last reward
};

class Controller {
 public:
  virtual ~Controller() = default;

  // One control period (physics.control_period_s): the robot's own frame in, wheel speeds out.
  virtual WheelSpeeds Step(const SensorData& frame) = 0;
  // The global reward Rw number `cycle` (1, 2, ...; the same number twice is ignored).
  virtual void OnReward(int cycle) = 0;

  virtual Telemetry telemetry() const = 0;
  std::vector<float> thresholds() const { return telemetry().thresholds; }

  // The learned state as text, and one to resume from: LoadState throws ConfigError(name, line,
  // what is wrong) for a bad one (processes exit 2 on it), leaving the state as it was.
  virtual std::string SaveState() const = 0;
  virtual void LoadState(const std::string& text, const std::string& name) = 0;
};

// Makes robot `robot_id`'s controller. `calibrated`: the spiking network's parameters
// (agent/calibration.h), computed once by the caller (the built-in controllers all move through
// that network).
using ControllerFactory = std::function<std::unique_ptr<Controller>(
    const config::Experiment& config, int robot_id, const ForagingParams& calibrated)>;

// The built-in controllers, by ControllerOf(config, robot_id).kind(): the spiking brain or the
// response-threshold model. Throws ConfigError for CONTROLLER_PROGRAM: another program drives
// that robot (the launcher starts it), no factory of this library.
std::unique_ptr<Controller> MakeBuiltInController(const config::Experiment& config, int robot_id,
                                                  const ForagingParams& calibrated);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_CONTROLLER_H_
