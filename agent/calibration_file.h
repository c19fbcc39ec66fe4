// The network's calibration (ForagingNetwork::Calibrate) shared by the processes of a run
// through one file: calibrating takes about a second of CPU, the same for every agent of a run,
// and 64 agents starting at once on two cores would spend most of their start-up on it.
// `bioforage run` calibrates once (WriteCalibrationFile) and hands the file to every agent
// (agent --calibration FILE, SetCalibrationFile). The file holds the settings it was computed
// for and every derived value as an exact hexadecimal float, so a brain built from it is the
// brain built by calibrating: the same events, bit for bit. A file for other settings, or one
// that cannot be read, is ignored (the brain calibrates itself, with a warning).
#ifndef BIOFORAGE_AGENT_CALIBRATION_FILE_H_
#define BIOFORAGE_AGENT_CALIBRATION_FILE_H_

#include <array>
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
  std::string ToText() const;   // one line, exact
};

// The network's parameters for `config`, calibrated once per process and settings (through
// the calibration file when one is set).
ForagingParams NetworkParamsOf(const config::Experiment& config);

// ForagingNetwork::Calibrate(p, key...), read from this process's calibration file when it
// holds one for `key`; otherwise computed (and written to the file if there is none yet).
ForagingParams CalibrateShared(const ForagingParams& p, const CalibrationKey& key);

// The file CalibrateShared reads and writes; empty (the default): none.
void SetCalibrationFile(const std::string& path);

// Calibrates the brain of `config` and writes the file atomically (core/util/atomic_file.h).
void WriteCalibrationFile(const config::Experiment& config, const std::string& path);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_CALIBRATION_FILE_H_
