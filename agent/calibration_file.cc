#include "agent/calibration_file.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "core/util/atomic_file.h"

namespace bioforage::agent {
namespace {

constexpr const char* kHeader = "# bioforage network calibration 3 (agent/calibration_file.h)";

std::string& FilePath() {
  static std::string path;
  return path;
}

std::string Hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// Every field Calibrate derives or sets, by name.
std::vector<std::pair<std::string, double*>> Fields(ForagingParams* p) {
  std::vector<std::pair<std::string, double*>> f = {
      {"o_bias", &p->o_bias},
      {"measured_baseline_hz", &p->measured_baseline_hz},
      {"tau_k_s", &p->tau_k_s},
      {"search_turn_gain_deg", &p->search_turn_gain_deg},
      {"k_bias", &p->k_bias},
      {"search_forward_m", &p->search_forward_m},
      {"search_pause_ms", &p->search_pause_ms},
      {"tau_s_io", &p->tau_s_io},
      {"leave_m", &p->leave_m},
      {"tau_t_f", &p->tau_t_f}};
  const std::pair<const char*, std::array<double, 2>*> pairs[] = {{"speed_iv_c", &p->speed_iv_c},
                                                                  {"speed_iv_l", &p->speed_iv_l},
                                                                  {"speed_iv_r", &p->speed_iv_r},
                                                                  {"speed_s", &p->speed_s},
                                                                  {"speed_io_l", &p->speed_io_l},
                                                                  {"speed_io_r", &p->speed_io_r},
                                                                  {"speed_io_c", &p->speed_io_c},
                                                                  {"w_iv_c", &p->w_iv_c},
                                                                  {"w_iv_l", &p->w_iv_l},
                                                                  {"w_iv_r", &p->w_iv_r},
                                                                  {"w_s", &p->w_s},
                                                                  {"w_io_l", &p->w_io_l},
                                                                  {"w_io_r", &p->w_io_r},
                                                                  {"w_io_c", &p->w_io_c},
                                                                  {"speed_f", &p->speed_f},
                                                                  {"w_f", &p->w_f}};
  for (const auto& [name, a] : pairs) {
    f.push_back({std::string(name) + ".0", &(*a)[0]});
    f.push_back({std::string(name) + ".1", &(*a)[1]});
  }
  return f;
}

std::string ToText(ForagingParams p, const CalibrationKey& key) {
  std::string out = std::string(kHeader) + "\nkey " + key.ToText() + "\n";
  for (const auto& [name, v] : Fields(&p)) out += name + " " + Hex(*v) + "\n";
  return out;
}

// Fills the derived fields of *p from the file's text; false if it is for another key or
// malformed.
bool FromText(const std::string& text, const CalibrationKey& key, ForagingParams* p) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kHeader) return false;
  if (!std::getline(in, line) || line != "key " + key.ToText()) return false;
  std::map<std::string, double> values;
  while (std::getline(in, line)) {
    const size_t space = line.find(' ');
    if (space == std::string::npos) return false;
    char* end = nullptr;
    const double v = std::strtod(line.c_str() + space + 1, &end);
    if (end == line.c_str() + space + 1) return false;
    values[line.substr(0, space)] = v;
  }
  ForagingParams q = *p;
  for (const auto& [name, v] : Fields(&q)) {
    auto it = values.find(name);
    if (it == values.end()) return false;
    *v = it->second;
  }
  *p = q;
  return true;
}

bool ReadFile(const std::string& path, std::string* text) {
  std::ifstream in(path);
  if (!in) return false;
  std::stringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

ForagingParams Calibrate(const ForagingParams& p, const CalibrationKey& key) {
  return ForagingNetwork::Calibrate(p, key.forward_mps, key.turn_mps, key.search_turn_deg,
                                    key.wheel_base_m, key.search_forward_m);
}

// The network's parameters before calibration, and what its calibration depends on.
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
  *key = {p.dt_ms,
          p.steps_per_tick,
          p.i_ina,
          p.vth_reference,
          b.forward_speed_mps(),
          b.turn_speed_mps(),
          b.search_turn_deg(),
          config.robot().wheel_base_m(),
          config.retrieval().search_forward_m(),
          p.leave_m};
  return p;
}

}  // namespace

std::string CalibrationKey::ToText() const {
  return Hex(dt_ms) + " " + std::to_string(steps_per_tick) + " " + Hex(i_ina) + " " +
         Hex(vth_reference) + " " + Hex(forward_mps) + " " + Hex(turn_mps) + " " +
         Hex(search_turn_deg) + " " + Hex(wheel_base_m) + " " + Hex(search_forward_m) + " " +
         Hex(leave_m);
}

ForagingParams NetworkParamsOf(const config::Experiment& config) {
  CalibrationKey key;
  const ForagingParams p = UncalibratedParamsOf(config, &key);
  // Calibration is deterministic; brains of one process with the same settings share it.
  using Key =
      std::tuple<double, int, double, double, double, double, double, double, double, double>;
  const Key k{
      key.dt_ms,    key.steps_per_tick,  key.i_ina,        key.vth_reference,    key.forward_mps,
      key.turn_mps, key.search_turn_deg, key.wheel_base_m, key.search_forward_m, key.leave_m};
  static std::mutex mutex;
  static std::map<Key, ForagingParams> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(k);
  if (it == cache.end()) it = cache.emplace(k, CalibrateShared(p, key)).first;
  return it->second;
}

ForagingParams CalibrateShared(const ForagingParams& p, const CalibrationKey& key) {
  const std::string& path = FilePath();
  if (path.empty()) return Calibrate(p, key);
  std::string text;
  if (ReadFile(path, &text)) {
    ForagingParams q = p;
    if (FromText(text, key, &q)) return q;
    spdlog::warn("calibration file {} is for other settings or malformed; calibrating", path);
    return Calibrate(p, key);
  }
  const ForagingParams q = Calibrate(p, key);
  try {
    WriteFileAtomically(path, ToText(q, key));
  } catch (const std::exception& e) {
    spdlog::warn("cannot write the calibration file {}: {}", path, e.what());
  }
  return q;
}

void SetCalibrationFile(const std::string& path) { FilePath() = path; }

void WriteCalibrationFile(const config::Experiment& config, const std::string& path) {
  CalibrationKey key;
  const ForagingParams p = UncalibratedParamsOf(config, &key);
  WriteFileAtomically(path, ToText(Calibrate(p, key), key));
}

}  // namespace bioforage::agent
