// The pieces the claims of app/report/claims.h are computed with, shared by claims.cc (final
// solutions, sharing) and claims_trends.cc (S(w), convergence, improvement, D, the plateau).
// Internal to app/report.
#ifndef BIOFORAGE_APP_REPORT_CLAIMS_RULES_H_
#define BIOFORAGE_APP_REPORT_CLAIMS_RULES_H_

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/report/analyse.h"
#include "app/report/claims.h"

namespace bioforage::report::claims {

using Json = nlohmann::ordered_json;
using Runs = std::vector<const RunMetrics*>;

// The runs, their axes and the claims so far.
bool IsStm(const RunMetrics& m);

struct ClaimContext {
  explicit ClaimContext(const ReportInput& input) : in(input), ax(MakeAxes(input)) {}
  Runs Where(const std::function<bool(const RunMetrics&)>& pred) const { return Select(in, pred); }
  // The STM runs (alpha = 1) of one group size in one arena.
  Runs StmRuns(int robots, const std::string& arena) const {
    return Where(
        [&](const RunMetrics& m) { return IsStm(m) && m.robots == robots && m.arena == arena; });
  }
  // A new claim, not tested until its figure and verdict are filled in.
  Claim& Add(std::string id, std::string paper, std::string criterion, std::string rule) {
    claims.push_back({std::move(id), std::move(paper), std::move(criterion), std::move(rule), "",
                      Verdict::kNotTested, Json::object()});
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

// "k/n (p %)", "no runs" for n = 0.
std::string Share(int k, size_t n);
double Median(const std::vector<double>& v);
double Mean(const std::vector<double>& v);
// The memories with an LTM (alpha < 1) found: one row each in the claims about the LTM.
std::vector<Memory> LtmMemories(const Axes& ax);
// "a0.5-ramp", "a0.5-loss_history": the claim ids' suffix for a memory.
std::string ReadingKey(const Memory& m);
// "name value, name value" ("no runs" for none).
std::string Listing(const std::vector<std::pair<std::string, double>>& values, int precision,
                    const std::string& unit = "");
// agrees if every tested group holds (`full` of `tested`), partly if `some` hold at least in
// part, no otherwise; not tested without a group.
Verdict FullSomeNone(int full, int some, int tested);
// FullSomeNone(holds, holds, tested).
Verdict AllSomeNone(int holds, int tested);
// The first window end at which S(w) by whole cycles reaches kConverged; -1 if none does.
int ConvergedAt(const RunMetrics& m);

// The claims of S(w), convergence, improvement (Fig. 3), D (Table 5, Fig. 4) and the plateau.
void TrendClaims(ClaimContext& x);

}  // namespace bioforage::report::claims

#endif  // BIOFORAGE_APP_REPORT_CLAIMS_RULES_H_
