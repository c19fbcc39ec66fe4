// The plain entries of a run's record, as the supervisor step makes them
// (supervisor/supervisor_step.h, Outputs) and the run log writes them (supervisor/run_log.h).
#ifndef BIOFORAGE_SUPERVISOR_RUN_RECORD_H_
#define BIOFORAGE_SUPERVISOR_RUN_RECORD_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"
#include "supervisor/sequencer.h"

namespace bioforage::supervisor {

struct RobotTick {
  Pose2 pose;
  double travelled_m = 0.0;
  bool alive = false;
};

struct TelemetryEntry {
  int robot = 0;
  int cycle = 0;
  std::vector<int> colours;
  std::vector<float> thresholds;
  std::vector<uint32_t> spikes;
  std::vector<int> retrieved;
};

// What a restarted supervisor took up from the record its predecessor wrote (docs/faults.md).
struct RunLogResume {
  std::vector<RwEvent> cycles;                  // every Rw counted, in order
  std::vector<RetrievalEvent> open_retrievals;  // of the cycle in progress
  int64_t last_tick = -1;                       // the last tick the record holds
  std::vector<RobotTick> last_robots;           // at that tick
  std::vector<int> telemetry_cycles;            // per robot: its latest telemetry's Rw, -1 none
};

// Ground truth at one world tick (RunLog::OnTick).
struct TickRecord {
  int64_t tick = 0;
  double sim_time = 0.0;
  int active_target = -1;  // before the tick's retrieval
  int cycle = 0;           // Rw completed after it
  const std::vector<RobotTick>* robots = nullptr;
  bool force_pose = false;  // a retrieval or an Rw at this tick: its poses are recorded
};

// A row "ACTION:PROCESS" of events.csv and a Fault entry of the record (RunLog::OnFault).
struct FaultRecord {
  std::string action;   // "lost", "rejoined", "resumed"
  std::string process;  // "world", "supervisor"
  int cycle = 0;
  int64_t tick = 0;
  std::string detail;
};

// How the run ended (RunLog::Finish): `reason` a metrics::RunStatus spelling; `stall_json` the
// stall document (stall.json) of a stalled run, empty otherwise.
struct RunEnd {
  std::string reason;
  int64_t ticks = 0;
  double sim_time = 0.0;
  double wall_s = 0.0;
  std::string stall_json;
};

}  // namespace bioforage::supervisor

#endif  // BIOFORAGE_SUPERVISOR_RUN_RECORD_H_
