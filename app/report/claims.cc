#include "app/report/claims.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "app/campaign/format.h"
#include "app/campaign/runs.h"
#include "app/report/claims_rules.h"
#include "app/report/markdown.h"
#include "app/report/stats.h"
#include "core/colours.h"

namespace bioforage::report {
namespace claims {

using campaign::Num;

int ConvergedAt(const RunMetrics& m) {
  for (size_t j = 0; j < m.specialisation.size(); ++j) {
    if (m.specialisation[j] >= kConverged - 1e-12) return m.window + static_cast<int>(j);
  }
  return -1;
}

std::string Share(int k, size_t n) {
  if (n == 0) return "no runs";
  return std::to_string(k) + "/" + std::to_string(n) + " (" +
         Num(100.0 * k / static_cast<double>(n), 0) + " %)";
}

double Median(const std::vector<double>& v) { return Describe(v).median; }

double Mean(const std::vector<double>& v) { return Describe(v).mean; }

bool IsStm(const RunMetrics& m) { return m.alpha >= 1.0; }

std::vector<Memory> LtmMemories(const Axes& ax) {
  std::vector<Memory> out;
  for (const Memory& m : ax.alphas) {
    if (m.alpha < 1.0) out.push_back(m);
  }
  return out;
}

std::string ReadingKey(const Memory& m) {
  const std::string name = campaign::LtmReadingName(m.ltm_mode);
  const std::string reading = name.empty() ? "loss_history" : name;
  return "a" + campaign::FormatAlpha(m.alpha) + "-" + reading;
}

std::string Listing(const std::vector<std::pair<std::string, double>>& values, int precision,
                    const std::string& unit) {
  std::string out;
  for (const auto& [name, v] : values) {
    if (!out.empty()) out += ", ";
    out += name + " " + Num(v, precision) + unit;
  }
  return out.empty() ? "no runs" : out;
}

Verdict FullSomeNone(int full, int some, int tested) {
  if (tested == 0) return Verdict::kNotTested;
  if (full == tested) return Verdict::kAgrees;
  return some > 0 ? Verdict::kPartly : Verdict::kNo;
}

Verdict AllSomeNone(int holds, int tested) { return FullSomeNone(holds, holds, tested); }

namespace {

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
  c.values = {{"runs", runs.size()}, {"one_per_robot", k}};
  if (!runs.empty()) {
    const double share = k / static_cast<double>(runs.size());
    c.verdict = share >= 0.8 ? Verdict::kAgrees : share >= 0.5 ? Verdict::kPartly : Verdict::kNo;
  }
}

void Solution3(ClaimContext& x, const std::string& id, const std::string& arena,
               const std::string& expected, const std::string& paper) {
  const Partition want = ParsePartition(expected);
  Claim& c = x.Add(id, paper,
                   "Share of the three-robot STM runs in " + arena + " whose final solution is " +
                       PartitionString(want) + " (any robot ids, any sequence)",
                   "agrees if it is the most frequent solution and >= 50 % of the runs, partly "
                   "at >= 20 %, no below");
  const Runs runs = x.StmRuns(3, arena);
  std::map<Partition, int> counts;
  for (const RunMetrics* m : runs) counts[Canonical(m->solution)]++;
  const int k = counts.count(want) ? counts[want] : 0;
  int most = 0;
  for (const auto& [p, n] : counts) most = std::max(most, n);
  c.figure = Share(k, runs.size());
  if (k < most) {
    for (const auto& [p, n] : counts) {
      if (n == most) c.figure += "; most frequent " + PartitionString(p) + " " + std::to_string(n);
    }
  }
  c.values = {{"runs", runs.size()}, {"expected", k}, {"most_frequent", most}};
  if (!runs.empty()) {
    const double share = k / static_cast<double>(runs.size());
    c.verdict = share >= 0.5 && k == most ? Verdict::kAgrees
                : share >= 0.2            ? Verdict::kPartly
                                          : Verdict::kNo;
  }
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
    c.values[arena] = {{"runs", runs.size()}, {"shared", k}};
  }
  if (tested == 0) c.figure = "no three-robot STM runs in a competitive arena";
  c.verdict = FullSomeNone(good, any, tested);
}

void CompetitiveSequence(ClaimContext& x) {
  Claim& c = x.Add("competitive_sequence",
                   "In competitive arenas the solution depends on the activation sequence; in A1 "
                   "it does not (Tables 1 and 2, section 3)",
                   "Per arena (three robots, STM), the most frequent final solution of each "
                   "sequence: do they differ between sequences?",
                   "agrees if they differ in every competitive arena and not in A1, partly if "
                   "one of the two holds, no if neither; not tested with fewer than two "
                   "sequences");
  std::set<std::string> sequences;
  for (const ReportRun& r : x.in.runs) sequences.insert(r.metrics.sequence);
  if (sequences.size() < 2) {
    c.figure = "one activation sequence in the runs";
    return;
  }
  auto modes = [&](const std::string& arena) {
    std::set<Partition> out;
    for (const std::string& seq : sequences) {
      std::map<Partition, int> counts;
      for (const RunMetrics* m : x.Where([&](const RunMetrics& m) {
             return IsStm(m) && m.robots == 3 && m.arena == arena && m.sequence == seq;
           })) {
        counts[Canonical(m->solution)]++;
      }
      auto best = std::max_element(counts.begin(), counts.end(), [](const auto& a, const auto& b) {
        return a.second < b.second;
      });
      if (best != counts.end()) out.insert(best->first);
    }
    return out;
  };
  int differ = 0, competitive = 0;
  for (const std::string& arena : x.ax.arenas) {
    if (x.ax.arena_class.at(arena) != "competitive" && arena != "A1") continue;
    const size_t n = modes(arena).size();
    if (n == 0) continue;
    ClaimContext::AddToFigure(c, arena + ": " + std::to_string(n) + " distinct solution" +
                                     (n == 1 ? "" : "s") + " over " +
                                     std::to_string(sequences.size()) + " sequences");
    c.values[arena] = n;
    if (arena != "A1") {
      ++competitive;
      differ += n > 1;
    }
  }
  const bool comp_holds = competitive > 0 && differ == competitive;
  const bool a1_holds = c.values.contains("A1") && c.values["A1"] == 1;
  c.verdict = comp_holds && a1_holds   ? Verdict::kAgrees
              : comp_holds || a1_holds ? Verdict::kPartly
                                       : Verdict::kNo;
}

void LtmRemovesSharing(ClaimContext& x, const Memory& mem) {
  Claim& c = x.Add("ltm_removes_sharing/" + ReadingKey(mem),
                   "Adding the LTM removes the sharing of targets, three robots reaching a "
                   "partition (section 3, Table 5) -- " +
                       MemoryLabel(mem),
                   "Share of three-robot runs whose final solution shares a colour: STM alone "
                   "against " +
                       MemoryLabel(mem) + ", all arenas",
                   "agrees if the LTM share is at most half the STM share, partly if lower, no "
                   "otherwise; not tested if no STM run shares");
  const Runs stm = x.Where([](const RunMetrics& m) { return IsStm(m) && m.robots == 3; });
  const Runs ltm =
      x.Where([&](const RunMetrics& m) { return MemoryOf(m) == mem && m.robots == 3; });
  int ks = 0, kl = 0;
  for (const RunMetrics* m : stm) ks += HasShared(m->solution);
  for (const RunMetrics* m : ltm) kl += HasShared(m->solution);
  c.figure = "STM " + Share(ks, stm.size()) + "; with the LTM " + Share(kl, ltm.size());
  c.values = {
      {"stm_runs", stm.size()}, {"stm_shared", ks}, {"ltm_runs", ltm.size()}, {"ltm_shared", kl}};
  if (ks == 0 || ltm.empty()) return;
  const double s = ks / static_cast<double>(stm.size());
  const double l = kl / static_cast<double>(ltm.size());
  c.verdict = l <= s / 2 ? Verdict::kAgrees : l < s ? Verdict::kPartly : Verdict::kNo;
}

// Mean S(w) of the window ending at `end` (0: each run's first, -1: each run's last) over runs.
}  // namespace

// The claims of the final solutions: labour division, the three-robot solutions, sharing.
void SolutionClaims(ClaimContext& x) {
  LabourDivision(x);
  Solution3(x, "a1_three", "A1", "B,V|Y|R",
            "A1 with three robots ends R_{B,V} - R_Y - R_R, the two close targets (BV) going to "
            "one robot, whatever the sequence (Table 1, section 3)");
  Solution3(x, "a2_three", "A2", "B,Y|R|V",
            "A2 with three robots ends R_{B,Y} - R_R - R_V (BY the close pair; Table 1)");
  CompetitiveShared(x);
  CompetitiveSequence(x);
  for (const Memory& mem : LtmMemories(x.ax)) LtmRemovesSharing(x, mem);
}

}  // namespace claims

std::string VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kAgrees:
      return "agrees";
    case Verdict::kPartly:
      return "partly";
    case Verdict::kNo:
      return "no";
    case Verdict::kNotTested:
      break;
  }
  return "not tested";
}

std::vector<Claim> EvaluateClaims(const ReportInput& input) {
  claims::ClaimContext x(input);
  claims::SolutionClaims(x);
  claims::TrendClaims(x);
  return std::move(x.claims);
}

std::string ClaimsMarkdown(const std::vector<Claim>& claims, const ReportInput& input) {
  std::map<Verdict, int> count;
  for (const Claim& c : claims) count[c.verdict]++;
  const std::string early =
      input.stopped_by_time > 0
          ? " (" + std::to_string(input.stopped_by_time) +
                " of them ended by the stall detector or max_sim_time_s before all their "
                "cycles; their completed cycles are used)"
          : "";
  std::string md =
      "Claims computed from " + std::to_string(input.runs.size()) + " complete runs" + early +
      " by `bioforage report` (app/report/claims.cc): " + std::to_string(count[Verdict::kAgrees]) +
      " agree, " + std::to_string(count[Verdict::kPartly]) + " partly, " +
      std::to_string(count[Verdict::kNo]) + " no, " + std::to_string(count[Verdict::kNotTested]) +
      " not tested. The final solution of a run is held out (its last W cycles) "
      "and S(w) is measured on the windows before it (docs/model.md).\n\n";
  MarkdownTable t({"The paper's claim", "Criterion", "Ours", "Verdict", "Rule"}, "-");
  for (const Claim& c : claims) {
    t.Row({c.paper, c.criterion, c.figure, "**" + VerdictName(c.verdict) + "**", c.rule});
  }
  return md + t.str();
}

std::string ClaimsJson(const std::vector<Claim>& claims, const ReportInput& input) {
  claims::Json js;
  js["format"] = "bioforage-claims/1";
  js["runs"] = input.runs.size();
  js["ended_early"] = input.stopped_by_time;
  js["sources"] = input.sources;
  claims::Json list = claims::Json::array();
  for (const Claim& c : claims) {
    list.push_back({{"id", c.id},
                    {"paper", c.paper},
                    {"criterion", c.criterion},
                    {"rule", c.rule},
                    {"figure", c.figure},
                    {"verdict", VerdictName(c.verdict)},
                    {"values", c.values}});
  }
  js["claims"] = list;
  return js.dump(2) + "\n";
}

}  // namespace bioforage::report
