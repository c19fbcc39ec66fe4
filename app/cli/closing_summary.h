// The closing summary of `bioforage run`: a few lines a person reads at the end, made from the
// run's summary.json and the ends of its cycles.jsonl (never from the launcher's observer): the
// solution in the paper's notation and the cycle it emerged at, each robot's final thresholds
// against I_ina, Rw time, space and distance early against late, and where the files are.
#ifndef BIOFORAGE_CLI_CLOSING_SUMMARY_H_
#define BIOFORAGE_CLI_CLOSING_SUMMARY_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/metrics.h"

namespace bioforage::cli {

// What the end of the run drew: the files written (full paths or names), or why none were.
struct RunPictures {
  std::vector<std::string> files;
  std::string error;  // empty when drawing succeeded
};

// The early and late means of a run's cycles.jsonl (docs/outputs.md): its Rw time, its space and
// each robot's distance, each a metrics::EarlyLateTracker (the one rule of early and late, in
// memory bounded for a run of any length). A line without a value adds NaN to its tracker.
class CycleEnds {
 public:
  void Add(const nlohmann::json& line);
  int count() const { return count_; }
  metrics::EarlyLate rw_time() const { return rw_time_.Get(); }
  metrics::EarlyLate space() const { return space_.Get(); }
  // Robot r's distance (m); NaN means for a robot no line named.
  metrics::EarlyLate distance(size_t r) const {
    return r < distance_.size() ? distance_[r].Get() : metrics::EarlyLate();
  }

 private:
  int count_ = 0;
  metrics::EarlyLateTracker rw_time_;
  metrics::EarlyLateTracker space_;
  std::vector<metrics::EarlyLateTracker> distance_;
};

// The ends of the cycles.jsonl at `path`, read line by line; lines that are not JSON objects
// (a line cut by a crash) are skipped. An unreadable file gives no cycles.
CycleEnds ReadCycleEnds(const std::string& path);

// The closing summary of the run in `run_dir` whose summary.json is `summary` (keys in
// docs/outputs.md) and whose cycles.jsonl has `cycles`; ends with a newline. A pure function:
// same inputs, same text.
std::string ClosingSummary(const nlohmann::json& summary, const CycleEnds& cycles,
                           const std::string& run_dir, const RunPictures& pictures);

// Where `bioforage run` draws the run's pictures and report.html at its end:
// report::WriteRunReport (app/report/run_report.h) on the run folder. Never throws: a failure
// to draw is reported in the closing summary and does not fail the run.
RunPictures WriteRunPictures(const std::string& out_dir);

// The closing summary from OUT/summary.json and the ends of the per-cycle file it names (the
// supervisor's, not the observer's view).
std::string ClosingSummaryOf(const std::string& out_dir, const RunPictures& pictures);

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_CLOSING_SUMMARY_H_
