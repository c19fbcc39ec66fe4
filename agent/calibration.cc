#include "agent/calibration.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>

namespace bioforage::agent {
namespace {

auto Tied(const CalibrationKey& k) {
  return std::tie(k.dt_ms, k.steps_per_tick, k.i_ina, k.vth_reference, k.forward_mps, k.turn_mps,
                  k.search_turn_deg, k.wheel_base_m, k.search_forward_m, k.leave_m, k.escape_m);
}

}  // namespace

std::string HexFloat(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string CalibrationKey::ToText() const {
  return HexFloat(dt_ms) + " " + std::to_string(steps_per_tick) + " " + HexFloat(i_ina) + " " +
         HexFloat(vth_reference) + " " + HexFloat(forward_mps) + " " + HexFloat(turn_mps) + " " +
         HexFloat(search_turn_deg) + " " + HexFloat(wheel_base_m) + " " +
         HexFloat(search_forward_m) + " " + HexFloat(leave_m) + " " + HexFloat(escape_m);
}

bool CalibrationKey::operator<(const CalibrationKey& o) const { return Tied(*this) < Tied(o); }

ForagingParams UncalibratedParamsOf(const config::Experiment& config, CalibrationKey* key) {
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
  p.leave_m = config.retrieval().leave_m();  // the leave move (docs/model.md, "Retrieval")
  // The escape's length, when there is one (its count is set by the Forager, uncalibrated).
  p.escape_m = config.retrieval().escape_after_turns() > 0 ? config.retrieval().escape_m() : 0.0;
  *key = {p.dt_ms,
          p.steps_per_tick,
          p.i_ina,
          p.vth_reference,
          b.forward_speed_mps(),
          b.turn_speed_mps(),
          b.search_turn_deg(),
          config.robot().wheel_base_m(),
          config.retrieval().search_forward_m(),
          p.leave_m,
          p.escape_m};
  return p;
}

ForagingParams Calibrate(const ForagingParams& p, const CalibrationKey& key) {
  return ForagingNetwork::Calibrate(p, key.forward_mps, key.turn_mps, key.search_turn_deg,
                                    key.wheel_base_m, key.search_forward_m);
}

ForagingParams CalibratedParamsOf(const config::Experiment& config) {
  CalibrationKey key;
  const ForagingParams p = UncalibratedParamsOf(config, &key);
  static std::mutex mutex;
  static std::map<CalibrationKey, ForagingParams> computed;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = computed.find(key);
  if (it == computed.end()) it = computed.emplace(key, Calibrate(p, key)).first;
  return it->second;
}

}  // namespace bioforage::agent
