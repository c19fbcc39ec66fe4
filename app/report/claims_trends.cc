// The claims on trends: S(w) at the start and the end (both counts), the speed of convergence by
// arena class, A5's 300 Rw, the fall of space and Rw time and its order by class (Fig. 3), the
// LTM's effect on D (Table 5, Fig. 4), the late Rw time against the group size.
#include <cmath>
#include <map>

#include "app/campaign/format.h"
#include "app/report/claims_rules.h"
#include "app/report/stats.h"

namespace bioforage::report::claims {
namespace {

using campaign::Num;

std::vector<double> SAt(const Runs& runs, int end, bool retrievals) {
  std::vector<double> v;
  for (const RunMetrics* m : runs) {
    const std::vector<double>& s = retrievals ? m->specialisation_retrievals : m->specialisation;
    if (s.empty()) continue;
    v.push_back(end == 0 ? s.front() : s.back());
  }
  return v;
}

std::string CountName(bool retrievals) { return retrievals ? "single retrievals" : "whole cycles"; }

void SStart(ClaimContext& x, bool retrievals) {
  Claim& c =
      x.Add(std::string("s_start/") + (retrievals ? "retrievals" : "cycles"),
            "S(w) starts near 75 % in asymmetric and near 55 % in symmetric arenas (Table 4, "
            "four robots) -- counted by " +
                CountName(retrievals),
            "Mean S(w) of the first window (Rw 1 to w) of the four-robot STM runs, asymmetric and "
            "symmetric arenas, counted by " +
                CountName(retrievals),
            "agrees if both are within 0.15 of 0.75 and 0.55, partly if one is or if "
            "asymmetric starts above symmetric, no otherwise");
  std::vector<std::pair<std::string, double>> v;
  int near = 0, tested = 0;
  double asym = std::nan(""), sym = std::nan("");
  for (const auto& [cls, paper] : {std::pair<std::string, double>{"asymmetric", 0.75},
                                   std::pair<std::string, double>{"symmetric", 0.55}}) {
    const std::vector<double> s = SAt(x.Where([&](const RunMetrics& m) {
      return IsStm(m) && m.robots == 4 && m.arena_class == cls;
    }),
                                      0, retrievals);
    if (s.empty()) continue;
    const double mean = Mean(s);
    v.emplace_back(cls, mean);
    c.values[cls] = mean;
    ++tested;
    near += std::fabs(mean - paper) <= 0.15;
    (cls == "asymmetric" ? asym : sym) = mean;
  }
  c.figure = Listing(v, 2);
  if (tested < 2) return;
  c.verdict = near == 2                 ? Verdict::kAgrees
              : near == 1 || asym > sym ? Verdict::kPartly
                                        : Verdict::kNo;
}

void SEnd(ClaimContext& x, bool retrievals) {
  Claim& c = x.Add(std::string("s_end/") + (retrievals ? "retrievals" : "cycles"),
                   "S(w) rises to near 100 % (Table 4) -- counted by " + CountName(retrievals),
                   "Mean S(w) of the last window before the held-out final window, STM runs, per "
                   "arena class and group size, counted by " +
                       CountName(retrievals),
                   "agrees if >= 0.9 in every group, partly in some, no in none");
  std::vector<std::pair<std::string, double>> v;
  int holds = 0, tested = 0;
  for (const std::string& cls : x.ax.classes) {
    for (int robots : x.ax.robots) {
      const std::vector<double> s = SAt(x.Where([&](const RunMetrics& m) {
        return IsStm(m) && m.robots == robots && m.arena_class == cls;
      }),
                                        -1, retrievals);
      if (s.empty()) continue;
      const std::string g = ClassLabel(cls) + " " + std::to_string(robots);
      v.emplace_back(g, Mean(s));
      c.values[g] = Mean(s);
      ++tested;
      holds += Mean(s) >= kConverged;
    }
  }
  c.figure = Listing(v, 2);
  c.verdict = AllSomeNone(holds, tested);
}

// Median over runs of the window end at which S(w) (cycles) first reaches kConverged; a run
// that never does counts as converging after its end.
double MedianConvergence(const Runs& runs, int* converged) {
  std::vector<double> v;
  *converged = 0;
  for (const RunMetrics* m : runs) {
    const int at = ConvergedAt(*m);
    *converged += at >= 0;
    v.push_back(at >= 0 ? at : m->cycles + 1);
  }
  return Median(v);
}

void ConvergenceOrder(ClaimContext& x, bool asymmetric_fastest) {
  const std::string cls = asymmetric_fastest ? "asymmetric" : "symmetric";
  Claim& c = x.Add(
      asymmetric_fastest ? "fast_asymmetric" : "slow_symmetric",
      asymmetric_fastest
          ? "Asymmetric arenas converge fastest (Table 4: a very fast convergence)"
          : "Symmetric arenas converge slowest (Table 4, section 3: symmetry slows the "
            "specialisation down)",
      "Per group size, the median over the STM runs of each class of the first window end at "
      "which S(w) by whole cycles reaches 0.9 (a run that never does counts as its length + 1)",
      std::string("agrees if ") + cls + " is the " + (asymmetric_fastest ? "fastest" : "slowest") +
          " class for every group size, partly for some, no for none");
  int holds = 0, tested = 0;
  for (int robots : x.ax.robots) {
    std::map<std::string, double> median;
    std::string line;
    for (const std::string& k : x.ax.classes) {
      const Runs runs = x.Where([&](const RunMetrics& m) {
        return IsStm(m) && m.robots == robots && m.arena_class == k;
      });
      if (runs.empty()) continue;
      int converged = 0;
      median[k] = MedianConvergence(runs, &converged);
      line += (line.empty() ? "" : ", ") + ClassLabel(k) + " " + Num(median[k], 0) + " (" +
              std::to_string(converged) + "/" + std::to_string(runs.size()) + " converged)";
      c.values[std::to_string(robots)][k] = median[k];
    }
    if (median.size() < 2 || !median.count(cls)) continue;
    ++tested;
    bool ok = true;
    for (const auto& [k, v] : median) {
      if (k != cls && (asymmetric_fastest ? v <= median[cls] : v >= median[cls])) ok = false;
    }
    holds += ok;
    ClaimContext::AddToFigure(c, std::to_string(robots) + " robots: " + line);
  }
  if (c.figure.empty()) c.figure = "fewer than two arena classes with STM runs";
  c.verdict = AllSomeNone(holds, tested);
}

void A5Needs300(ClaimContext& x) {
  Claim& c = x.Add("a5_300", "The symmetric A5 needs about 300 Rw to converge (section 3)",
                   "Median over the A5 STM runs (both group sizes) of the first window end at "
                   "which S(w) by whole cycles reaches 0.9",
                   "agrees if it lies in 150..450 Rw, no if below 150 (far sooner than the "
                   "paper), partly if above 450; not tested if the runs are shorter than 300 Rw "
                   "and the median is not reached");
  const Runs runs = x.Where([](const RunMetrics& m) { return IsStm(m) && m.arena == "A5"; });
  if (runs.empty()) {
    c.figure = "no A5 runs";
    return;
  }
  int converged = 0;
  const double median = MedianConvergence(runs, &converged);
  int longest = 0;
  for (const RunMetrics* m : runs) longest = std::max(longest, m->cycles);
  const bool reached = 2 * converged > static_cast<int>(runs.size());
  c.figure = reached ? "median " + Num(median, 0) + " Rw" : "median not reached";
  c.figure += " (" + std::to_string(converged) + "/" + std::to_string(runs.size()) +
              " runs converged; runs of up to " + std::to_string(longest) + " Rw)";
  c.values = {{"median", reached ? Json(median) : Json(nullptr)},
              {"converged", converged},
              {"runs", runs.size()},
              {"longest", longest}};
  if (!reached) {
    c.verdict = longest < 300 ? Verdict::kNotTested : Verdict::kPartly;
    return;
  }
  c.verdict = median < 150 ? Verdict::kNo : median <= 450 ? Verdict::kAgrees : Verdict::kPartly;
}

void SpaceAndRwFall(ClaimContext& x) {
  Claim& c =
      x.Add("space_rw_fall", "Space and Rw time fall as the robots specialise (Tables 1-3, Fig. 3)",
            "Mean improvement (early - late) / early of the space per robot and of the Rw "
            "time over the STM runs, per arena class and group size",
            "agrees if both are positive in every group, partly in some, no in none");
  int holds = 0, tested = 0;
  for (const std::string& cls : x.ax.classes) {
    for (int robots : x.ax.robots) {
      const Runs runs = x.Where([&](const RunMetrics& m) {
        return IsStm(m) && m.robots == robots && m.arena_class == cls;
      });
      if (runs.empty()) continue;
      const double space = Mean(Values(
          runs, [](const RunMetrics& m) { return Improvement(m.space_first, m.space_last); }));
      const double rw = Mean(Values(
          runs, [](const RunMetrics& m) { return Improvement(m.rw_time_first, m.rw_time_last); }));
      const std::string g = ClassLabel(cls) + " " + std::to_string(robots);
      ClaimContext::AddToFigure(c, g + ": space " + Num(space, 0) + " %, Rw " + Num(rw, 0) + " %");
      c.values[g] = {{"space", space}, {"rw_time", rw}};
      ++tested;
      holds += space > 0 && rw > 0;
    }
  }
  if (tested == 0) c.figure = "no STM runs";
  c.verdict = AllSomeNone(holds, tested);
}

void Fig3Order(ClaimContext& x) {
  Claim& c = x.Add("fig3_order",
                   "The improvement is largest in asymmetric arenas, smallest in symmetric ones, "
                   "competitive in between (Fig. 3)",
                   "Per group size, the mean improvement of the space per robot over the STM runs "
                   "of each class",
                   "agrees if asymmetric > competitive > symmetric for every group size, partly "
                   "if asymmetric is largest or symmetric smallest for some, no otherwise");
  int full = 0, some = 0, tested = 0;
  for (int robots : x.ax.robots) {
    std::map<std::string, double> v;
    for (const char* cls : {"asymmetric", "competitive", "symmetric"}) {
      const Runs runs = x.Where([&](const RunMetrics& m) {
        return IsStm(m) && m.robots == robots && m.arena_class == cls;
      });
      if (runs.empty()) continue;
      v[cls] = Mean(Values(
          runs, [](const RunMetrics& m) { return Improvement(m.space_first, m.space_last); }));
    }
    if (v.size() < 3) continue;
    ++tested;
    const double a = v["asymmetric"], k = v["competitive"], s = v["symmetric"];
    full += a > k && k > s;
    some += (a > k && a > s) || (s < a && s < k);
    ClaimContext::AddToFigure(c, std::to_string(robots) + " robots: asymmetric " + Num(a, 0) +
                                     " %, competitive " + Num(k, 0) + " %, symmetric " + Num(s, 0) +
                                     " %");
    c.values[std::to_string(robots)] = {{"asymmetric", a}, {"competitive", k}, {"symmetric", s}};
  }
  if (tested == 0) {
    c.figure = "not every class has STM runs";
    return;
  }
  c.verdict = FullSomeNone(full, some, tested);
}

void LtmDiversity(ClaimContext& x, const Memory& mem) {
  Claim& c = x.Add("ltm_faster_d/" + ReadingKey(mem),
                   "STM + LTM raises the diversity D sooner and higher than STM alone (Table 5, "
                   "Fig. 4) -- " +
                       MemoryLabel(mem),
                   "Per group size, the median rise time of D (cycles) and the mean final D: STM "
                   "alone against " +
                       MemoryLabel(mem),
                   "agrees if the LTM's median rise time is shorter and its final D not lower for "
                   "every group size, partly if either holds for some, no otherwise");
  int full = 0, some = 0, tested = 0;
  for (int robots : x.ax.robots) {
    const Runs stm = x.Where([&](const RunMetrics& m) { return IsStm(m) && m.robots == robots; });
    const Runs ltm =
        x.Where([&](const RunMetrics& m) { return MemoryOf(m) == mem && m.robots == robots; });
    if (stm.empty() || ltm.empty()) continue;
    auto rise = [](const Runs& runs) {
      std::vector<double> v;
      for (const RunMetrics* m : runs) {
        if (m->diversity_rise >= 0) v.push_back(m->diversity_rise);
      }
      return Median(v);
    };
    auto final_d = [](const Runs& runs) {
      return Mean(Values(runs, [](const RunMetrics& m) {
        return m.diversity.empty() ? std::nan("") : m.diversity.back();
      }));
    };
    const double rs = rise(stm), rl = rise(ltm), ds = final_d(stm), dl = final_d(ltm);
    const bool sooner = rl < rs, higher = dl >= ds - 1e-9;
    ++tested;
    full += sooner && higher;
    some += sooner || higher;
    ClaimContext::AddToFigure(c, std::to_string(robots) + " robots: rise " + Num(rs, 1) + " → " +
                                     Num(rl, 1) + ", final D " + Num(ds, 3) + " → " + Num(dl, 3));
    c.values[std::to_string(robots)] = {
        {"stm_rise", rs}, {"ltm_rise", rl}, {"stm_final_d", ds}, {"ltm_final_d", dl}};
  }
  if (tested == 0) c.figure = "no group with both STM and these LTM runs";
  c.verdict = FullSomeNone(full, some, tested);
}

void Plateau(ClaimContext& x) {
  Claim& c = x.Add("plateau_group_size",
                   "The late Rw time falls to a positive plateau \"inversely proportional to the "
                   "number of individuals in the group\" (section 3)",
                   "Per arena run with two or more group sizes, the median over its STM runs of "
                   "the late Rw time (mean of the last min(w, cycles / 2) cycles) per group size",
                   "agrees if it falls with every added robot and stays above 2 s (a real "
                   "foraging time) in every such arena, partly if it falls but reaches 2 s or "
                   "below, or falls with some added robots or in some arenas only, no if it "
                   "never falls; not tested without two group sizes in one arena");
  int full = 0, falls = 0, tested = 0;
  for (const std::string& arena : x.ax.arenas) {
    std::vector<std::pair<int, double>> plateau;
    for (int robots : x.ax.robots) {
      const Runs runs = x.StmRuns(robots, arena);
      if (runs.empty()) continue;
      plateau.emplace_back(
          robots, Median(Values(runs, [](const RunMetrics& m) { return m.rw_time_last; })));
    }
    if (plateau.size() < 2) continue;
    ++tested;
    bool falling = true, fell = false, positive = true;
    std::string line;
    for (size_t i = 0; i < plateau.size(); ++i) {
      if (i > 0) {
        const bool falls_here = plateau[i].second < plateau[i - 1].second;
        falling = falling && falls_here;
        fell = fell || falls_here;
      }
      if (!(plateau[i].second > 2.0)) positive = false;
      line += (i ? ", " : "") + std::to_string(plateau[i].first) + " robots " +
              Num(plateau[i].second, 1) + " s";
      c.values[arena][std::to_string(plateau[i].first)] = plateau[i].second;
    }
    full += falling && positive;
    falls += fell;
    ClaimContext::AddToFigure(c, arena + ": " + line);
  }
  if (tested == 0) {
    c.figure = "no arena with two group sizes";
    return;
  }
  c.verdict = FullSomeNone(full, falls, tested);
}

}  // namespace

void TrendClaims(ClaimContext& x) {
  for (bool retrievals : {false, true}) SStart(x, retrievals);
  for (bool retrievals : {false, true}) SEnd(x, retrievals);
  ConvergenceOrder(x, true);
  ConvergenceOrder(x, false);
  A5Needs300(x);
  SpaceAndRwFall(x);
  Fig3Order(x);
  for (const Memory& mem : LtmMemories(x.ax)) LtmDiversity(x, mem);
  Plateau(x);
}

}  // namespace bioforage::report::claims
