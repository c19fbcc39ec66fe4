// The claims that compare groups of runs: the LTM's effect on D (Table 5, Fig. 4) and the late
// Rw time against the group size (section 3: "inversely proportional").
#include <cmath>

#include "app/report/claims_rules.h"
#include "app/runs/format.h"

namespace bioforage::report::claims {
namespace {

using campaign::Num;

std::vector<double> Rise(const Runs& runs) {
  std::vector<double> v;
  for (const RunMetrics* m : runs) {
    if (m->diversity_rise >= 0) v.push_back(m->diversity_rise);
  }
  return v;
}

std::vector<double> FinalD(const Runs& runs) {
  return Values(runs, [](const RunMetrics& m) {
    return m.diversity.empty() ? std::nan("") : m.diversity.back();
  });
}

void LtmDiversity(ClaimContext& x, double alpha) {
  Claim& c = AddLtmClaim(
      x, "ltm_faster_d", alpha,
      "STM + LTM raises the diversity D sooner and higher than STM alone (Table 5, Fig. 4)",
      "Per group size, the median rise time of D (cycles) and the mean final D: STM alone "
      "against ",
      "a group holds if the 95 % interval of STM - LTM median rise time lies above 0 (sooner) "
      "and that of LTM - STM final D lies above -0.01 (not lower, within the tolerance 0.01); "
      "agrees if every group holds, partly if the point estimates are sooner or not lower for "
      "some, no otherwise");
  int full = 0, some = 0, tested = 0;
  for (int robots : x.ax.robots) {
    const Runs stm = x.Where([&](const RunMetrics& m) { return IsStm(m) && m.robots == robots; });
    const Runs ltm =
        x.Where([&](const RunMetrics& m) { return HasAlpha(m, alpha) && m.robots == robots; });
    if (stm.empty() || ltm.empty()) continue;
    const Interval sooner = DifferenceInterval(Rise(ltm), Rise(stm), MedianOf);    // stm - ltm
    const Interval higher = DifferenceInterval(FinalD(stm), FinalD(ltm), MeanOf);  // ltm - stm
    ++tested;
    full += sooner.Above(0.0) && higher.lo >= -kDTolerance;
    some += sooner.estimate > 0 || higher.estimate >= -kDTolerance;
    ClaimContext::AddToFigure(
        c, std::to_string(robots) + " robots: rise " +
               WithInterval(Bootstrap(Rise(stm), MedianOf), 1) + " → " +
               WithInterval(Bootstrap(Rise(ltm), MedianOf), 1) + " (STM - LTM " +
               WithInterval(sooner, 1) + "), final D " + Num(MeanOf(FinalD(stm)), 3) + " → " +
               Num(MeanOf(FinalD(ltm)), 3) + " (LTM - STM " + WithInterval(higher, 3) + ")");
    c.values[std::to_string(robots)] = {{"stm_rise", MedianOf(Rise(stm))},
                                        {"ltm_rise", MedianOf(Rise(ltm))},
                                        {"rise_stm_minus_ltm", IntervalJson(sooner)},
                                        {"stm_final_d", MeanOf(FinalD(stm))},
                                        {"ltm_final_d", MeanOf(FinalD(ltm))},
                                        {"final_d_ltm_minus_stm", IntervalJson(higher)}};
  }
  if (tested == 0) c.figure = "no group with both STM and these LTM runs";
  c.verdict = FullSomeNone(full, some, tested);
}

// One arena's consecutive group sizes: late(N) / late(N') against N' / N.
void PlateauArena(ClaimContext& x, Claim& c, const std::string& arena, int* pairs,
                  int* proportional, int* falls) {
  std::vector<std::pair<int, std::vector<double>>> late;
  for (int robots : x.ax.robots) {
    const Runs runs = x.StmRuns(robots, arena);
    if (runs.empty()) continue;
    late.emplace_back(robots, Values(runs, [](const RunMetrics& m) { return m.rw_time_last; }));
  }
  if (late.size() < 2) return;
  std::string line;
  for (size_t i = 0; i < late.size(); ++i) {
    line += (i ? ", " : "") + std::to_string(late[i].first) + " robots " +
            WithInterval(Bootstrap(late[i].second, MedianOf), 1, " s");
    c.values[arena][std::to_string(late[i].first)] = MedianOf(late[i].second);
  }
  for (size_t i = 1; i < late.size(); ++i) {
    const auto& [na, a] = late[i - 1];
    const auto& [nb, b] = late[i];
    const Interval ratio = RatioInterval(a, b, MedianOf);
    const double expected = static_cast<double>(nb) / na;
    const bool prop =
        std::fabs(ratio.estimate / expected - 1.0) <= kPlateauTolerance && ratio.Contains(expected);
    ++*pairs;
    *proportional += prop;
    *falls += ratio.Above(1.0);
    const std::string key = std::to_string(na) + "/" + std::to_string(nb);
    line += "; late(" + std::to_string(na) + ") / late(" + std::to_string(nb) + ") " +
            WithInterval(ratio, 2) + " against " + Num(expected, 2);
    c.values[arena]["ratio " + key] = IntervalJson(ratio);
  }
  ClaimContext::AddToFigure(c, arena + ": " + line);
}

void Plateau(ClaimContext& x) {
  Claim& c = x.Add("plateau_group_size",
                   "The late Rw time falls to a plateau \"inversely proportional to the number of "
                   "individuals in the group\" (section 3)",
                   "Per arena run with two or more group sizes, the median over its STM runs of "
                   "the late Rw time (mean of the last min(w, cycles / 2) cycles) per group size, "
                   "and the ratio late(N) / late(N') of each two consecutive sizes N < N'",
                   "a pair is proportional if the ratio lies within 25 % of N' / N and its 95 % "
                   "interval contains N' / N; agrees if every pair in every arena is, partly if "
                   "some pair is or falls (its interval above 1), no otherwise; not tested "
                   "without two group sizes in one arena");
  int pairs = 0, proportional = 0, falls = 0;
  for (const std::string& arena : x.ax.arenas) {
    PlateauArena(x, c, arena, &pairs, &proportional, &falls);
  }
  if (pairs == 0) {
    c.figure = "no arena with two group sizes";
    return;
  }
  c.verdict = FullSomeNone(proportional, proportional + falls, pairs);
}

}  // namespace

void GroupClaims(ClaimContext& x) {
  for (double alpha : LtmAlphas(x.ax)) LtmDiversity(x, alpha);
  Plateau(x);
}

}  // namespace bioforage::report::claims
