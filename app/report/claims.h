// The paper's claims computed from a campaign's runs, not typed: each claim with its criterion
// in words, the figure the runs give and a verdict (agrees / partly / no / not tested) by a
// stated rule. `bioforage report` writes them as claims.md and claims.json and into report.md;
// docs/results.md includes claims.md. Claims about the LTM get one row per LTM reading found
// (docs/model.md, "LTM (eq. 5)"), claims about S(w) one row per count (whole cycles, single
// retrievals).
#ifndef BIOFORAGE_APP_REPORT_CLAIMS_H_
#define BIOFORAGE_APP_REPORT_CLAIMS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/report/analyse.h"

namespace bioforage::report {

enum class Verdict { kAgrees, kPartly, kNo, kNotTested };
// "agrees", "partly", "no", "not tested".
std::string VerdictName(Verdict verdict);

struct Claim {
  std::string id;         // stable key, e.g. "labour_division" or "ltm_faster_d/ramp"
  std::string paper;      // the claim, and where the paper makes it
  std::string criterion;  // what is measured over which runs
  std::string rule;       // how the verdict follows from the figure
  std::string figure;     // what the runs give
  Verdict verdict = Verdict::kNotTested;
  nlohmann::ordered_json values;  // the numbers behind the figure
};

// S(w) >= this in a window counts as converged (the claims on convergence speed).
inline constexpr double kConverged = 0.9;

// Every claim over the input's complete runs, in a fixed order.
std::vector<Claim> EvaluateClaims(const ReportInput& input);

// claims.md: a count of the verdicts, then the table (claim, criterion, figure, verdict, rule).
std::string ClaimsMarkdown(const std::vector<Claim>& claims, const ReportInput& input);
// claims.json (format bioforage-claims/1).
std::string ClaimsJson(const std::vector<Claim>& claims, const ReportInput& input);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_CLAIMS_H_
