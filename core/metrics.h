// The paper's measures, computed from a run's events: the emerging solution (notation
// R_{B,V} - R_Y - R_R), the specialisation index S(w) (eq. 6), the behavioural diversity D(k)
// (eqs. 7 and 8) with its rise time, and Balch's simple social entropy. Pure functions.
#ifndef BIOFORAGE_METRICS_H_
#define BIOFORAGE_METRICS_H_

#include <set>
#include <string>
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

// The solution over cycles [end - window, end): robot i takes colour c if it retrieved c in at
// least `min_share` of those cycles. `robots` sizes the result.
Solution SolutionOverWindow(const std::vector<CycleRecord>& cycles, int robots, size_t end,
                            int window, double min_share = 0.2);

// The paper's notation, e.g. "R_{B,V} - R_Y - R_R": robots ordered by the earliest position of
// their colours in `sequence` (colour values), colours inside a robot in sequence order, robots
// with no colour left out; a single colour is written without braces.
std::string SolutionString(const Solution& solution, const std::vector<int>& sequence);

// True if every retrieval of the cycle was made by a robot whose solution has that colour.
bool CycleMatches(const CycleRecord& cycle, const Solution& solution);

// S(w) = N_s(w) / N_i(w) (eq. 6) over sliding windows of `window` cycles, one value per window
// end from `window` to cycles.size(), against the final solution `solution`.
std::vector<double> SpecialisationIndex(const std::vector<CycleRecord>& cycles,
                                        const Solution& solution, int window);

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

// The colours whose vision neurons are active (g_a V_th >= i_ina) per robot: colours[i][j] is the
// colour of thresholds[i][j]. With SocialEntropy, Balch's entropy of the learned sets.
Solution ActiveSets(const std::vector<std::vector<int>>& colours,
                    const std::vector<std::vector<float>>& thresholds, double i_ina);

// Cycles from the first value of a series to the first at which it reaches
// lo + fraction * (hi - lo), hi and lo the series' max and min; -1 if never (flat series).
int RiseTime(const std::vector<double>& series, double fraction = 0.9);

// Balch's simple social entropy H = -sum_k p_k log2 p_k over the classes of robots with the
// same colour set (robots with identical sets are one caste).
double SocialEntropy(const Solution& solution);

}  // namespace bioforage::metrics

#endif  // BIOFORAGE_METRICS_H_
