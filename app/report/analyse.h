// The report's input: the complete runs of one or more campaign folders with their measures
// (app/runs/measures.h), and how the paper's tables group them.
#ifndef BIOFORAGE_APP_REPORT_ANALYSE_H_
#define BIOFORAGE_APP_REPORT_ANALYSE_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/report/stall_diagnosis.h"
#include "app/runs/measures.h"
#include "core/metrics.h"

namespace bioforage::report {

using campaign::RunMetrics;

// A run found in a campaign folder.
struct ReportRun {
  std::string id;
  std::string dir;
  RunMetrics metrics;
  // The campaign's variant axis (core/proto/campaign.proto, Variant) from the run folder's
  // axes.json: "" for the plain run or a folder without one.
  std::string variant;
  // The campaign's controller axis (Spec.controller) from axes.json ("" without one), and the
  // team's controllers from the record's config (TeamDescription: "spiking", "response-threshold",
  // "spiking x2, response-threshold x2").
  std::string controller;
  std::string team;
  std::string fault;  // the fault axis's name from axes.json ("" without one)
  // A run the stall detector ended: why, from its record (app/report/stall_diagnosis.h).
  std::optional<StallDiagnosis> stall;
};

struct ReportInput {
  std::string title;
  std::vector<std::string> sources;  // the campaign folders
  std::vector<ReportRun> runs;       // complete runs, sorted by id
  // With the spiking brain's runs and others in the folders: those whose team is not all
  // spiking. The paper's tables, the claims, the stalls and the fault section read `runs` (the
  // paper's controller); the Controllers section (app/report/controllers.h) compares both.
  std::vector<ReportRun> other_controllers;
  int incomplete = 0;       // run folders without a complete record (left out)
  int unreadable = 0;       // run folders whose run.pb could not be read
  int duplicates = 0;       // the same run id in more than one folder (first kept)
  int stopped_by_time = 0;  // complete runs that max_sim_time_s or the stall detector ended early
  std::vector<std::string> notes;  // one line each, shown in the report
  int window = metrics::kSolutionWindow;
};

// Reads every DIR/runs/*/run.pb of the folders. Throws ConfigError(dir, 0, ...) for a folder
// that is not a campaign folder (no runs/).
ReportInput CollectRuns(const std::vector<std::string>& dirs,
                        int window = metrics::kSolutionWindow);

// A run's memory: alpha (eq. 3) and, for alpha < 1, the reading of eq. 5 its LTM used
// (config::Brain::LtmMode; 0, the loss-history reading, for alpha = 1, where the LTM is unused).
struct Memory {
  double alpha = 1.0;
  int ltm_mode = 0;
  bool operator==(const Memory&) const = default;
};
Memory MemoryOf(const RunMetrics& m);
// Ordered as the report shows them: alpha descending, then the LTM reading.
bool MemoryBefore(const Memory& a, const Memory& b);

// What the report is grouped by.
struct Axes {
  std::vector<std::string> classes;  // the three of the paper, then any other found
  std::vector<int> robots;           // group sizes found ({3, 4} if none)
  std::vector<Memory> alphas;        // found, in MemoryBefore order ({STM} if none)
  std::vector<Memory> memories;      // STM and STM + LTM (0.5) always, then any other found
  std::vector<std::string> arenas;   // found, by class then name
  std::map<std::string, std::string> arena_class;
};
Axes MakeAxes(const ReportInput& input);

// The runs of the input for which pred(metrics) holds.
template <typename Pred>
std::vector<const RunMetrics*> Select(const ReportInput& input, Pred pred) {
  std::vector<const RunMetrics*> out;
  for (const ReportRun& r : input.runs) {
    if (pred(r.metrics)) out.push_back(&r.metrics);
  }
  return out;
}

// f(run) for each run.
template <typename F>
std::vector<double> Values(const std::vector<const RunMetrics*>& runs, F f) {
  std::vector<double> out;
  for (const RunMetrics* m : runs) out.push_back(f(*m));
  return out;
}

// "STM (alpha = 1)", "LTM only (alpha = 0)", "STM + LTM (alpha = 0.5)"; with the ramp reading of
// eq. 5 "STM + LTM ramp (alpha = 0.5)", with the LTM off "STM + LTM off (alpha = 0.5)".
std::string MemoryLabel(double alpha);
// The reading of eq. 5 by its enum name (config::Brain::LtmMode): "loss_history", "ramp", "off";
// "mode N" for a number the enum lacks (a reading added to the model later still gets a name).
std::string LtmModeName(int ltm_mode);
std::string MemoryLabel(const Memory& memory);
// S(w) by the single-retrieval count of the window that ends at Rw `end`; NaN if none.
double RetrievalSpecialisationAt(const RunMetrics& m, int end);
// The class, or "unclassified".
std::string ClassLabel(const std::string& arena_class);
// S(w) of the window that ends at Rw `end`; NaN if the run has none.
double SpecialisationAt(const RunMetrics& m, int end);
// d[k]; NaN outside the series.
double DiversityAt(const std::vector<double>& d, int k);
// Window ends of S(w) shown in Table 4: multiples of w and each run's last end.
std::vector<int> SpecialisationRows(const ReportInput& input);
// The k of D(k) shown in Table 5: every k up to 6 cycles, else six evenly spaced.
std::vector<int> DiversitySamples(const ReportInput& input);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_ANALYSE_H_
