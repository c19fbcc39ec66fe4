// The agent's pure logic: perception of its own sensor frame, the spiking controller (paper
// section 2.2, eqs. 1 and 2) and threshold adaptation with STM and LTM (eqs. 3 to 5). No DDS here:
// agent/main.cc adapts it.
#ifndef BIOFORAGE_AGENT_BRAIN_H_
#define BIOFORAGE_AGENT_BRAIN_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "agent/controller.h"
#include "core/proto/config.pb.h"
#include "core/types.h"

namespace bioforage::agent {

class ForagingNetwork;
struct ForagingParams;
class ThresholdAdaptation;
struct Percept;

// The paper's spiking controller, one implementation of Controller (agent/controller.h).
class Brain : public Controller {
 public:
  // The agent knows the target colours (from the config's targets), not their positions.
  // `calibrated`: the network's parameters for this config (agent/calibration.h), computed once
  // by the caller; without it they are CalibratedParamsOf(config).
  Brain(const config::Experiment& config, int robot_id, const ForagingParams& calibrated);
  Brain(const config::Experiment& config, int robot_id);
  ~Brain() override;
  Brain(const Brain&) = delete;
  Brain& operator=(const Brain&) = delete;

  // One control period: perceive the frame, run the network, return the wheel speeds.
  WheelSpeeds Step(const SensorData& frame) override;

  // The global reward Rw number `cycle`: adapt the thresholds from the STM (and the LTM when
  // alpha < 1), then empty the STM.
  void OnReward(int cycle) override;

  Telemetry telemetry() const override;
  std::vector<float> thresholds() const;

  // Learned state as a bioforage.agent.AgentState message (core/proto/agent_state.proto) in
  // Protobuf text format: the robot id, the last Rw cycle learned from, per colour the
  // threshold and the LTM window. LoadState validates it against this robot and config and
  // throws ConfigError(name, line, what is wrong) (processes exit 2 on it), leaving the state
  // as it was; `name` is the file the text came from. Files of the old line format
  // ("bioforage-agent-state 1") are refused with that reason.
  std::string SaveState() const override;
  void LoadState(const std::string& text, const std::string& name) override;
  void LoadState(const std::string& text) { LoadState(text, "agent state"); }

  // The parts, for tests and benchmarks.
  const ForagingNetwork& network() const;
  const ThresholdAdaptation& adaptation() const;
  const Percept& percept() const;  // of the last Step

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_BRAIN_H_
