// What the supervisor writes into a run's folder (see docs/outputs.md): events.csv (a row per
// retrieval and Rw), the binary record run.pb (poses, retrievals, cycles, telemetry, streamed;
// a stalled run's last minute of poses at its end),
// cycles.jsonl (a JSON line per Rw with the running measures after it) and summary.json (a small
// document: totals, the latest measures, the solution, the names of the per-cycle files). Rows
// and entries are flushed as they happen; the summary is rewritten atomically at the start, at
// most every RunLogOptions::summary_every_s after an Rw, and at the end. The work per Rw and the
// memory are constant over a run of any length: the measures are running figures
// (metrics::CycleWindow, StableSolution, DiversityTracker), not recomputed over every cycle.
#ifndef BIOFORAGE_SUPERVISOR_RUN_LOG_H_
#define BIOFORAGE_SUPERVISOR_RUN_LOG_H_

#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/proto/config.pb.h"
#include "core/record_io.h"
#include "core/types.h"
#include "core/util/atomic_file.h"
#include "supervisor/pose_trail.h"
#include "supervisor/run_record.h"
#include "supervisor/sequencer.h"

namespace bioforage::supervisor {

struct RunLogOptions {
  // Wall-clock seconds between two rewrites of summary.json during the run (0: after every Rw).
  double summary_every_s = 2.0;
  // A cycle's line in cycles.jsonl waits for every robot's telemetry of that Rw, or for this
  // many further Rw, whichever comes first (telemetry later than that is counted, not used).
  int telemetry_wait_cycles = 20;
};

class RunLog {
 public:
  // The per-cycle file beside events.csv.
  static constexpr const char* kCyclesFile = "cycles.jsonl";

  // kCreate creates out_dir's events.csv, run.pb, cycles.jsonl and summary.json. kResume (a
  // restarted supervisor) replays the record there through this log, so every running measure
  // is where the one before left it, then appends to those files (a cycle's line is not written
  // twice). Throws std::runtime_error if it cannot write there (or, resuming, read the record).
  enum class Open { kCreate, kResume };
  RunLog(const std::string& out_dir, const config::Experiment& config, int domain,
         RunLogOptions options = RunLogOptions(), Open open = Open::kCreate);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  // Ground truth at one tick (poses are recorded every timing.record_pose_every ticks, and at
  // every retrieval and Rw; the last minute's are kept for a stalled run's end, PoseTrail).
  void OnTick(int64_t tick, double sim_time, int active_target, int cycle,
              const std::vector<RobotTick>& robots, bool force_pose = false);
  void OnRetrieval(const RetrievalEvent& event);
  void OnRw(const RwEvent& event);
  void OnTelemetry(const TelemetryEntry& telemetry);
  void OnLiveness(int64_t tick, int robot, bool alive);
  // Writes the cycles still waiting for telemetry, ends the record and writes the final summary;
  // a stalled run's record gets the poses of its last minute (stall_poses) before its End.
  // `reason` is a metrics::RunStatus spelling ("cycles done", "max sim time", "interrupted",
  // "world gone"); throws std::invalid_argument for any other.
  void Finish(const std::string& reason, int64_t ticks, double sim_time, double wall_time_s);
  void Finish(metrics::RunStatus status, int64_t ticks, double sim_time, double wall_time_s);
  // A file of the run could not be written (a full disk, a file-size limit): the summary says
  // so (end_reason "write failed", "write_error" naming the file and errno), writing nothing
  // else. Best effort: false if the summary cannot be written either.
  bool FinishWriteFailed(const WriteError& error, int64_t ticks, double sim_time,
                         double wall_time_s);

  // A row of events.csv ("ACTION:PROCESS": "resumed:supervisor" where a restarted supervisor
  // resumed, "lost:world", "rejoined:world", ...) and a Fault entry of the record.
  void OnFault(const std::string& action, const std::string& process, int cycle, int64_t tick,
               const std::string& detail);
  // Resuming: what the record held.
  const RunLogResume& resume() const { return resume_; }

  int cycles_completed() const { return cycles_completed_; }
  // Lines written to cycles.jsonl (the cycles whose D(k) is known).
  int cycles_written() const { return diversity_.k(); }
  // Latest telemetry cycle seen per robot (-1 none).
  int telemetry_cycle(int robot) const;

  // The summary as JSON (also written to summary.json, keys in docs/outputs.md).
  std::string SummaryJson(bool finished, const std::string& reason, int64_t ticks, double sim_time,
                          double wall_time_s) const;

 private:
  using Json = nlohmann::ordered_json;
  // An Rw whose line waits for its telemetry: the line so far and the thresholds received.
  struct PendingCycle {
    int cycle = 0;
    Json row;
    metrics::Thresholds received;
  };
  // Resuming: replays the record's entries through the handlers, writing nothing
  // (run_log_resume.cc).
  void LoadRecord(const std::string& path);
  // A stalled run's end: the trail's poses as stall_poses entries.
  void WriteStallPoses();
  // Writes the lines of the pending cycles that are ready (all of them if `all`).
  void WriteReadyCycles(bool all);
  Json RobotJson(int robot, const metrics::Solution& solution,
                 const std::vector<int>& sequence) const;
  void WriteSummary(bool finished, const std::string& reason, int64_t ticks, double sim_time,
                    double wall_time_s);
  // Flushes a text file of the run; throws WriteError naming it if that fails.
  static void Flush(std::FILE* f, const std::string& path);

  std::string out_dir_;
  config::Experiment config_;
  int domain_;
  RunLogOptions options_;
  std::vector<int> sequence_;  // colour values
  std::FILE* events_ = nullptr;
  std::FILE* cycles_ = nullptr;
  std::unique_ptr<RecordWriter> record_;
  record::RecordEntry pose_entry_;  // OnTick's entry, kept (no allocation per recorded tick)
  PoseTrail trail_;                 // the last minute's poses, for a stalled run's end
  int cycles_completed_ = 0;
  metrics::CycleWindow window_;          // the last kSolutionWindow cycles: solution, S(w)
  metrics::EarlyLateTracker rw_times_;   // the Rw times' early and late means (metrics::EarlyLate)
  metrics::StableSolution stability_;    // the --until-stable rule, as the sequencer applies it
  metrics::DiversityTracker diversity_;  // D(k) up to the last line written
  double diversity_start_ = 0.0;         // D(0)
  double caste_diversity_start_ = 0.0;
  std::deque<PendingCycle> pending_;
  std::vector<RetrievalEvent> open_retrievals_;        // of the cycle in progress
  std::vector<std::map<int, int>> retrieved_;          // per robot: colour -> retrievals
  std::vector<std::optional<TelemetryEntry>> latest_;  // per robot: the latest telemetry
  int late_telemetry_ = 0;
  std::vector<RobotTick> last_robots_;
  double start_wall_ = 0.0;
  double last_summary_wall_ = 0.0;
  bool replaying_ = false;   // LoadRecord: the handlers write nothing
  bool resumed_ = false;     // a restarted supervisor's log
  int last_line_cycle_ = 0;  // resuming: the last cycle cycles.jsonl already has
  int last_rw_row_ = 0;      // resuming: the last rw row events.csv already has
  RunLogResume resume_;
  std::optional<WriteError> write_error_;  // FinishWriteFailed's, for the summary
};

}  // namespace bioforage::supervisor

#endif  // BIOFORAGE_SUPERVISOR_RUN_LOG_H_
