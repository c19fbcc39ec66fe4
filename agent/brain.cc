#include "agent/brain.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "agent/adaptation.h"
#include "agent/calibration.h"
#include "agent/forager.h"
#include "agent/network.h"
#include "agent/perception.h"
#include "core/colours.h"
#include "core/config.h"
#include "core/proto/agent_state.pb.h"
#include "core/util/text_proto.h"

namespace bioforage::agent {
namespace {

constexpr const char* kStateHeader =
    "# bioforage agent state: bioforage.agent.AgentState (core/proto/agent_state.proto)\n";
constexpr const char* kOldStateHeader = "bioforage-agent-state 1";

// An agent state parsed from text, with the location of each field for errors.
class StateText {
 public:
  StateText(const std::string& text, std::string name) : name_(std::move(name)) {
    if (text.find("(response-threshold controller)") != std::string::npos) {
      throw ConfigError(name_, 1,
                        "the state of a response-threshold controller, not of the spiking brain");
    }
    if (text.rfind(kOldStateHeader, 0) == 0) {
      throw ConfigError(name_, 1,
                        "an agent state in the old line format, no longer read; delete the file "
                        "to start the robot naive");
    }
    ParseTextProto(text, name_, &state_, &tree_);
  }

  const AgentState& state() const { return state_; }

  // Throws ConfigError at the line of top-level field `field` (entry `index` of a repeated
  // one, -1 for a singular one); "" for no line.
  [[noreturn]] void Fail(const std::string& field, int index, const std::string& message) const {
    int line = 0;
    if (const auto* f = AgentState::descriptor()->FindFieldByName(field)) {
      line = tree_.GetLocation(f, f->is_repeated() ? index : -1).line + 1;
    }
    throw ConfigError(name_, line, message);
  }

 private:
  std::string name_;
  AgentState state_;
  google::protobuf::TextFormat::ParseInfoTree tree_;
};

}  // namespace

struct Brain::Impl {
  Impl(const config::Experiment& config, int robot_id, const ForagingParams& params)
      : robot_id(robot_id),
        control_period_s(config.physics().control_period_s()),
        forager(config, robot_id, params),
        colours(forager.colours()),
        adaptation(static_cast<int>(colours.size()), AdaptationParams::FromConfig(config.brain())),
        network(forager.network()) {
    ApplyThresholds();
    const size_t n = colours.size();
    cycle_spikes.assign(n + 2, 0);
  }

  void ApplyThresholds() { network.SetThresholds(adaptation.thresholds()); }

  int robot_id;
  double control_period_s;  // simulated time per Step
  Forager forager;          // perception and the network
  const std::vector<int>& colours;
  ThresholdAdaptation adaptation;
  ForagingNetwork& network;
  std::vector<uint32_t> cycle_spikes;  // since the last reward: per colour V spikes, O_L, O_R
  int last_cycle = 0;
  bool has_last_cycle = false;
  int learned_cycle = -1;  // the last Rw learned from, saved in the state; -1: none
};

Brain::Brain(const config::Experiment& config, int robot_id)
    : Brain(config, robot_id, CalibratedParamsOf(config)) {}

Brain::Brain(const config::Experiment& config, int robot_id, const ForagingParams& calibrated)
    : impl_(std::make_unique<Impl>(config, robot_id, calibrated)) {}

Brain::~Brain() = default;

WheelSpeeds Brain::Step(const SensorData& frame) {
  Impl& m = *impl_;
  // Hunger (off unless brain.hunger_after_s > 0): lost colours drift back towards I_ina.
  if (m.adaptation.Tick(m.control_period_s)) m.ApplyThresholds();
  m.forager.Perceive(frame);
  const WheelSpeeds w = m.forager.Move();
  const int n = static_cast<int>(m.colours.size());
  for (int c = 0; c < n; ++c) {
    // The STM learns from the S&SM's target neuron T: a spike means "this robot is on it".
    if (m.network.target_spiked(c)) m.adaptation.Retrieved(c);
    for (int x = 0; x < 3; ++x) m.cycle_spikes[c] += m.network.last_tick_spikes(m.network.v(c, x));
  }
  m.cycle_spikes[n] += m.network.last_tick_spikes(m.network.o(0));
  m.cycle_spikes[n + 1] += m.network.last_tick_spikes(m.network.o(1));
  return w;
}

void Brain::OnReward(int cycle) {
  Impl& m = *impl_;
  if (m.has_last_cycle && cycle == m.last_cycle) return;  // the same Rw delivered twice
  m.has_last_cycle = true;
  m.last_cycle = cycle;
  m.learned_cycle = cycle;
  m.adaptation.OnReward();
  m.ApplyThresholds();
  std::fill(m.cycle_spikes.begin(), m.cycle_spikes.end(), 0u);
}

Telemetry Brain::telemetry() const {
  const Impl& m = *impl_;
  Telemetry t;
  t.colours = m.colours;
  t.thresholds = thresholds();
  t.spikes = m.cycle_spikes;
  for (size_t c = 0; c < m.colours.size(); ++c) {
    if (m.adaptation.stm()[c]) t.retrieved.push_back(m.colours[c]);
  }
  return t;
}

const ForagingNetwork& Brain::network() const { return impl_->network; }
const ThresholdAdaptation& Brain::adaptation() const { return impl_->adaptation; }
const Percept& Brain::percept() const { return impl_->forager.percept(); }

std::vector<float> Brain::thresholds() const {
  std::vector<float> out;
  for (double v : impl_->adaptation.thresholds()) out.push_back(static_cast<float>(v));
  return out;
}

std::string Brain::SaveState() const {
  const Impl& m = *impl_;
  AgentState state;
  state.set_robot_id(m.robot_id);
  if (m.learned_cycle >= 0) state.set_cycle(m.learned_cycle);
  for (size_t c = 0; c < m.colours.size(); ++c) {
    ColourState* colour = state.add_colour();
    colour->set_colour(static_cast<config::Colour>(m.colours[c]));
    colour->set_threshold(m.adaptation.threshold(static_cast<int>(c)));
    for (int sign : m.adaptation.ltm(static_cast<int>(c))) colour->add_ltm(sign);
  }
  google::protobuf::TextFormat::Printer printer;
  printer.SetUseShortRepeatedPrimitives(true);  // ltm: [1, -1, ...]
  std::string text;
  printer.PrintToString(state, &text);
  return std::string(kStateHeader) + text;
}

void Brain::LoadState(const std::string& text, const std::string& name) {
  Impl& m = *impl_;
  const StateText lines(text, name);
  const AgentState& state = lines.state();
  if (state.has_robot_id() && state.robot_id() != m.robot_id) {
    lines.Fail("robot_id", -1,
               "the state of robot " + std::to_string(state.robot_id()) + " given to robot " +
                   std::to_string(m.robot_id));
  }
  if (state.has_cycle() && state.cycle() < 0) lines.Fail("cycle", -1, "cycle must be >= 0");
  std::vector<double> vth(m.colours.size(), 0.0);
  std::vector<std::deque<int>> ltm(m.colours.size());
  std::vector<bool> seen(m.colours.size(), false);
  const AdaptationParams& p = m.adaptation.params();
  for (int i = 0; i < state.colour_size(); ++i) {
    const ColourState& colour = state.colour(i);
    if (!colour.has_colour()) lines.Fail("colour", i, "a colour entry without its colour");
    const auto it = std::find(m.colours.begin(), m.colours.end(), colour.colour());
    const std::string label = config::Colour_Name(colour.colour());
    if (it == m.colours.end()) {
      lines.Fail("colour", i, "colour " + label + " is not a target of this config");
    }
    const size_t c = static_cast<size_t>(it - m.colours.begin());
    if (seen[c]) lines.Fail("colour", i, "colour " + label + " given twice");
    seen[c] = true;
    const double v = colour.threshold();
    if (!colour.has_threshold() || !std::isfinite(v) || v < p.vth_min || v > p.vth_max) {
      lines.Fail("colour", i,
                 "colour " + label + ": threshold must be a number in [" +
                     std::to_string(p.vth_min) + ", " + std::to_string(p.vth_max) + "]");
    }
    vth[c] = v;
    for (int sign : colour.ltm()) {
      if (sign < -1 || sign > 1) {
        lines.Fail("colour", i, "colour " + label + ": ltm entries must be -1, 0 or 1");
      }
      ltm[c].push_back(sign);
    }
  }
  for (size_t c = 0; c < m.colours.size(); ++c) {
    if (!seen[c]) {
      lines.Fail("", -1,
                 "no entry for colour " +
                     config::Colour_Name(static_cast<config::Colour>(m.colours[c])) +
                     " of this config");
    }
  }
  try {
    m.adaptation.SetState(vth, ltm);
  } catch (const std::invalid_argument& e) {
    lines.Fail("", -1, e.what());
  }
  m.learned_cycle = state.has_cycle() ? state.cycle() : -1;
  m.ApplyThresholds();
}

}  // namespace bioforage::agent
