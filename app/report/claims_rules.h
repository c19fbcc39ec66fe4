// The pieces the claims of app/report/claims.h are computed with, shared by claims.cc (the
// readings), claims_solutions.cc (final solutions, sharing, the sequence), claims_trends.cc
// (S(w), convergence, improvement) and claims_groups.cc (D, the plateau). Internal to
// app/report. Every rule and tolerance here is written in docs/results.md, "How each claim is
// judged".
#ifndef BIOFORAGE_APP_REPORT_CLAIMS_RULES_H_
#define BIOFORAGE_APP_REPORT_CLAIMS_RULES_H_

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/report/analyse.h"
#include "app/report/claims.h"
#include "app/report/stats.h"

namespace bioforage::report::claims {

using Json = nlohmann::ordered_json;
using Runs = std::vector<const RunMetrics*>;

// The tolerances of the rules.
inline constexpr double kNearPaper = 0.15;   // S(w) at the start: within this of the paper's
inline constexpr double kRwBand = 0.2;       // Rw-time convergence: the band, a share of the late
                                             // Rw time (metrics::EarlyLate)
inline constexpr double kDTolerance = 0.01;  // final D: not lower by more than this
inline constexpr double kPlateauTolerance = 0.25;  // late(N) / late(N') within 25 % of N' / N
inline constexpr int kMinRunsPerSequence = 3;      // a crossed subset: starts per sequence
// The paper's numbers the rules compare with (configs/paper_values.json has each, with its
// source; a unit test checks the two agree).
inline constexpr double kPaperStartAsymmetric = 0.75;
inline constexpr double kPaperStartSymmetric = 0.55;
inline constexpr double kPaperA5RwTime = 300;

bool IsStm(const RunMetrics& m);
// Every robot's every threshold is still >= I_ina at the end: final D is D(0) = 1 - 1/R (eq. 7
// is 1 - 1/R exactly when every q_i is 1). False without telemetry.
bool Unspecialised(const RunMetrics& m);
// The runs that specialised; *left_out counts the others.
Runs Specialised(const Runs& runs, int* left_out);

struct ClaimContext {
  explicit ClaimContext(const ReportInput& input) : in(input), ax(MakeAxes(input)) {}
  Runs Where(const std::function<bool(const RunMetrics&)>& pred) const { return Select(in, pred); }
  // The STM runs (alpha = 1) of one group size in one arena.
  Runs StmRuns(int robots, const std::string& arena) const {
    return Where(
        [&](const RunMetrics& m) { return IsStm(m) && m.robots == robots && m.arena == arena; });
  }
  // The STM runs of one group size in one arena class.
  Runs StmClass(int robots, const std::string& cls) const {
    return Where([&](const RunMetrics& m) {
      return IsStm(m) && m.robots == robots && m.arena_class == cls;
    });
  }
  // A new claim, not tested until its figure and verdict are filled in.
  Claim& Add(std::string id, std::string paper, std::string criterion, std::string rule) {
    Claim c;
    c.id = std::move(id);
    c.paper = std::move(paper);
    c.criterion = std::move(criterion);
    c.rule = std::move(rule);
    c.values = Json::object();
    claims.push_back(std::move(c));
    return claims.back();
  }
  // Appends one part to a claim's figure, "; " between parts.
  static void AddToFigure(Claim& c, const std::string& part) {
    c.figure += (c.figure.empty() ? "" : "; ") + part;
  }
  const ReportInput& in;
  const Axes ax;
  std::vector<Claim> claims;
};

// "k/n (p % [lo, hi])", the bracket the share's 95 % interval; "no runs" for n = 0.
std::string Share(int k, size_t n);
// {"estimate", "lo", "hi"} (null for NaN).
Json IntervalJson(const Interval& i);
// The alpha values below 1 found: one row each in the claims about the LTM, every LTM reading
// of that alpha pooled (the readings column splits them).
std::vector<double> LtmAlphas(const Axes& ax);
// A claim about the LTM at one alpha: id STEM/aALPHA, the memory's label after the paper's
// words and after the criterion (which ends "... against "), every LTM reading pooled.
Claim& AddLtmClaim(ClaimContext& x, const std::string& stem, double alpha, const std::string& paper,
                   const std::string& criterion, const std::string& rule);
// The runs with this alpha (< 1), any LTM reading.
bool HasAlpha(const RunMetrics& m, double alpha);
// "name value, name value" ("no runs" for none).
std::string Listing(const std::vector<std::pair<std::string, std::string>>& values);
// agrees if every tested group holds (`full` of `tested`), partly if `some` hold at least in
// part, no otherwise; not tested without a group.
Verdict FullSomeNone(int full, int some, int tested);
// FullSomeNone(holds, holds, tested).
Verdict AllSomeNone(int holds, int tested);
// The first window end at which S(w) by whole cycles reaches kConverged; -1 if none does.
int ConvergedAt(const RunMetrics& m);
// ConvergedAt per run, a run that never converges counting as its length + 1.
std::vector<double> ConvergenceTimes(const Runs& runs);
// The Rw at which the run's Rw time settles: SettledAt(rw_times, w, kRwBand).
int RwTimeSettledAt(const RunMetrics& m);

// The claims of the final solutions, sharing and the sequence (claims_solutions.cc).
void SolutionClaims(ClaimContext& x);
// The claims of S(w), convergence and the improvement of Fig. 3 (claims_trends.cc).
void TrendClaims(ClaimContext& x);
// The claims of D (Table 5, Fig. 4) and of the plateau against the group size
// (claims_groups.cc).
void GroupClaims(ClaimContext& x);

}  // namespace bioforage::report::claims

#endif  // BIOFORAGE_APP_REPORT_CLAIMS_RULES_H_
