// What the report and the resume logic read from a run's binary record (run.pb), whether a run
// folder holds a complete run, and the record compacted to what they read.
#ifndef BIOFORAGE_APP_RUNS_RECORDS_H_
#define BIOFORAGE_APP_RUNS_RECORDS_H_

#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/proto/config.pb.h"
#include "core/proto/record.pb.h"

namespace bioforage::campaign {

struct RunRecord {
  bool has_header = false;
  config::Experiment config;
  int domain = -1;
  std::vector<metrics::CycleRecord> cycles;  // in order
  // telemetry[k][robot]: robot's thresholds after the Rw of cycles[k] (empty if none was
  // received); telemetry_colours[robot]: the colours of those thresholds.
  std::vector<metrics::Thresholds> telemetry;
  std::vector<std::vector<int>> telemetry_colours;
  // Liveness changes in record order; cycles_done: the Rw cycles recorded before it (an agent
  // gone after Rw K shows as alive = false with cycles_done = K).
  struct Liveness {
    int robot = -1;
    bool alive = true;
    int cycles_done = 0;
  };
  std::vector<Liveness> liveness;
  bool has_end = false;
  int cycles_completed = 0;
  metrics::RunStatus end_status = metrics::RunStatus::kFailed;  // End.reason (kFailed: unknown)
  double wall_time_s = 0.0;
  // A stalled run's poses of its last minute, oldest first (record.proto stall_poses).
  std::vector<record::Poses> stall_poses;
  bool truncated = false;  // the file ended inside an entry
};

// Reads a record; throws std::runtime_error if it is missing or not a record.
RunRecord ReadRunRecord(const std::string& path);

// True if the record has its End with every cycle asked for, or was ended by max_sim_time_s.
bool IsComplete(const RunRecord& record);

// Rewrites the complete record at `path` without its pose and retrieval entries (what
// Spec.compact_records drops; everything ReadRunRecord reads stays, in order, a stalled run's
// stall_poses included), through a temporary
// file renamed over it. Returns false, leaving the file alone, if it has no such entries already.
// Throws std::runtime_error if it cannot be read or written.
bool CompactRecord(const std::string& path);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_RUNS_RECORDS_H_
