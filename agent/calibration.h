// The network's calibration (ForagingNetwork::Calibrate) for a config, computed in this process:
// pure, no file. Calibrating takes about a second of CPU and is deterministic, so a process
// computes it once per settings (CalibratedParamsOf keeps the result) and hands the parameters
// to every Brain it builds; agent/calibration_file.h shares them between processes.
#ifndef BIOFORAGE_AGENT_CALIBRATION_H_
#define BIOFORAGE_AGENT_CALIBRATION_H_

#include <string>

#include "agent/network.h"
#include "core/proto/config.pb.h"

namespace bioforage::agent {

// What a calibration depends on, beyond the ForagingParams defaults.
struct CalibrationKey {
  double dt_ms = 0;
  int steps_per_tick = 0;
  double i_ina = 0, vth_reference = 0;
  double forward_mps = 0, turn_mps = 0, search_turn_deg = 0, wheel_base_m = 0;
  double search_forward_m = 0;  // config.retrieval.search_forward_m
  double leave_m = 0;           // ForagingParams::leave_m (config.retrieval.leave_m)
  // ForagingParams::escape_m: config.retrieval.escape_m with the escape on, else 0.
  double escape_m = 0;
  std::string ToText() const;  // one line, exact (hexadecimal floats)
  bool operator<(const CalibrationKey& o) const;
};

// `v` exactly, as a hexadecimal float ("%a"): read back with strtod bit for bit.
std::string HexFloat(double v);

// The network's parameters for `config` before calibration, and what calibrating them depends
// on. Throws std::invalid_argument for a neuron step or control period that cannot be used.
ForagingParams UncalibratedParamsOf(const config::Experiment& config, CalibrationKey* key);

// ForagingNetwork::Calibrate of `p` for `key`.
ForagingParams Calibrate(const ForagingParams& p, const CalibrationKey& key);

// The calibrated parameters for `config`: computed the first time a process asks for these
// settings, the same values afterwards (thread-safe).
ForagingParams CalibratedParamsOf(const config::Experiment& config);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_CALIBRATION_H_
