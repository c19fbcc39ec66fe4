// The claims on trends: S(w) at the start and the end (both counts), the ranking of the arena
// classes by convergence (four robots as the paper states it, three as their own row), A5's
// 300 Rw of Rw-time convergence (three robots), the fall of space and Rw time and its order by
// class (Fig. 3).
#include <cmath>
#include <map>

#include "app/report/claims_rules.h"

namespace bioforage::report::claims {
namespace {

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

std::string LeftOut(int n) {
  return n == 0 ? "" : " (" + std::to_string(n) + " unspecialised left out)";
}

// Why the first window sits where it does, measured on its runs: no robot is yet refractory to
// any colour while every threshold is >= I_ina, and with the STM alone the lowest a threshold
// can reach after w rewards is V_th(0) + w dV_H (20 - 0.6 w).
void FirstWindowWhy(const Runs& runs, Claim& c) {
  std::vector<double> lowest;
  std::vector<double> first_below;
  int none_below = 0;
  for (const RunMetrics* m : runs) {
    if (!std::isfinite(m->lowest_threshold_first_window)) continue;
    lowest.push_back(m->lowest_threshold_first_window);
    none_below += m->first_below_ina < 0 || m->first_below_ina > m->window;
    if (m->first_below_ina > 0) first_below.push_back(m->first_below_ina);
  }
  if (lowest.empty()) return;
  const Interval low = Bootstrap(lowest, MedianOf);
  const Interval first = Bootstrap(first_below, MedianOf);
  ClaimContext::AddToFigure(
      c, "why: after the first window's last Rw the lowest threshold of any robot is a median " +
             WithInterval(low, 1) + " (I_ina = 14); in " + std::to_string(none_below) + " of " +
             std::to_string(lowest.size()) +
             " runs no robot is refractory to any colour yet, so every robot still goes for "
             "every target; the first threshold below I_ina comes after a median Rw " +
             WithInterval(first, 0));
  c.values["why"] = {{"lowest_threshold_at_window_end", IntervalJson(low)},
                     {"runs_none_below_ina", none_below},
                     {"runs", lowest.size()},
                     {"first_rw_below_ina", IntervalJson(first)}};
}

void SStart(ClaimContext& x, bool retrievals) {
  Claim& c = x.Add(
      std::string("s_start/") + (retrievals ? "retrievals" : "cycles"),
      "S(w) starts near 75 % in asymmetric and near 55 % in symmetric arenas (Table 4, four "
      "robots) -- counted by " +
          CountName(retrievals),
      "Mean S(w) of the first window (Rw 1 to w) of the four-robot STM runs, asymmetric and "
      "symmetric arenas, counted by " +
          CountName(retrievals),
      "agrees if both means are within 0.15 of 0.75 and 0.55, partly if one is or if the 95 % "
      "interval of asymmetric - symmetric lies above 0, no otherwise");
  std::vector<std::pair<std::string, std::string>> v;
  std::map<std::string, std::vector<double>> s;
  int near = 0;
  for (const auto& [cls, paper] :
       {std::pair<std::string, double>{"asymmetric", kPaperStartAsymmetric},
        std::pair<std::string, double>{"symmetric", kPaperStartSymmetric}}) {
    const std::vector<double> start = SAt(x.StmClass(4, cls), 0, retrievals);
    if (start.empty()) continue;
    const Interval mean = Bootstrap(start, MeanOf);
    s[cls] = start;
    v.emplace_back(cls, WithInterval(mean, 2));
    c.values[cls] = IntervalJson(mean);
    near += std::fabs(mean.estimate - paper) <= kNearPaper;
  }
  c.figure = Listing(v);
  if (s.size() < 2) return;
  Runs why = x.StmClass(4, "asymmetric");
  for (const RunMetrics* m : x.StmClass(4, "symmetric")) why.push_back(m);
  const Interval diff = DifferenceInterval(s["symmetric"], s["asymmetric"], MeanOf);
  c.figure += "; asymmetric - symmetric " + WithInterval(diff, 2);
  c.values["asymmetric_minus_symmetric"] = IntervalJson(diff);
  FirstWindowWhy(why, c);
  c.verdict = near == 2                      ? Verdict::kAgrees
              : near == 1 || diff.Above(0.0) ? Verdict::kPartly
                                             : Verdict::kNo;
}

void SEnd(ClaimContext& x, bool retrievals) {
  Claim& c = x.Add(std::string("s_end/") + (retrievals ? "retrievals" : "cycles"),
                   "S(w) rises to near 100 % (Table 4) -- counted by " + CountName(retrievals),
                   "Mean S(w) of the last window before the held-out final window, STM runs "
                   "that specialised (an unspecialised run keeps every threshold >= I_ina), per "
                   "arena class and group size, counted by " +
                       CountName(retrievals),
                   "agrees if the mean is >= 0.9 in every group, partly in some, no in none");
  std::vector<std::pair<std::string, std::string>> v;
  int holds = 0, tested = 0, left_out = 0;
  for (const std::string& cls : x.ax.classes) {
    for (int robots : x.ax.robots) {
      int unspecialised = 0;
      const std::vector<double> s =
          SAt(Specialised(x.StmClass(robots, cls), &unspecialised), -1, retrievals);
      left_out += unspecialised;
      if (s.empty()) continue;
      const Interval mean = Bootstrap(s, MeanOf);
      const std::string g = ClassLabel(cls) + " " + std::to_string(robots);
      v.emplace_back(g, WithInterval(mean, 2) + LeftOut(unspecialised));
      c.values[g] = IntervalJson(mean);
      c.values[g]["unspecialised"] = unspecialised;
      ++tested;
      holds += mean.estimate >= kConverged;
    }
  }
  c.figure = Listing(v) + "; unspecialised runs left out: " + std::to_string(left_out);
  c.values["unspecialised"] = left_out;
  c.verdict = AllSomeNone(holds, tested);
}

// One group size: the median convergence per class with its interval, and whether `cls` is the
// fastest (or slowest) class by the point medians and by the intervals of the differences.
void RankClasses(ClaimContext& x, Claim& c, int robots, const std::string& cls, bool fastest) {
  std::map<std::string, std::vector<double>> times;
  std::string line;
  for (const std::string& k : x.ax.classes) {
    int unspecialised = 0;
    const Runs runs = Specialised(x.StmClass(robots, k), &unspecialised);
    if (runs.empty()) continue;
    times[k] = ConvergenceTimes(runs);
    const Interval median = Bootstrap(times[k], MedianOf);
    line += (line.empty() ? "" : ", ") + ClassLabel(k) + " " + WithInterval(median, 0) + " Rw" +
            LeftOut(unspecialised);
    c.values[k] = IntervalJson(median);
    c.values[k]["unspecialised"] = unspecialised;
  }
  c.figure = line.empty() ? "no STM runs" : line;
  if (times.size() < 2 || !times.count(cls)) return;
  int supported = 0, point = 0;
  for (const auto& [k, t] : times) {
    if (k == cls) continue;
    const Interval d = DifferenceInterval(times[cls], t, MedianOf);  // other - cls
    supported += fastest ? d.Above(0.0) : d.Below(0.0);
    point += fastest ? d.estimate > 0 : d.estimate < 0;
    c.figure += "; " + ClassLabel(k) + " - " + cls + " " + WithInterval(d, 0);
    c.values["difference"][k] = IntervalJson(d);
  }
  const int others = static_cast<int>(times.size()) - 1;
  c.verdict = supported == others            ? Verdict::kAgrees
              : point == others || supported ? Verdict::kPartly
                                             : Verdict::kNo;
}

void ConvergenceOrder(ClaimContext& x, bool asymmetric_fastest, int robots) {
  const std::string cls = asymmetric_fastest ? "asymmetric" : "symmetric";
  const std::string n = std::to_string(robots);
  const std::string where =
      robots == 4 ? "(Table 4, comparing the experiments with four robots)"
                  : "(the paper ranks the classes for four robots; this row asks it of " + n + ")";
  Claim& c = x.Add(
      std::string(asymmetric_fastest ? "fast_asymmetric/" : "slow_symmetric/") + n,
      std::string(asymmetric_fastest ? "Asymmetric arenas converge fastest "
                                     : "Symmetric arenas converge slowest ") +
          where + " -- " + n + " robots",
      "The median over the " + n +
          "-robot STM runs that specialised of each class of the "
          "first window end at which S(w) by whole cycles reaches 0.9 (a run that never does "
          "counts "
          "as its length + 1), and the difference of each other class's median from " +
          cls + "'s",
      "agrees if the 95 % interval of every difference lies " +
          std::string(asymmetric_fastest ? "above" : "below") +
          " 0, partly if the point medians rank it so or some interval does, no otherwise; not "
          "tested with fewer than two classes");
  RankClasses(x, c, robots, cls, asymmetric_fastest);
}

void A5Needs300(ClaimContext& x) {
  Claim& c = x.Add(
      "a5_300",
      "In the symmetric A5 the time spent to complete the task needs about 300 Rw to converge "
      "(section 3, three robots)",
      "Per three-robot A5 STM run that specialised, the Rw at which its Rw time converges (the "
      "first Rw k from which the median of the 10 Rw times ending at each later Rw stays within "
      "20 % of the late level, the run's late Rw time: the mean of its last min(10, cycles / 2)); "
      "the median over the runs",
      "agrees if the median lies in 150..450 Rw, partly if its 95 % interval reaches into "
      "150..450, no otherwise; not tested without runs of at least 300 Rw");
  int unspecialised = 0;
  const Runs runs = Specialised(x.StmRuns(3, "A5"), &unspecialised);
  int longest = 0;
  for (const RunMetrics* m : runs) longest = std::max(longest, m->cycles);
  const std::vector<double> settled = Values(runs, [](const RunMetrics& m) {
    const int k = RwTimeSettledAt(m);
    return k < 0 ? std::nan("") : static_cast<double>(k);
  });
  const Interval median = Bootstrap(settled, MedianOf);
  c.figure = runs.empty()
                 ? "no three-robot A5 STM runs that specialised"
                 : "median " + WithInterval(median, 0) + " Rw over " + std::to_string(runs.size()) +
                       " runs of up to " + std::to_string(longest) + " Rw" + LeftOut(unspecialised);
  c.values = {{"median", IntervalJson(median)},
              {"runs", runs.size()},
              {"unspecialised", unspecialised},
              {"longest", longest}};
  if (runs.empty() || longest < kPaperA5RwTime || !std::isfinite(median.estimate)) return;
  const double lo = kPaperA5RwTime / 2, hi = kPaperA5RwTime * 1.5;
  c.verdict = median.estimate >= lo && median.estimate <= hi ? Verdict::kAgrees
              : median.lo <= hi && median.hi >= lo           ? Verdict::kPartly
                                                             : Verdict::kNo;
}

void SpaceAndRwFall(ClaimContext& x) {
  Claim& c =
      x.Add("space_rw_fall", "Space and Rw time fall as the robots specialise (Tables 1-3, Fig. 3)",
            "Mean improvement (early - late) / early of the space per robot and of the Rw time "
            "over the STM runs, per arena class and group size",
            "agrees if both 95 % intervals lie above 0 in every group, partly if both means are "
            "positive in some group, no otherwise");
  int full = 0, some = 0, tested = 0;
  for (const std::string& cls : x.ax.classes) {
    for (int robots : x.ax.robots) {
      const Runs runs = x.StmClass(robots, cls);
      if (runs.empty()) continue;
      const Interval space = Bootstrap(
          Values(runs,
                 [](const RunMetrics& m) { return Improvement(m.space_first, m.space_last); }),
          MeanOf);
      const Interval rw = Bootstrap(
          Values(runs,
                 [](const RunMetrics& m) { return Improvement(m.rw_time_first, m.rw_time_last); }),
          MeanOf);
      const std::string g = ClassLabel(cls) + " " + std::to_string(robots);
      ClaimContext::AddToFigure(
          c, g + ": space " + WithInterval(space, 0, " %") + ", Rw " + WithInterval(rw, 0, " %"));
      c.values[g] = {{"space", IntervalJson(space)}, {"rw_time", IntervalJson(rw)}};
      ++tested;
      full += space.Above(0.0) && rw.Above(0.0);
      some += space.estimate > 0 && rw.estimate > 0;
    }
  }
  if (tested == 0) c.figure = "no STM runs";
  c.verdict = FullSomeNone(full, some, tested);
}

void Fig3Order(ClaimContext& x) {
  Claim& c = x.Add("fig3_order",
                   "The improvement is largest in asymmetric arenas, smallest in symmetric ones, "
                   "competitive in between (Fig. 3)",
                   "Per group size, the mean improvement of the space per robot over the STM runs "
                   "of each class, and the differences asymmetric - competitive and competitive - "
                   "symmetric",
                   "agrees if both differences' 95 % intervals lie above 0 for every group size, "
                   "partly if asymmetric is largest or symmetric smallest by the means for some, "
                   "no otherwise");
  int full = 0, some = 0, tested = 0;
  for (int robots : x.ax.robots) {
    std::map<std::string, std::vector<double>> v;
    for (const char* cls : {"asymmetric", "competitive", "symmetric"}) {
      const Runs runs = x.StmClass(robots, cls);
      if (runs.empty()) continue;
      v[cls] = Values(runs,
                      [](const RunMetrics& m) { return Improvement(m.space_first, m.space_last); });
    }
    if (v.size() < 3) continue;
    ++tested;
    const double a = MeanOf(v["asymmetric"]), k = MeanOf(v["competitive"]),
                 s = MeanOf(v["symmetric"]);
    const Interval ak = DifferenceInterval(v["competitive"], v["asymmetric"], MeanOf);
    const Interval ks = DifferenceInterval(v["symmetric"], v["competitive"], MeanOf);
    full += ak.Above(0.0) && ks.Above(0.0);
    some += (a > k && a > s) || (s < a && s < k);
    auto mean = [&](const char* cls) { return WithInterval(Bootstrap(v[cls], MeanOf), 0, " %"); };
    ClaimContext::AddToFigure(c, std::to_string(robots) + " robots: asymmetric " +
                                     mean("asymmetric") + ", competitive " + mean("competitive") +
                                     ", symmetric " + mean("symmetric") +
                                     ", asymmetric - competitive " + WithInterval(ak, 0) +
                                     ", competitive - symmetric " + WithInterval(ks, 0));
    c.values[std::to_string(robots)] = {{"asymmetric", a},
                                        {"competitive", k},
                                        {"symmetric", s},
                                        {"asymmetric_minus_competitive", IntervalJson(ak)},
                                        {"competitive_minus_symmetric", IntervalJson(ks)}};
  }
  if (tested == 0) {
    c.figure = "not every class has STM runs";
    return;
  }
  c.verdict = FullSomeNone(full, some, tested);
}

}  // namespace

void TrendClaims(ClaimContext& x) {
  for (bool retrievals : {false, true}) SStart(x, retrievals);
  for (bool retrievals : {false, true}) SEnd(x, retrievals);
  // Four robots first: the paper's ranking; then every other group size found.
  std::vector<int> sizes = {4};
  for (int robots : x.ax.robots) {
    if (robots != 4) sizes.push_back(robots);
  }
  for (bool fastest : {true, false}) {
    for (int robots : sizes) ConvergenceOrder(x, fastest, robots);
  }
  A5Needs300(x);
  SpaceAndRwFall(x);
  Fig3Order(x);
}

}  // namespace bioforage::report::claims
