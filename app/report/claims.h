// The paper's claims computed from a campaign's runs, not typed: each claim with its criterion
// in words, the figure the runs give (with 95 % bootstrap intervals) and a verdict (agrees /
// partly / no / not tested) by a stated rule (docs/results.md, "How each claim is judged").
// `bioforage report` writes them as claims.md and claims.json and into report.md;
// docs/results.md includes claims.md. Claims about S(w) get one row per count (whole cycles,
// single retrievals). A claim's verdict is over all the campaign's runs; its readings give the
// verdict again under each value of an axis the paper leaves open: the campaign's variants
// (axes.json) and the LTM readings of eq. 5 (brain.ltm_mode, docs/model.md "LTM (eq. 5)").
#ifndef BIOFORAGE_APP_REPORT_CLAIMS_H_
#define BIOFORAGE_APP_REPORT_CLAIMS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/report/analyse.h"
#include "app/report/stats.h"

namespace bioforage::report {

enum class Verdict { kAgrees, kPartly, kNo, kNotTested };
// "agrees", "partly", "no", "not tested".
std::string VerdictName(Verdict verdict);

// One reading: a value of an axis the paper leaves open, and the claim judged on its runs only.
struct ReadingVerdict {
  std::string axis;   // "variant" or "ltm_mode"
  std::string value;  // the variant's name ("" plain: shown "plain"), "loss_history", "ramp", ...
  Verdict verdict = Verdict::kNotTested;
  std::string figure;
};

struct Claim {
  std::string id;         // stable key, e.g. "labour_division" or "ltm_faster_d/ramp"
  std::string paper;      // the claim, and where the paper makes it
  std::string criterion;  // what is measured over which runs
  std::string rule;       // how the verdict follows from the figure
  std::string figure;     // what the runs give
  Verdict verdict = Verdict::kNotTested;
  nlohmann::ordered_json values;         // the numbers behind the figure
  std::vector<ReadingVerdict> readings;  // per axis with two or more values, in axis order
};

// The axes the report judges each claim under: "variant" (each run's axes.json) and "ltm_mode"
// (of the runs with alpha < 1), each with its values found, kept only with two or more values.
// Under an ltm_mode value a claim sees the STM runs (which use no LTM) and the LTM runs of that
// reading; under a variant, that variant's runs.
struct ReadingAxis {
  std::string axis;
  std::vector<std::string> values;
};
std::vector<ReadingAxis> ReadingAxes(const ReportInput& input);
// The input's runs under one reading.
ReportInput UnderReading(const ReportInput& input, const std::string& axis,
                         const std::string& value);
// The runs the report's tables, figures and headline verdicts are made of: with plain runs
// beside variants (a sweep of readings), the plain ones; otherwise all.
ReportInput PlainRuns(const ReportInput& input);

// How many complete runs each reading has, and how many of them ended early (the stall
// detector or max_sim_time_s before all their cycles).
struct ReadingRuns {
  std::string axis;
  std::string value;
  int runs = 0;
  int ended_early = 0;
};
std::vector<ReadingRuns> CountReadingRuns(const ReportInput& input);

// S(w) >= this in a window counts as converged (the claims on convergence speed).
inline constexpr double kConverged = 0.9;

// Every claim over the input's plain complete runs (PlainRuns), in a fixed order, with its
// readings: each variant over its own runs, each LTM reading over the plain runs.
std::vector<Claim> EvaluateClaims(const ReportInput& input);
// The same without the readings.
std::vector<Claim> EvaluateClaimsOnce(const ReportInput& input);

// One of the paper's printed numbers beside ours (app/report/paper_values.h).
struct PaperComparison {
  std::string id;      // e.g. "s_start/retrievals/asymmetric/4"
  std::string what;    // the quantity in words
  std::string source;  // table or figure, section
  double paper = 0.0;
  Interval ours;        // NaN: the campaign does not measure it
  Interval difference;  // ours - paper
  std::string note;     // e.g. "derived from the text, not printed"
};

// claims.md: a count of the verdicts, the table (claim, criterion, figure, verdict, by reading,
// rule), then the paper's numbers beside ours.
std::string ClaimsMarkdown(const std::vector<Claim>& claims, const ReportInput& input,
                           const std::vector<PaperComparison>& paper = {});
// claims.json (format bioforage-claims/2): each claim with its readings; the paper's numbers.
std::string ClaimsJson(const std::vector<Claim>& claims, const ReportInput& input,
                       const std::vector<PaperComparison>& paper = {});

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_CLAIMS_H_
