// What the supervisor writes into a run's folder: events.csv, the binary record run.pb and
// summary.json (see docs/outputs.md). Rows and entries are flushed as they happen, and the
// summary is rewritten after each Rw, so a run that dies keeps everything written before.
#ifndef BIOFORAGE_SUPERVISOR_RUN_LOG_H_
#define BIOFORAGE_SUPERVISOR_RUN_LOG_H_

#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/proto/config.pb.h"
#include "core/record_io.h"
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

class RunLog {
 public:
  // kCreate creates out_dir's events.csv, run.pb and summary.json; kResume (a restarted
  // supervisor, docs/faults.md) appends to the events.csv and run.pb there and takes up the
  // cycles, retrievals, telemetry and last poses the record holds. Throws std::runtime_error if
  // it cannot write there (or, resuming, read the record).
  enum class Open { kCreate, kResume };
  RunLog(const std::string& out_dir, const config::Experiment& config, int domain,
         Open open = Open::kCreate);
  ~RunLog();

  // Ground truth at one tick (poses are recorded every timing.record_pose_every ticks, and at
  // every retrieval and Rw).
  void OnTick(int64_t tick, double sim_time, int active_target, int cycle,
              const std::vector<RobotTick>& robots, bool force_pose = false);
  void OnRetrieval(const RetrievalEvent& event);
  void OnRw(const RwEvent& event);
  void OnTelemetry(const TelemetryEntry& telemetry);
  void OnLiveness(int64_t tick, int robot, bool alive);
  // Ends the record and writes the final summary. `reason` is a metrics::RunStatus spelling
  // ("cycles done", "max sim time", "interrupted", "world gone"); throws std::invalid_argument
  // for any other.
  void Finish(const std::string& reason, int64_t ticks, double sim_time, double wall_time_s);
  void Finish(metrics::RunStatus status, int64_t ticks, double sim_time, double wall_time_s);

  // A row of events.csv ("ACTION:supervisor") and a Fault entry: where a restarted supervisor
  // resumed.
  void OnResumed(int cycle, int64_t tick, const std::string& detail);

  int cycles_completed() const { return static_cast<int>(cycles_.size()); }
  const std::vector<RwEvent>& cycles() const { return cycles_; }
  const std::vector<RetrievalEvent>& retrievals() const { return retrievals_; }
  int64_t last_tick() const { return last_tick_; }
  const std::vector<RobotTick>& last_robots() const { return last_robots_; }
  // Latest telemetry cycle seen per robot (-1 none).
  int telemetry_cycle(int robot) const;

  // The summary as JSON (also written to summary.json, keys in docs/outputs.md). Its D(k) series
  // is metrics::DiversityOverCycles, the one the report uses.
  std::string SummaryJson(bool finished, const std::string& reason, int64_t ticks, double sim_time,
                          double wall_time_s) const;

 private:
  // Resuming: the record's cycles, retrievals, telemetry and last poses (run_log_resume.cc).
  void LoadRecord(const std::string& path);
  std::vector<metrics::CycleRecord> CycleRecords() const;
  metrics::DiversitySeries Diversity() const;
  // The cycles replayed through the --until-stable rule (window until_stable_cycles, or
  // metrics::kSolutionWindow when off), as the sequencer applied it.
  metrics::StableSolution Stability() const;
  nlohmann::ordered_json RobotJson(int robot, const metrics::Solution& solution,
                                   const std::vector<int>& sequence) const;
  void WriteSummary(bool finished, const std::string& reason, int64_t ticks, double sim_time,
                    double wall_time_s) const;
  std::string out_dir_;
  config::Experiment config_;
  int domain_;
  std::FILE* events_ = nullptr;
  std::unique_ptr<RecordWriter> record_;
  std::vector<RwEvent> cycles_;
  std::vector<RetrievalEvent> retrievals_;
  std::map<std::pair<int, int>, TelemetryEntry> telemetry_;  // (robot, cycle)
  std::vector<RobotTick> last_robots_;
  int64_t last_tick_ = 0;
  double last_sim_time_ = 0.0;
  double start_wall_ = 0.0;
};

}  // namespace bioforage::supervisor

#endif  // BIOFORAGE_SUPERVISOR_RUN_LOG_H_
