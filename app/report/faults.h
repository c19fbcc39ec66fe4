// The report's fault-tolerance section (docs/results.md, "Fault tolerance"): for the runs of a
// campaign with Spec.variant / Spec.fault axes (each run folder's axes.json), whether the colony
// recovers from the fault, and how fast.
//
// Per run with a fault (a schedule "kill TARGET @cycle K"; an old record's kill_agent N@K):
//   killed robot   the first robot the record's liveness shows gone, and K the Rw cycles
//                  recorded before that (the launcher kills once it has seen Rw K; a fast colony
//                  may complete one or two more first); without a recorded death, N, or for
//                  agent-specialist-C the robot with the highest threshold for C at Rw K
//   orphaned       the colours the killed robot was attracted to at Rw K (g_a V_th >= I_ina) and
//                  no other robot was
//   recovered      an Rw after Rw K with no retrieval by the killed robot (the survivors
//                  complete the sequence again; a cycle in progress at the kill may hold one)
//   resume_s       simulated time from Rw K to that Rw
//   adopted        the first Rw k > K after which every orphaned colour attracts a live robot
//                  other than the killed one (cycles k - K and the simulated time from Rw K)
//   before         the late Rw time (metrics::EarlyLate) of cycles 1 .. K: the mean of
//                  their last min(10, K / 2)
//   during         mean Rw time of cycles K + 1 .. adopted (or to the end without adoption)
//   after          the run's late Rw time (the mean of its last min(10, cycles / 2)), when
//                  those cycles all come after the adoption
//   efficiency     before / after (1: the pre-fault efficiency is back)
//   vs R - 1       the late Rw time of the plain fault-free runs with one robot fewer / after
//                  (1: the survivors do as well as a colony that never had the lost robot)
//   taken back     a restarted robot (the killed id alive again after K) holds the orphaned
//                  colours at the end, i.e. is their only or highest-threshold holder
// Runs without a fault give the baseline rows (same measures with K = 0 are not defined; the
// table shows their solution's rise time and late Rw time instead).
#ifndef BIOFORAGE_APP_REPORT_FAULTS_H_
#define BIOFORAGE_APP_REPORT_FAULTS_H_

#include <cmath>
#include <string>
#include <vector>

#include "app/report/analyse.h"

namespace bioforage::report {

struct FaultRun {
  std::string id;
  std::string arena;
  int robots = 0;
  double alpha = 1.0;
  uint64_t seed = 0;
  std::string variant;     // "" plain
  std::string fault;       // the fault's name ("" none)
  std::string faults;      // its schedule
  std::string kill_agent;  // or an old record's kill_agent ID@K (axes.json before one syntax)
  bool hunger = false;     // brain.hunger_after_s > 0
  int fault_cycle = 0;     // K (0: no fault)
  int killed = -1;
  std::vector<int> orphaned;  // config::Colour
  int cycles = 0;
  bool stalled = false;
  bool recovered = false;
  double resume_s = 0.0;
  int adopted_cycle = -1;  // k, -1: never
  double adopted_s = 0.0;  // sim time from Rw K to Rw k
  double before = 0.0, during = 0.0, after = 0.0;
  double survivors_late = NAN;  // late Rw time of the plain R - 1 robot runs without a fault
  bool dead_seen = false;       // the record shows the killed robot gone (liveness)
  bool restarted = false;       // and back later
  bool taken_back = false;
  int rise = -1;                  // RiseTime of D(k), cycles
  std::string solution;           // the final solution in the paper's notation
  std::vector<double> rw_time_s;  // per cycle 1 ..
  std::string dir;                // the run folder
  // A variant's run without a fault: its events.csv is byte-identical to the plain run's of the
  // same arena, robots, alpha and seed (-1: no such plain run to compare with).
  int same_events = -1;
};

// The runs of `input` whose folder has an axes.json naming a variant or a fault.
std::vector<FaultRun> AnalyseFaults(const ReportInput& input);

// The fault section of report.md (empty if no run has a variant or a fault); `figure` is the
// PNG written ("" if none) and `plot_error` why it is missing.
std::string FaultsMarkdown(const std::vector<FaultRun>& runs, const std::string& figure,
                           const std::string& plot_error);

// The data of the recovery figure (format bioforage-faults-data/1) for scripts/report_plots.py.
std::string FaultsJson(const std::vector<FaultRun>& runs);

// The whole step for `bioforage report`: analyses the runs, writes faults_data.json and the
// figure (scripts/report_plots.py) into out_dir, and returns the section ("" without fault or
// variant runs). Also writes the section alone to out_dir/faults.md.
std::string FaultsSection(const ReportInput& input, const std::string& python,
                          const std::string& data_dir, const std::string& out_dir);

// The figure's file name.
inline constexpr const char* kFaultsFigure = "faults_recovery.png";

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_FAULTS_H_
