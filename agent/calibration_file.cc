#include "agent/calibration_file.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/util/atomic_file.h"

namespace bioforage::agent {
namespace {

constexpr const char* kHeader = "# bioforage network calibration 4 (agent/calibration_file.h)";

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
      {"tau_t_f", &p->tau_t_f},
      {"escape_m", &p->escape_m},
      {"tau_e_f", &p->tau_e_f}};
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
  for (const auto& [name, v] : Fields(&p)) out += name + " " + HexFloat(*v) + "\n";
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

}  // namespace

ForagingParams CalibratedParamsFromFile(const config::Experiment& config, const std::string& path) {
  if (path.empty()) return CalibratedParamsOf(config);
  CalibrationKey key;
  const ForagingParams p = UncalibratedParamsOf(config, &key);
  std::string text;
  if (ReadFile(path, &text)) {
    ForagingParams q = p;
    if (FromText(text, key, &q)) return q;
    spdlog::warn("calibration file {} is for other settings or malformed; calibrating", path);
    return CalibratedParamsOf(config);
  }
  const ForagingParams q = CalibratedParamsOf(config);
  try {
    WriteFileAtomically(path, ToText(q, key));
  } catch (const std::exception& e) {
    spdlog::warn("cannot write the calibration file {}: {}", path, e.what());
  }
  return q;
}

void WriteCalibrationFile(const config::Experiment& config, const std::string& path) {
  CalibrationKey key;
  UncalibratedParamsOf(config, &key);
  WriteFileAtomically(path, ToText(CalibratedParamsOf(config), key));
}

}  // namespace bioforage::agent
