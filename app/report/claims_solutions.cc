// The claims of the final solutions: labour division, the three-robot solutions of A1 and A2,
// sharing in the competitive arenas, the dependence on the sequence (on a crossed subset) and
// the sharing the LTM removes.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "app/report/claims_rules.h"
#include "app/runs/format.h"
#include "core/colours.h"

namespace bioforage::report::claims {
namespace {

using campaign::Num;

// A solution without robot identities: the colour sets of the robots that keep one, sorted.
using Partition = std::vector<std::set<int>>;

Partition Canonical(const metrics::Solution& s) {
  Partition p;
  for (const std::set<int>& set : s) {
    if (!set.empty()) p.push_back(set);
  }
  std::sort(p.begin(), p.end());
  return p;
}

// "B,V|Y|R" -> {{B, V}, {Y}, {R}} (config::Colour values), canonical.
Partition ParsePartition(const std::string& text) {
  metrics::Solution s(1);
  for (char ch : text) {
    if (ch == '|') {
      s.emplace_back();
    } else if (ch != ',') {
      for (int c = 1; c <= kNumColours; ++c) {
        if (Letter(c) == ch) s.back().insert(c);
      }
    }
  }
  return Canonical(s);
}

std::string PartitionString(const Partition& p) {
  metrics::Solution s(p.begin(), p.end());
  return metrics::SolutionString(s, {});
}

bool HasShared(const metrics::Solution& s) {
  std::map<int, int> holders;
  for (const std::set<int>& set : s) {
    for (int c : set) {
      if (++holders[c] > 1) return true;
    }
  }
  return false;
}

// Every robot keeps exactly one colour and no two the same.
bool OnePerRobot(const RunMetrics& m) {
  std::set<int> seen;
  for (const std::set<int>& set : m.solution) {
    if (set.size() != 1 || !seen.insert(*set.begin()).second) return false;
  }
  return !m.solution.empty();
}

// agrees at >= 80 %, partly at >= 50 %, no below.
Verdict ByShare(int k, size_t n) {
  if (n == 0) return Verdict::kNotTested;
  const double share = k / static_cast<double>(n);
  return share >= 0.8 ? Verdict::kAgrees : share >= 0.5 ? Verdict::kPartly : Verdict::kNo;
}

void LabourDivision(ClaimContext& x) {
  Claim& c = x.Add("labour_division",
                   "Labour division emerges: four robots in four-target arenas end with one "
                   "target each (Tables 1-3, 4 robots: R_B - R_V - R_Y - R_R)",
                   "Share of the four-robot STM runs (alpha = 1) whose final (held-out) solution "
                   "gives each robot exactly one colour, no two the same",
                   "agrees at >= 80 % of the runs, partly at >= 50 %, no below");
  const Runs runs = x.Where([](const RunMetrics& m) {
    return IsStm(m) && m.robots == 4 && m.sequence_colours.size() == 4;
  });
  int k = 0;
  for (const RunMetrics* m : runs) k += OnePerRobot(*m);
  c.figure = Share(k, runs.size());
  c.values = {{"runs", runs.size()},
              {"one_per_robot", k},
              {"share", IntervalJson(ShareInterval(k, runs.size()))}};
  c.verdict = ByShare(k, runs.size());
}

void Solution3(ClaimContext& x, const std::string& id, const std::string& arena,
               const std::string& expected, const std::string& paper) {
  const Partition want = ParsePartition(expected);
  Claim& c = x.Add(id, paper,
                   "Share of the three-robot STM runs in " + arena + " whose final solution is " +
                       PartitionString(want) + " (any robot ids, any sequence)",
                   "agrees if >= 50 % of the runs end so and no other solution as often, partly "
                   "at >= 20 %, no below");
  const Runs runs = x.StmRuns(3, arena);
  std::map<Partition, int> counts;
  for (const RunMetrics* m : runs) counts[Canonical(m->solution)]++;
  const int k = counts.count(want) ? counts[want] : 0;
  int other = 0;  // the most frequent other solution
  for (const auto& [p, n] : counts) {
    if (p != want) other = std::max(other, n);
  }
  c.figure = Share(k, runs.size());
  if (k <= other) {
    for (const auto& [p, n] : counts) {
      if (n == other && p != want) {
        c.figure += "; as frequent or more: " + PartitionString(p) + " " + std::to_string(n);
      }
    }
  }
  c.values = {{"runs", runs.size()},
              {"expected", k},
              {"share", IntervalJson(ShareInterval(k, runs.size()))},
              {"most_frequent_other", other}};
  if (runs.empty()) return;
  const double share = k / static_cast<double>(runs.size());
  c.verdict = share >= 0.5 && k > other ? Verdict::kAgrees
              : share >= 0.2            ? Verdict::kPartly
                                        : Verdict::kNo;
}

void CompetitiveShared(ClaimContext& x) {
  Claim& c = x.Add("competitive_shared",
                   "Competitive arenas with three robots and STM: targets are shared by more "
                   "robots (Table 2, case 3 robots)",
                   "Per competitive arena, the share of its three-robot STM runs whose final "
                   "solution has a colour kept by two or more robots",
                   "agrees if every competitive arena has shared targets in >= 50 % of its "
                   "runs, partly if some arena has any, no if none has");
  int good = 0, any = 0, tested = 0;
  for (const std::string& arena : x.ax.arenas) {
    if (x.ax.arena_class.at(arena) != "competitive") continue;
    const Runs runs = x.StmRuns(3, arena);
    if (runs.empty()) continue;
    int k = 0;
    for (const RunMetrics* m : runs) k += HasShared(m->solution);
    ++tested;
    good += 2 * k >= static_cast<int>(runs.size());
    any += k > 0;
    ClaimContext::AddToFigure(c, arena + ": " + Share(k, runs.size()));
    c.values[arena] = {{"runs", runs.size()},
                       {"shared", k},
                       {"share", IntervalJson(ShareInterval(k, runs.size()))}};
  }
  if (tested == 0) c.figure = "no three-robot STM runs in a competitive arena";
  c.verdict = FullSomeNone(good, any, tested);
}

// The runs of a crossed subset: solutions[s][q], start s (a seed) run with sequence q. Empty
// unless at least kMinRunsPerSequence starts ran every sequence once.
std::vector<std::vector<Partition>> CrossedSubset(const Runs& runs, size_t* sequences) {
  std::set<std::string> seqs;
  for (const RunMetrics* m : runs) seqs.insert(m->sequence);
  *sequences = seqs.size();
  std::map<uint64_t, std::map<std::string, std::vector<const RunMetrics*>>> by_start;
  for (const RunMetrics* m : runs) by_start[m->seed][m->sequence].push_back(m);
  std::vector<std::vector<Partition>> out;
  if (seqs.size() < 2) return out;
  for (const auto& [seed, by_seq] : by_start) {
    if (by_seq.size() != seqs.size()) continue;
    std::vector<Partition> row;
    for (const auto& [seq, list] : by_seq) {
      if (list.size() == 1) row.push_back(Canonical(list.front()->solution));
    }
    if (row.size() == seqs.size()) out.push_back(std::move(row));
  }
  if (out.size() < static_cast<size_t>(kMinRunsPerSequence)) out.clear();
  return out;
}

// Over pairs of runs from two different starts: the share of same-sequence pairs that end with
// the same solution minus that share of different-sequence pairs. `pick`: the starts (with
// repeats in a resample; two picks of one start are not a pair).
double SequenceEffect(const std::vector<std::vector<Partition>>& sol,
                      const std::vector<size_t>& pick) {
  double same_agree = 0, same_n = 0, diff_agree = 0, diff_n = 0;
  for (size_t a = 0; a < pick.size(); ++a) {
    for (size_t b = a + 1; b < pick.size(); ++b) {
      if (pick[a] == pick[b]) continue;
      const auto& ra = sol[pick[a]];
      const auto& rb = sol[pick[b]];
      for (size_t p = 0; p < ra.size(); ++p) {
        for (size_t q = 0; q < rb.size(); ++q) {
          const double agree = ra[p] == rb[q] ? 1.0 : 0.0;
          (p == q ? same_agree : diff_agree) += agree;
          (p == q ? same_n : diff_n) += 1;
        }
      }
    }
  }
  if (same_n == 0 || diff_n == 0) return std::nan("");
  return same_agree / same_n - diff_agree / diff_n;
}

void CompetitiveSequence(ClaimContext& x) {
  Claim& c = x.Add(
      "competitive_sequence",
      "In competitive arenas the solution depends on the activation sequence; in A1 it does not "
      "(Tables 1 and 2, section 3)",
      "Per arena (three robots, STM), on its crossed subset (the starts that ran every sequence, "
      ">= 3 of them): the sequence effect, the share of same-sequence pairs of runs from two "
      "starts that end with the same solution minus that share of different-sequence pairs",
      "an arena depends on the sequence if the effect's 95 % interval lies above 0; agrees if "
      "every competitive arena depends and A1 does not, partly if one of the two holds (or only "
      "one is tested and holds), no if neither; not tested without a crossed subset");
  int comp_tested = 0, comp_hold = 0;
  bool a1_tested = false, a1_holds = false;
  for (const std::string& arena : x.ax.arenas) {
    const bool comp = x.ax.arena_class.at(arena) == "competitive";
    if (!comp && arena != "A1") continue;
    const Runs runs = x.StmRuns(3, arena);
    if (runs.empty()) continue;
    size_t sequences = 0;
    const auto sol = CrossedSubset(runs, &sequences);
    if (sol.empty()) {
      ClaimContext::AddToFigure(
          c, arena + ": no crossed subset (" + std::to_string(sequences) + " sequences)");
      continue;
    }
    const Interval effect = ClusterBootstrap(
        sol.size(), [&](const std::vector<size_t>& pick) { return SequenceEffect(sol, pick); });
    const bool depends = effect.Above(0.0);
    ClaimContext::AddToFigure(c, arena + ": effect " + WithInterval(effect, 2) + " over " +
                                     std::to_string(sequences) + " sequences x " +
                                     std::to_string(sol.size()) + " starts");
    c.values[arena] = {
        {"effect", IntervalJson(effect)}, {"starts", sol.size()}, {"sequences", sequences}};
    if (comp) {
      ++comp_tested;
      comp_hold += depends;
    } else {
      a1_tested = true;
      a1_holds = !depends;
    }
  }
  if (c.figure.empty()) c.figure = "no three-robot STM runs in A1 or a competitive arena";
  if (comp_tested == 0 && !a1_tested) return;
  const bool comp_ok = comp_tested > 0 && comp_hold == comp_tested;
  c.verdict = comp_ok && a1_holds && comp_tested > 0 && a1_tested ? Verdict::kAgrees
              : comp_ok || a1_holds                               ? Verdict::kPartly
                                                                  : Verdict::kNo;
}

void LtmRemovesSharing(ClaimContext& x, double alpha) {
  Claim& c = AddLtmClaim(x, "ltm_removes_sharing", alpha,
                         "Adding the LTM removes the sharing of targets, three robots reaching a "
                         "partition (section 3, Table 5)",
                         "Share of three-robot runs (all arenas) whose final solution shares a "
                         "colour: STM alone against ",
                         "agrees if the LTM share is at most half the STM share and the 95 % "
                         "interval of the difference lies below 0, partly if it is lower, no "
                         "otherwise; not tested if no STM run shares");
  const Runs stm = x.Where([](const RunMetrics& m) { return IsStm(m) && m.robots == 3; });
  const Runs ltm =
      x.Where([&](const RunMetrics& m) { return HasAlpha(m, alpha) && m.robots == 3; });
  auto shared = [](const Runs& runs) {
    return Values(runs, [](const RunMetrics& m) { return HasShared(m.solution) ? 1.0 : 0.0; });
  };
  const std::vector<double> vs = shared(stm), vl = shared(ltm);
  int ks = 0, kl = 0;
  for (double v : vs) ks += v > 0;
  for (double v : vl) kl += v > 0;
  const Interval diff = DifferenceInterval(vs, vl, MeanOf);
  c.figure = "STM " + Share(ks, stm.size()) + "; with the LTM " + Share(kl, ltm.size()) +
             "; difference " + WithInterval(diff, 2);
  c.values = {{"stm_runs", stm.size()},
              {"stm_shared", ks},
              {"ltm_runs", ltm.size()},
              {"ltm_shared", kl},
              {"difference", IntervalJson(diff)}};
  if (ks == 0 || ltm.empty()) return;
  const double s = ks / static_cast<double>(stm.size());
  const double l = kl / static_cast<double>(ltm.size());
  c.verdict = l <= s / 2 && diff.Below(0.0) ? Verdict::kAgrees
              : l < s                       ? Verdict::kPartly
                                            : Verdict::kNo;
}

}  // namespace

void SolutionClaims(ClaimContext& x) {
  LabourDivision(x);
  Solution3(x, "a1_three", "A1", "B,V|Y|R",
            "A1 with three robots ends R_{B,V} - R_Y - R_R, the two close targets (BV) going to "
            "one robot, whatever the sequence (Table 1, section 3)");
  Solution3(x, "a2_three", "A2", "B,Y|R|V",
            "A2 with three robots ends R_{B,Y} - R_R - R_V (BY the close pair; Table 1)");
  CompetitiveShared(x);
  CompetitiveSequence(x);
  for (double alpha : LtmAlphas(x.ax)) LtmRemovesSharing(x, alpha);
}

}  // namespace bioforage::report::claims
