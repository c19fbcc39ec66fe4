// The measures of one run, from its record (core/metrics.h defines each of them once).
#ifndef BIOFORAGE_APP_RUNS_MEASURES_H_
#define BIOFORAGE_APP_RUNS_MEASURES_H_

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "app/runs/records.h"
#include "core/metrics.h"

namespace bioforage::campaign {

struct RunMetrics {
  std::string arena;
  std::string arena_class;
  int robots = 0;
  std::string sequence;
  double alpha = 1.0;
  uint64_t seed = 0;
  int cycles_requested = 0;
  int cycles = 0;         // completed cycles in the record
  bool complete = false;  // End present with every requested cycle
  std::vector<int> sequence_colours;
  // brain.ltm_mode (config::Brain::LtmMode): which reading of eq. 5 the LTM used; it matters
  // only for alpha < 1.
  int ltm_mode = 0;
  int window = 0;               // W = metrics::HeldOutWindow(cycles, w)
  int early_window = 0;         // cycles averaged for "early" and "late": metrics::EarlyLate
  metrics::Solution solution;   // held out: over the last `window` cycles
  std::string solution_string;  // the paper's notation
  // S(w) (eq. 6) against `solution`, window ends window .. cycles - window (the windows before
  // the held-out one; metrics::SpecialisationOfRun): whole cycles, and single retrievals.
  std::vector<double> specialisation;
  std::vector<double> specialisation_retrievals;
  std::vector<double> diversity;        // D(k) eq. 7 as printed, k = 0 (start) .. cycles
  std::vector<double> caste_diversity;  // CasteDiversity(k), k = 0 .. cycles
  int diversity_rise = -1;              // RiseTime(diversity), cycles
  int caste_diversity_rise = -1;
  double solution_entropy = 0.0;  // SocialEntropy(solution)
  double learned_entropy = 0.0;   // SocialEntropy of the final active sets
  // Each robot's colours and its g_a V_th for each after the last Rw (its last telemetry,
  // carried forward; vth_initial for every target before any): the final active sets' source.
  std::vector<std::vector<int>> learned_colours;
  metrics::Thresholds learned_thresholds;
  bool has_telemetry = false;
  // Why the first window's S(w) sits where it does: the lowest threshold of any robot and colour
  // after Rw `window` (NaN without telemetry), and the first Rw after which some threshold is
  // below I_ina, i.e. some robot no longer attracted by some colour (-1: never).
  double lowest_threshold_first_window = std::numeric_limits<double>::quiet_NaN();
  int first_below_ina = -1;
  std::vector<double> rw_times;  // the Rw time (s) of each completed cycle, in order
  double rw_time_first = 0.0;    // mean Rw time (s) over the first early_window cycles
  double rw_time_last = 0.0;     // ... over the last early_window cycles
  double space_first = 0.0;      // mean normalised group space, same windows
  double space_last = 0.0;
  std::string target_distances;  // "BY = 1.98, BR = 2.49, ..." in the arena config's order
};

// The measures of one run; `window` is the nominal w (10 in the paper).
RunMetrics AnalyseRun(const RunRecord& record, int window = metrics::kSolutionWindow);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_RUNS_MEASURES_H_
