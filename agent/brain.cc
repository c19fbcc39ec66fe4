#include "agent/brain.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "agent/adaptation.h"
#include "agent/network.h"
#include "agent/perception.h"
#include "core/colours.h"

namespace bioforage::agent {
namespace {

constexpr const char* kStateHeader = "bioforage-agent-state 1";

std::vector<int> ColoursOf(const config::Experiment& config) {
  std::vector<int> colours;
  for (const config::Target& t : config.target()) colours.push_back(t.colour());
  if (colours.empty()) throw std::invalid_argument("the config has no target colour");
  return colours;
}

ForagingParams NetworkParamsOf(const config::Experiment& config) {
  const config::Brain& b = config.brain();
  ForagingParams p;
  p.dt_ms = b.neuron_dt_ms();
  if (!(p.dt_ms > 0)) throw std::invalid_argument("brain.neuron_dt_ms must be > 0");
  const double period_ms = config.physics().control_period_s() * 1000.0;
  p.steps_per_tick = static_cast<int>(std::lround(period_ms / p.dt_ms));
  if (p.steps_per_tick < 1) {
    throw std::invalid_argument("physics.control_period_s is shorter than brain.neuron_dt_ms");
  }
  p.i_ina = b.i_ina();
  p.vth_reference = b.vth_initial();
  // Calibration is deterministic and takes a fraction of a second; brains of one process with
  // the same settings share it.
  using Key = std::tuple<double, int, double, double, double, double, double, double>;
  const Key key{p.dt_ms,
                p.steps_per_tick,
                p.i_ina,
                p.vth_reference,
                b.forward_speed_mps(),
                b.turn_speed_mps(),
                b.search_turn_deg(),
                config.robot().wheel_base_m()};
  static std::mutex mutex;
  static std::map<Key, ForagingParams> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache
             .emplace(key, ForagingNetwork::Calibrate(p, b.forward_speed_mps(), b.turn_speed_mps(),
                                                      b.search_turn_deg(),
                                                      config.robot().wheel_base_m()))
             .first;
  }
  return it->second;
}

}  // namespace

struct Brain::Impl {
  Impl(const config::Experiment& config, int robot_id)
      : colours(ColoursOf(config)),
        perception(colours, PerceptionParams::FromConfig(config)),
        adaptation(static_cast<int>(colours.size()), AdaptationParams::FromConfig(config.brain())),
        network(Letters(colours), NetworkParamsOf(config)) {
    const config::Brain& b = config.brain();
    if (b.input_noise() > 0) {
      network.net().set_noise(
          b.input_noise(), config.seed() + static_cast<uint64_t>(robot_id) + b.noise_seed_offset());
    }
    ApplyThresholds();
    const size_t n = colours.size();
    cycle_spikes.assign(n + 2, 0);
  }

  static std::vector<char> Letters(const std::vector<int>& colours) {
    std::vector<char> letters;
    for (int c : colours) letters.push_back(Letter(c));
    return letters;
  }

  void ApplyThresholds() { network.SetThresholds(adaptation.thresholds()); }

  std::vector<int> colours;
  Perception perception;
  ThresholdAdaptation adaptation;
  ForagingNetwork network;
  Percept percept;
  NetworkInputs inputs;
  std::vector<uint32_t> cycle_spikes;  // since the last reward: per colour V spikes, O_L, O_R
  int last_cycle = 0;
  bool has_last_cycle = false;
};

Brain::Brain(const config::Experiment& config, int robot_id)
    : impl_(std::make_unique<Impl>(config, robot_id)) {}

Brain::~Brain() = default;

WheelSpeeds Brain::Step(const SensorData& frame) {
  Impl& m = *impl_;
  m.perception.Process(frame, &m.percept);
  m.inputs.vision = m.percept.vision;
  m.inputs.target = m.percept.target;
  m.inputs.proximity = m.percept.proximity;
  m.inputs.contact = m.percept.contact;
  const std::array<double, 2> w = m.network.Step(m.inputs);
  const int n = static_cast<int>(m.colours.size());
  for (int c = 0; c < n; ++c) {
    // The STM learns from the S&SM's target neuron T: a spike means "this robot is on it".
    if (m.network.target_spiked(c)) m.adaptation.Retrieved(c);
    for (int x = 0; x < 3; ++x) m.cycle_spikes[c] += m.network.last_tick_spikes(m.network.v(c, x));
  }
  m.cycle_spikes[n] += m.network.last_tick_spikes(m.network.o(0));
  m.cycle_spikes[n + 1] += m.network.last_tick_spikes(m.network.o(1));
  return {w[0], w[1]};
}

void Brain::OnReward(int cycle) {
  Impl& m = *impl_;
  if (m.has_last_cycle && cycle == m.last_cycle) return;  // the same Rw delivered twice
  m.has_last_cycle = true;
  m.last_cycle = cycle;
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
const Percept& Brain::percept() const { return impl_->percept; }

std::vector<float> Brain::thresholds() const {
  std::vector<float> out;
  for (double v : impl_->adaptation.thresholds()) out.push_back(static_cast<float>(v));
  return out;
}

std::string Brain::SaveState() const {
  const Impl& m = *impl_;
  std::ostringstream os;
  os << kStateHeader << "\n";
  char buf[64];
  for (size_t c = 0; c < m.colours.size(); ++c) {
    // The shortest of %.15g .. %.17g that reads back to the same double.
    const double v = m.adaptation.threshold(static_cast<int>(c));
    for (int digits = 15; digits <= 17; ++digits) {
      std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    os << Letter(m.colours[c]) << " " << buf << " ";
    const std::deque<int>& w = m.adaptation.ltm(static_cast<int>(c));
    if (w.empty()) os << ".";
    for (int s : w) os << (s > 0 ? '+' : (s < 0 ? '-' : '0'));
    os << "\n";
  }
  return os.str();
}

void Brain::LoadState(const std::string& text) {
  Impl& m = *impl_;
  auto fail = [](const std::string& what) { throw std::runtime_error("agent state: " + what); };
  std::istringstream is(text);
  std::string line;
  if (!std::getline(is, line) || line != kStateHeader) {
    fail("first line must be \"" + std::string(kStateHeader) + "\", got \"" + line + "\"");
  }
  std::map<char, size_t> index;
  for (size_t c = 0; c < m.colours.size(); ++c) index[Letter(m.colours[c])] = c;
  std::vector<double> vth(m.colours.size(), 0.0);
  std::vector<std::deque<int>> ltm(m.colours.size());
  std::set<char> seen;
  int line_no = 1;
  while (std::getline(is, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(line_no) + " (\"" + line + "\"): ";
    std::istringstream ls(line);
    std::string letter, value, window, extra;
    if (!(ls >> letter >> value >> window) || (ls >> extra)) {
      fail(where + "expected: colour letter, threshold, LTM window (+/- or .)");
    }
    if (letter.size() != 1 || ColourFromLetter(letter[0]) == config::COLOUR_UNSPECIFIED) {
      fail(where + "'" + letter + "' is not a colour letter");
    }
    const char l = Letter(ColourFromLetter(letter[0]));
    if (!index.count(l)) fail(where + "colour " + letter + " is not a target of this config");
    if (!seen.insert(l).second) fail(where + "colour " + letter + " given twice");
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(v)) {
      fail(where + "'" + value + "' is not a number");
    }
    std::deque<int> w;
    if (window != ".") {
      for (char ch : window) {
        if (ch == '+') {
          w.push_back(1);
        } else if (ch == '-') {
          w.push_back(-1);
        } else if (ch == '0') {
          w.push_back(0);
        } else {
          fail(where + "LTM window must be made of + and - (or be .)");
        }
      }
    }
    vth[index[l]] = v;
    ltm[index[l]] = w;
  }
  if (seen.size() != m.colours.size()) {
    std::string missing;
    for (int c : m.colours) {
      if (!seen.count(Letter(c))) missing += Letter(c);
    }
    fail("no line for colour(s) " + missing + " of this config");
  }
  try {
    m.adaptation.SetState(vth, ltm);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  m.ApplyThresholds();
}

}  // namespace bioforage::agent
