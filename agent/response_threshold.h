// The response-threshold model of division of labour (Bonabeau, Theraulaz and Deneubourg 1996;
// Theraulaz, Bonabeau and Deneubourg 1998) as a robot controller beside the paper's spiking one,
// with the same senses and motor primitives (agent/forager.h): it approaches the active target
// when it sees it and has engaged in it, otherwise it searches on the spot. Every quantity comes
// from the robot's own frames and the global Rw (docs/model.md, "The response-threshold
// controller", has each equation and reading):
//
//   stimulus   s_j += delta dt for every colour j not known done since the last Rw; s_j = 0 once
//              the robot knows j done (it retrieved j itself, or it saw j active and then another
//              colour, only one target being active at a time); every s_j = 0 at each Rw
//   engagement once per decision period while it sees colour j and is engaged in none, with
//              probability P = s_j^2 / (s_j^2 + theta_j^2) (a seeded stream of its own); it stays
//              engaged until j is known done or the next Rw
//   thresholds reinforced: theta_j -= xi dt while performing j (engaged in j and seeing it),
//              theta_j += phi dt otherwise, clamped to [theta_min, theta_max]; fixed: constant
//   motor      the engaged colour's vision bias at brain.vth_max (attractive), every other at
//              brain.vth_min (ignored): the spiking network approaches, searches and avoids
//   telemetry  theta_j mapped linearly and reversed onto [vth_min, vth_max]: theta_min reads
//              vth_max, theta_max reads vth_min, so a low threshold (an eager robot) reads as an
//              attractive g_a V_th and S(w), D(k) and the summaries apply unchanged
#ifndef BIOFORAGE_AGENT_RESPONSE_THRESHOLD_H_
#define BIOFORAGE_AGENT_RESPONSE_THRESHOLD_H_

#include <string>
#include <vector>

#include "agent/controller.h"
#include "agent/forager.h"
#include "core/proto/config.pb.h"
#include "core/util/random.h"

namespace bioforage::agent {

class ResponseThresholdController : public Controller {
 public:
  // `params`: the robot's controller's response_threshold (ControllerOf).
  ResponseThresholdController(const config::Experiment& config, int robot_id,
                              const ForagingParams& calibrated,
                              const config::ResponseThreshold& params);

  WheelSpeeds Step(const SensorData& frame) override;
  void OnReward(int cycle) override;
  Telemetry telemetry() const override;
  // An AgentState (core/proto/agent_state.proto) whose thresholds are the theta_j.
  std::string SaveState() const override;
  void LoadState(const std::string& text, const std::string& name) override;

  // The model's own state, for tests.
  double theta(int c) const { return theta_[static_cast<size_t>(c)]; }
  double stimulus(int c) const { return stimulus_[static_cast<size_t>(c)]; }
  int engaged() const { return engaged_; }  // colour index, -1: none
  // P(engage j) = s^2 / (s^2 + theta^2); 0 when both are 0.
  static double EngageProbability(double s, double theta);
  // theta on the g_a V_th scale (see the header comment).
  double TelemetryThreshold(double theta) const;
  const Forager& forager() const { return forager_; }

 private:
  void Done(int c);  // the robot knows colour c done this cycle
  void UpdateBeliefs();
  void Decide();
  void Adapt();
  void ApplyBiases();

  config::ResponseThreshold p_;
  int robot_id_;
  double dt_;  // simulated time per Step, s
  double vth_min_, vth_max_;
  int decision_ticks_;  // control periods per decision
  Forager forager_;
  PortableRandom rng_;
  std::vector<double> theta_;
  std::vector<double> stimulus_;
  std::vector<bool> done_;  // known done since the last Rw
  std::vector<bool> retrieved_;
  int active_ = -1;   // the colour last seen (the active target as far as the robot knows)
  int engaged_ = -1;  // the colour it is engaged in, -1: none
  int applied_ = -2;  // the engagement the biases were last set for
  int since_decision_ = 0;
  int learned_cycle_ = -1;
};

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_RESPONSE_THRESHOLD_H_
