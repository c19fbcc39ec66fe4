// The network's calibration shared by the processes of a run through one file: calibrating
// takes about a second of CPU, the same for every agent of a run, and 64 agents starting at once
// on two cores would spend most of their start-up on it. `bioforage run` calibrates once
// (WriteCalibrationFile) and hands the file to every agent (agent --calibration FILE, read with
// CalibratedParamsFromFile). The file holds the settings it was computed for and every derived
// value as an exact hexadecimal float, so a brain built from it is the brain built by
// calibrating: the same events, bit for bit. A file for other settings, or one that cannot be
// read, is ignored (the parameters are calibrated here, with a warning).
#ifndef BIOFORAGE_AGENT_CALIBRATION_FILE_H_
#define BIOFORAGE_AGENT_CALIBRATION_FILE_H_

#include <string>

#include "agent/calibration.h"

namespace bioforage::agent {

// The calibrated parameters for `config`: read from `path` when it holds them for these
// settings; otherwise calibrated (agent/calibration.h) and written there if there is no file
// yet. An empty path: calibrated, no file.
ForagingParams CalibratedParamsFromFile(const config::Experiment& config, const std::string& path);

// Calibrates the brain of `config` and writes the file atomically (core/util/atomic_file.h).
void WriteCalibrationFile(const config::Experiment& config, const std::string& path);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_CALIBRATION_FILE_H_
