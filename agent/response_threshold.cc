#include "agent/response_threshold.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>

#include "core/config.h"
#include "core/proto/agent_state.pb.h"
#include "core/util/text_proto.h"

namespace bioforage::agent {
namespace {

constexpr const char* kStateHeader =
    "# bioforage agent state (response-threshold controller): bioforage.agent.AgentState, "
    "thresholds are theta_j\n";

}  // namespace

ResponseThresholdController::ResponseThresholdController(const config::Experiment& config,
                                                         int robot_id,
                                                         const ForagingParams& calibrated,
                                                         const config::ResponseThreshold& params)
    : p_(params),
      robot_id_(robot_id),
      dt_(config.physics().control_period_s()),
      vth_min_(config.brain().vth_min()),
      vth_max_(config.brain().vth_max()),
      decision_ticks_(std::max(1, static_cast<int>(std::lround(params.decision_period_s() / dt_)))),
      forager_(config, robot_id, calibrated),
      rng_(StreamSeed(config.seed() + config.brain().noise_seed_offset(), RandomStream::kEngage,
                      static_cast<uint64_t>(robot_id))) {
  const size_t n = forager_.colours().size();
  theta_.assign(n, params.theta_initial());
  stimulus_.assign(n, 0.0);
  done_.assign(n, false);
  retrieved_.assign(n, false);
  since_decision_ = decision_ticks_;  // the first sighting is decided at once
  ApplyBiases();
}

double ResponseThresholdController::EngageProbability(double s, double theta) {
  const double s2 = s * s, t2 = theta * theta;
  return s2 + t2 > 0 ? s2 / (s2 + t2) : 0.0;
}

double ResponseThresholdController::TelemetryThreshold(double theta) const {
  const double range = p_.theta_max() - p_.theta_min();
  const double f = range > 0 ? (p_.theta_max() - theta) / range : 1.0;
  return vth_min_ + (vth_max_ - vth_min_) * f;
}

void ResponseThresholdController::Done(int c) {
  const size_t i = static_cast<size_t>(c);
  done_[i] = true;
  stimulus_[i] = 0.0;
  if (engaged_ == c) engaged_ = -1;
}

void ResponseThresholdController::UpdateBeliefs() {
  const int n = forager_.size();
  for (int c = 0; c < n; ++c) {
    if (forager_.OnTarget(c) && !retrieved_[static_cast<size_t>(c)]) {
      retrieved_[static_cast<size_t>(c)] = true;
      Done(c);  // its own retrieval
    }
  }
  int seen = -1;
  for (int c = 0; c < n && seen < 0; ++c) {
    if (forager_.Sees(c)) seen = c;  // only the active target is drawn: one colour at most
  }
  if (seen >= 0 && seen != active_) {
    if (active_ >= 0) Done(active_);  // another colour is active now: the one seen before is done
    active_ = seen;
  }
  for (int c = 0; c < n; ++c) {
    if (!done_[static_cast<size_t>(c)]) stimulus_[static_cast<size_t>(c)] += p_.delta_per_s() * dt_;
  }
}

void ResponseThresholdController::Decide() {
  if (since_decision_ < decision_ticks_) ++since_decision_;
  if (engaged_ >= 0 || active_ < 0 || !forager_.Sees(active_)) return;
  if (since_decision_ < decision_ticks_) return;
  since_decision_ = 0;
  const size_t j = static_cast<size_t>(active_);
  if (rng_.Uniform01() < EngageProbability(stimulus_[j], theta_[j])) engaged_ = active_;
}

void ResponseThresholdController::Adapt() {
  if (!p_.reinforced()) return;
  const int performing = engaged_ >= 0 && forager_.Sees(engaged_) ? engaged_ : -1;
  for (size_t c = 0; c < theta_.size(); ++c) {
    const double change = static_cast<int>(c) == performing ? -p_.xi_per_s() : p_.phi_per_s();
    theta_[c] = std::clamp(theta_[c] + change * dt_, p_.theta_min(), p_.theta_max());
  }
}

void ResponseThresholdController::ApplyBiases() {
  if (applied_ == engaged_) return;
  applied_ = engaged_;
  std::vector<double> bias(theta_.size(), vth_min_);
  if (engaged_ >= 0) bias[static_cast<size_t>(engaged_)] = vth_max_;
  forager_.network().SetThresholds(bias);
}

WheelSpeeds ResponseThresholdController::Step(const SensorData& frame) {
  forager_.Perceive(frame);
  UpdateBeliefs();
  Decide();
  Adapt();
  ApplyBiases();
  return forager_.Move();
}

void ResponseThresholdController::OnReward(int cycle) {
  if (cycle == learned_cycle_) return;  // the same Rw delivered twice
  learned_cycle_ = cycle;
  std::fill(stimulus_.begin(), stimulus_.end(), 0.0);
  std::fill(done_.begin(), done_.end(), false);
  std::fill(retrieved_.begin(), retrieved_.end(), false);
  active_ = -1;
  engaged_ = -1;
  ApplyBiases();
}

Telemetry ResponseThresholdController::telemetry() const {
  Telemetry t;
  t.colours = forager_.colours();
  for (size_t c = 0; c < theta_.size(); ++c) {
    t.thresholds.push_back(static_cast<float>(TelemetryThreshold(theta_[c])));
    if (retrieved_[c]) t.retrieved.push_back(t.colours[c]);
  }
  return t;
}

std::string ResponseThresholdController::SaveState() const {
  AgentState state;
  state.set_robot_id(robot_id_);
  if (learned_cycle_ >= 0) state.set_cycle(learned_cycle_);
  for (size_t c = 0; c < theta_.size(); ++c) {
    ColourState* colour = state.add_colour();
    colour->set_colour(static_cast<config::Colour>(forager_.colours()[c]));
    colour->set_threshold(theta_[c]);
  }
  std::string text;
  google::protobuf::TextFormat::PrintToString(state, &text);
  return std::string(kStateHeader) + text;
}

void ResponseThresholdController::LoadState(const std::string& text, const std::string& name) {
  if (text.rfind(kStateHeader, 0) != 0) {
    throw ConfigError(name, 1, "not the state of a response-threshold controller");
  }
  AgentState state;
  ParseTextProto(text, name, &state);
  if (state.has_robot_id() && state.robot_id() != robot_id_) {
    throw ConfigError(name, 0,
                      "the state of robot " + std::to_string(state.robot_id()) +
                          " given to robot " + std::to_string(robot_id_));
  }
  const std::vector<int>& colours = forager_.colours();
  std::vector<double> theta(colours.size(), -1.0);
  for (const ColourState& colour : state.colour()) {
    const auto it = std::find(colours.begin(), colours.end(), colour.colour());
    const std::string label = config::Colour_Name(colour.colour());
    if (it == colours.end()) throw ConfigError(name, 0, "colour " + label + " is not a target");
    const double v = colour.threshold();
    if (!(v >= p_.theta_min() && v <= p_.theta_max())) {
      throw ConfigError(name, 0, "colour " + label + ": theta must be in [theta_min, theta_max]");
    }
    theta[static_cast<size_t>(it - colours.begin())] = v;
  }
  for (size_t c = 0; c < colours.size(); ++c) {
    if (theta[c] < 0) {
      throw ConfigError(
          name, 0,
          "no entry for colour " + config::Colour_Name(static_cast<config::Colour>(colours[c])));
    }
  }
  theta_ = theta;
  learned_cycle_ = state.has_cycle() ? state.cycle() : -1;
}

}  // namespace bioforage::agent
