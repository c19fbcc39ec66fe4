// The paper's measures, computed from a run's events: the emerging solution (notation
// R_{B,V} - R_Y - R_R), the specialisation index S(w) (eq. 6), the behavioural diversity D(k)
// (eqs. 7 and 8) with its rise time, Balch's simple social entropy and the early and late means;
// and a run's status. Pure functions over a run's series, and running figures (CycleWindow,
// StableSolution, RiseTracker, DiversityTracker, EarlyLateTracker) that take one cycle at a time
// with memory bounded by the window (not by the run's length); each batch function is its running
// figure fed the whole series, so the two agree by construction (tests/unit/core/metrics_test.cc
// shows it). summary.json and cycles.jsonl (supervisor/run_log.cc) and the report (app/report/) all
// compute their measures here.
#ifndef BIOFORAGE_METRICS_H_
#define BIOFORAGE_METRICS_H_

#include <algorithm>
#include <cstddef>
#include <deque>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace bioforage::metrics {

// One completed activation sequence: who retrieved each target.
struct CycleRecord {
  int cycle = 0;                   // 1-based Rw number
  double rw_time_s = 0.0;          // s since the previous Rw
  double space = 0.0;              // normalised group distance (see docs/model.md)
  std::vector<double> distance_m;  // per robot id
  std::vector<int> colours;        // per sequence position: the colour retrieved
  std::vector<int> retrievers;     // per sequence position: the robot id that retrieved it
};

// A solution: for each robot id, the set of colours (config::Colour values) it takes.
using Solution = std::vector<std::set<int>>;

// The paper's solution window w, in Rw cycles.
inline constexpr int kSolutionWindow = 10;
// The share of a window's cycles in which a robot must retrieve a colour for the colour to be in
// its solution.
inline constexpr double kSolutionShare = 0.2;

// The two counts of eq. 6 (the paper does not say which it used; docs/model.md, "S(w)"):
// kCycles: N_s = the window's cycles whose every retrieval fits the solution (CycleMatches),
//          N_i = the window's cycles;
// kRetrievals: N_s = the window's single retrievals that fit it (RetrievalMatches),
//          N_i = the window's retrievals (a cycle of a four-colour sequence holds four).
enum class SpecialisationCount { kCycles, kRetrievals };

// The window used for a run of `cycles` cycles: w cut to the run's length, at least 1. The
// solution and S(w) of a run are taken over it.
int SolutionWindow(size_t cycles, int window = kSolutionWindow);

// The solution over cycles [end - window, end): robot i takes colour c if it retrieved c in at
// least `min_share` of those cycles. `robots` sizes the result.
Solution SolutionOverWindow(const std::vector<CycleRecord>& cycles, int robots, size_t end,
                            int window, double min_share = kSolutionShare);

// The paper's notation, e.g. "R_{B,V} - R_Y - R_R": robots ordered by the earliest position of
// their colours in `sequence` (colour values), colours inside a robot in sequence order, robots
// with no colour left out; a single colour is written without braces.
std::string SolutionString(const Solution& solution, const std::vector<int>& sequence);

// The solution the summary would give had the run ended after `end` cycles: SolutionOverWindow
// over the last SolutionWindow(end, window) cycles.
Solution SolutionAt(const std::vector<CycleRecord>& cycles, int robots, size_t end,
                    int window = kSolutionWindow);

// The last `window` cycles of a run (older ones dropped as new ones come): the running form of
// SolutionAt and of the last value of SpecialisationIndex.
class CycleWindow {
 public:
  CycleWindow(int robots, int window) : robots_(robots), window_(std::max(window, 1)) {}
  void Add(const CycleRecord& cycle);
  // SolutionAt(all cycles so far, robots, n, window): over the min(window, n) cycles kept.
  Solution solution() const;
  // S = N_s / N_i (eq. 6) over the min(window, n) cycles kept against `solution`: the last value
  // of SpecialisationIndex(all cycles so far, solution, SolutionWindow(n, window)), as the report
  // gives it for the run; nullopt before the first cycle. Measured over the very cycles the
  // window's own solution comes from, it is the in-window figure the supervisor shows live, not
  // the report's held-out S(w) (SpecialisationOfRun).
  std::optional<double> Specialisation(
      const Solution& solution, SpecialisationCount count = SpecialisationCount::kCycles) const;
  const std::deque<CycleRecord>& cycles() const { return cycles_; }  // oldest first
  int added() const { return added_; }                               // cycles added in all
  int window() const { return window_; }

 private:
  int robots_;
  int window_;
  std::deque<CycleRecord> cycles_;
  int added_ = 0;
};

// The "stable for W cycles" rule of --until-stable (docs/model.md). After each Rw k, S_k is
// SolutionAt(cycles, robots, k, W); the stretch is the run of Rw ending at k with S equal to S_k;
// the solution is stable at k once that stretch is W Rw long (S_{k-W+1} = ... = S_k). A solution
// with shared colours (R_{Y,R} and R_{R,V}) counts like any other: it is stable if it repeats.
// Keeps only the last W cycles.
class StableSolution {
 public:
  StableSolution(int robots, int window) : cycles_(robots, window) {}
  // Adds Rw k = added() + 1; its retrievers and colours are all that is used.
  void Add(const CycleRecord& cycle);
  int added() const { return cycles_.added(); }
  const Solution& solution() const { return solution_; }  // S_k; empty sets before the first Rw
  int window() const { return cycles_.window(); }
  int since() const { return since_; }  // first Rw of the current stretch; 0 before the first
  int length() const {                  // Rw in the current stretch
    return since_ == 0 ? 0 : added() - since_ + 1;
  }
  bool stable() const { return length() >= window(); }

 private:
  CycleWindow cycles_;
  Solution solution_;
  int since_ = 0;
};

// True if every retrieval of the cycle was made by a robot whose solution has that colour.
bool CycleMatches(const CycleRecord& cycle, const Solution& solution);

// The retrievals of the cycle made by a robot whose solution has that colour (an unknown
// retriever never fits), and all its retrievals.
struct RetrievalCount {
  int fitting = 0;
  int total = 0;
};
RetrievalCount RetrievalMatches(const CycleRecord& cycle, const Solution& solution);

// S(w) = N_s(w) / N_i(w) (eq. 6) over sliding windows of `window` cycles, one value per window
// end from `window` to cycles.size(), against the solution `solution`; an N_i of 0 gives 0.
std::vector<double> SpecialisationIndex(const std::vector<CycleRecord>& cycles,
                                        const Solution& solution, int window,
                                        SpecialisationCount count = SpecialisationCount::kCycles);

// The rule for a run's final solution and its S(w) (docs/model.md, "The solution and S(w)"):
// the final solution is held out, taken over the run's last W cycles, and S(w) is measured
// only over windows of W cycles that end at or before the held-out window begins, so no
// measured cycle is one the solution was taken from. W = min(window, cycles / 2); 0 for a run
// of fewer than 2 cycles (no solution, no S).
int HeldOutWindow(size_t cycles, int window = kSolutionWindow);

struct RunSpecialisation {
  int window = 0;     // W = HeldOutWindow(cycles, window)
  Solution solution;  // over cycles (n - W, n], robots sized; empty sets for W = 0
  // S(w) of the windows of W cycles ending at Rw W .. n - W (n - 2W + 1 values), each count.
  std::vector<double> cycles;
  std::vector<double> retrievals;
};
RunSpecialisation SpecialisationOfRun(const std::vector<CycleRecord>& cycles, int robots,
                                      int window = kSolutionWindow);

// D(k) = 1 - sum_i (q_i / R)^2 (eq. 7), q_i = N_i / N_t (eq. 8): thresholds[i] are robot i's
// vision-neuron thresholds (g_a V_th); N_i counts those above i_ina (g_a V_th >= i_ina: the paper's
// neuron goes silent only below I_ina), N_t = thresholds[i].size(). As printed: all neurons
// active gives 1 - 1/R, all silent gives 1.
double Diversity(const std::vector<std::vector<float>>& thresholds, double i_ina);

// A second view of D (not in the paper): Simpson's diversity 1 - sum_k (n_k / R)^2 over the
// castes of robots whose sets of active vision neurons (g_a V_th >= i_ina) are identical. 0 while
// all robots are alike (the start: every neuron active), up to 1 - 1/R when no two robots share
// the same set. Eq. 7 as printed starts at 1 - 1/R instead and rises as neurons go silent.
double CasteDiversity(const std::vector<std::vector<float>>& thresholds, double i_ina);

// A robot is attracted by a colour while its vision neuron for it is active: g_a V_th >= I_ina
// (the paper's neuron goes silent only below I_ina). The one reading of "attracted": Diversity,
// CasteDiversity, ActiveSets, the supervisor's stall reason and the report's stall diagnosis
// count with it.
inline bool Attracted(double threshold, double i_ina) { return threshold >= i_ina; }

// The colours whose vision neurons are active (g_a V_th >= i_ina) per robot: colours[i][j] is the
// colour of thresholds[i][j]. With SocialEntropy, Balch's entropy of the learned sets.
Solution ActiveSets(const std::vector<std::vector<int>>& colours,
                    const std::vector<std::vector<float>>& thresholds, double i_ina);

// The colours of `colours` (e.g. the arena's targets, in order) that no robot's active set holds;
// `active` is ActiveSets of the robots that count (e.g. the live ones: a dead robot's set empty).
std::vector<int> UnattractedColours(const std::vector<int>& colours, const Solution& active);

// Cycles from the first value of a series to the first at which it reaches
// lo + fraction * (hi - lo), hi and lo the series' max and min; -1 if never (flat series).
// RiseTracker fed the series.
int RiseTime(const std::vector<double>& series, double fraction = 0.9);

// RiseTime of a series given one value at a time. The value that first reaches the level is
// always a new maximum of the series so far, so only those are kept: for D(k), whose values are
// of a finite set, a bounded number.
class RiseTracker {
 public:
  explicit RiseTracker(double fraction = 0.9) : fraction_(fraction) {}
  void Add(double value);
  int rise() const;  // RiseTime(the series so far, fraction)

 private:
  double fraction_;
  size_t n_ = 0;
  double lo_ = 0.0;
  double hi_ = 0.0;
  std::vector<std::pair<size_t, double>> maxima_;  // (k, value): each new maximum
};

// Vision-neuron thresholds (g_a V_th) per robot: thresholds[robot][neuron].
using Thresholds = std::vector<std::vector<float>>;

// D(k) and the caste diversity of a run, k = 0 .. K (K = received.size(), the completed cycles).
struct DiversitySeries {
  std::vector<double> diversity;        // D(k), eq. 7 as printed
  std::vector<double> caste_diversity;  // CasteDiversity at k
  int rise = -1;                        // RiseTime(diversity), cycles
  int caste_rise = -1;                  // RiseTime(caste_diversity)
  Thresholds last;                      // every robot's thresholds at k = K
  bool has_telemetry = false;           // any threshold was received
};

// The one definition of D(k) over a run. k = 0 is the start: robot r has neurons[r] vision
// neurons, every threshold at `initial` (brain.vth_initial). k >= 1 is after Rw k: received[k-1][r]
// is robot r's telemetry for cycle k (its thresholds after that Rw), or empty if none arrived;
// a robot without telemetry for a cycle keeps its last known thresholds (carried forward), and
// keeps the initial ones until its first telemetry. So the series always has K + 1 values, and a
// cycle with no telemetry at all repeats the previous value.
// DiversityTracker fed every cycle, its values collected.
DiversitySeries DiversityOverCycles(const std::vector<Thresholds>& received,
                                    const std::vector<size_t>& neurons, double initial,
                                    double i_ina);

// D(k) one cycle at a time, as DiversityOverCycles defines it: constructed at k = 0, Add(the
// telemetry of Rw k) moves to k. Keeps the current thresholds and the rise trackers only.
class DiversityTracker {
 public:
  DiversityTracker(const std::vector<size_t>& neurons, double initial, double i_ina);
  void Add(const Thresholds& received);
  int k() const { return k_; }
  double diversity() const { return diversity_; }              // D(k)
  double caste_diversity() const { return caste_diversity_; }  // CasteDiversity at k
  int rise() const { return rise_.rise(); }                    // RiseTime(D(0..k))
  int caste_rise() const { return caste_rise_.rise(); }
  const Thresholds& last() const { return current_; }
  bool has_telemetry() const { return has_telemetry_; }

 private:
  void Measure();
  double i_ina_;
  Thresholds current_;
  int k_ = 0;
  double diversity_ = 0.0;
  double caste_diversity_ = 0.0;
  RiseTracker rise_;
  RiseTracker caste_rise_;
  bool has_telemetry_ = false;
};

// How a run ended, or where it stands in a campaign. Each status has one name (runs.csv, the
// report) and one reason (the record's End.reason and summary.json's end_reason, as the
// supervisor has always written them).
enum class RunStatus {
  kPending,         // pending / pending: not started yet
  kRunning,         // running / running
  kOk,              // ok / cycles done: every cycle asked for
  kMaxSimTime,      // max_sim_time / max sim time: stopped by max_sim_time_s, a success
  kFailed,          // failed / failed
  kInterrupted,     // interrupted / interrupted: SIGINT or SIGTERM
  kWorldGone,       // world_gone / world gone: the world process vanished
  kStable,          // stable / stable: the solution was stable for until_stable_cycles, a success
  kStalled,         // stalled / stalled: no Rw for stall_time_s, a measured outcome
  kLauncherKilled,  // launcher_killed / launcher killed: `bioforage run` died (--resume goes on)
  kCrashed,         // crashed / crashed: a process kept crashing past the restart budget
  kWriteFailed,     // write_failed / write failed: a file of the run could not be written
};
std::string RunStatusName(RunStatus status);
std::string RunStatusReason(RunStatus status);
// Either spelling of a status; nullopt for anything else.
std::optional<RunStatus> ParseRunStatus(const std::string& text);
// kOk, kMaxSimTime, kStable or kStalled: the run ended by its own rules.
bool IsSuccess(RunStatus status);

// Balch's simple social entropy H = -sum_k p_k log2 p_k over the classes of robots with the
// same colour set (robots with identical sets are one caste).
double SocialEntropy(const Solution& solution);

// Linear interpolation between order statistics (numpy's default); NaN if `sorted` is empty.
double Quantile(const std::vector<double>& sorted, double q);

// Early and late (docs/model.md, "Early / late"): the mean of the first and of the last W of a
// run's n per-cycle values (its Rw times, its space, a robot's distance), W = EarlyLateWindow(n).
// The one rule of the summary's "rw_time", the closing summary, the run and campaign reports
// (Fig. 3's improvement) and the fault report. It is the rule the documented measures already
// used most (the report's tables and Fig. 3 and the closing summary took it; the summary's medians
// of the first 10 and the last 30 Rw times and the fault report's fixed 10 were the others), and
// the one whose two windows never overlap: W = min(w, n / 2) with the paper's w = 10, so a run of
// n >= 2 cycles compares two disjoint stretches of equal length; 1 for n = 1 (the one cycle is
// both), 0 for n = 0.
int EarlyLateWindow(size_t n, int window = kSolutionWindow);

// The two means of a series; NaN both for n = 0.
struct EarlyLate {
  int window = 0;                                           // W = EarlyLateWindow(n, w)
  double early = std::numeric_limits<double>::quiet_NaN();  // mean of the first W values
  double late = std::numeric_limits<double>::quiet_NaN();   // mean of the last W values
};

// EarlyLate of a series given one value at a time, in constant memory: the first w values and
// the last w (every W <= w); the supervisor's summary.json "rw_time" and the closing summary.
class EarlyLateTracker {
 public:
  explicit EarlyLateTracker(int window = kSolutionWindow)
      : window_(static_cast<size_t>(std::max(window, 1))) {}
  void Add(double value);
  size_t added() const { return added_; }
  EarlyLate Get() const;  // EarlyLateOf(the values so far, window)

 private:
  size_t window_;
  size_t added_ = 0;
  std::vector<double> first_;
  std::deque<double> last_;
};

// EarlyLateTracker fed the series.
EarlyLate EarlyLateOf(const std::vector<double>& series, int window = kSolutionWindow);

}  // namespace bioforage::metrics

#endif  // BIOFORAGE_METRICS_H_
