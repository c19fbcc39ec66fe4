// The senses and motor primitives the built-in controllers share: perception of the robot's own
// frame (agent/perception.h) and the spiking foraging network (agent/network.h) that turns it into
// wheel speeds: approach a seen colour whose vision bias is above I_ina, otherwise search on the
// spot in steps of about 45 deg, avoid obstacles, drive off a target after retrieving it. The
// spiking brain sets the biases from its learned thresholds; the response-threshold controller
// from its engagement decision. The noise of the search rotations and of the neurons' input is
// set up here from the config, the same for both.
#ifndef BIOFORAGE_AGENT_FORAGER_H_
#define BIOFORAGE_AGENT_FORAGER_H_

#include <vector>

#include "agent/network.h"
#include "agent/perception.h"
#include "core/proto/config.pb.h"
#include "core/types.h"

namespace bioforage::agent {

class Forager {
 public:
  // The colours of the config's targets (one S&SM each, config order); throws
  // std::invalid_argument if the config has none.
  Forager(const config::Experiment& config, int robot_id, const ForagingParams& calibrated);

  // Perceives the frame (percept() afterwards).
  void Perceive(const SensorData& frame);
  // Runs the network for one control period on the last percept; returns the wheel speeds.
  WheelSpeeds Move();

  // Whether the last percept shows colour index c anywhere in the image.
  bool Sees(int c) const;
  // Whether the target sensor shows colour index c (the robot is retrieving it).
  bool OnTarget(int c) const { return percept_.target[static_cast<size_t>(c)] > 0; }

  const std::vector<int>& colours() const { return colours_; }
  int size() const { return static_cast<int>(colours_.size()); }
  ForagingNetwork& network() { return network_; }
  const ForagingNetwork& network() const { return network_; }
  const Percept& percept() const { return percept_; }

 private:
  std::vector<int> colours_;
  Perception perception_;
  ForagingNetwork network_;
  Percept percept_;
  NetworkInputs inputs_;
};

// The colours of the config's targets, in config order; throws std::invalid_argument if none.
std::vector<int> TargetColours(const config::Experiment& config);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_FORAGER_H_
