// claims.md and claims.json: the verdicts, each claim's readings, and the paper's numbers
// beside ours.
#include <map>
#include <set>

#include "app/report/claims.h"
#include "app/report/claims_rules.h"
#include "app/report/markdown.h"
#include "app/report/stalls.h"
#include "app/runs/format.h"

namespace bioforage::report {
namespace {

using claims::Json;

std::string ReadingName(const ReadingVerdict& r) {
  return r.axis == "variant" && r.value.empty() ? "plain" : r.value;
}

// The "By reading" cell: per axis the verdict under each of its values, or that they are all
// the claim's own; then which readings alone it holds under, if not all.
std::string ByReading(const Claim& c) {
  if (c.readings.empty()) return "no open axis varies";
  std::vector<std::string> axes;
  std::map<std::string, std::vector<const ReadingVerdict*>> by_axis;
  for (const ReadingVerdict& r : c.readings) {
    if (!by_axis.count(r.axis)) axes.push_back(r.axis);
    by_axis[r.axis].push_back(&r);
  }
  std::string out;
  for (const std::string& axis : axes) {
    const auto& list = by_axis[axis];
    bool same = true;
    std::string names, verdicts, holds;
    int agree = 0;
    for (const ReadingVerdict* r : list) {
      same = same && r->verdict == c.verdict;
      names += (names.empty() ? "" : ", ") + ReadingName(*r);
      verdicts +=
          (verdicts.empty() ? "" : ", ") + ReadingName(*r) + " **" + VerdictName(r->verdict) + "**";
      if (r->verdict == Verdict::kAgrees) {
        holds += (holds.empty() ? "" : ", ") + ReadingName(*r);
        ++agree;
      }
    }
    if (!out.empty()) out += "; ";
    out += axis + ": " + (same ? "the same under each (" + names + ")" : verdicts);
    if (agree > 0 && agree < static_cast<int>(list.size())) {
      out += "; holds under " + axis + " = " + holds + " only";
    }
  }
  return out;
}

// Each reading's runs in words: "variant leave0 120 runs (0 ended early), ...".
std::string ReadingRunsText(const ReportInput& all) {
  std::string out;
  for (const ReadingRuns& r : CountReadingRuns(all)) {
    out += (out.empty() ? "" : ", ") + r.axis + " " + (r.value.empty() ? "plain" : r.value) + " " +
           std::to_string(r.runs) + " runs (" + std::to_string(r.ended_early) + " ended early)";
  }
  return out;
}

std::string Intro(const std::vector<Claim>& claims, const ReportInput& all) {
  const ReportInput input = PlainRuns(all);
  const bool swept = input.runs.size() < all.runs.size();
  std::map<Verdict, int> count;
  for (const Claim& c : claims) count[c.verdict]++;
  int unspecialised = 0;
  for (const ReportRun& r : input.runs) unspecialised += claims::Unspecialised(r.metrics);
  const std::string early =
      input.stopped_by_time > 0
          ? " (" + std::to_string(input.stopped_by_time) +
                " of them ended by the stall detector or max_sim_time_s before all their "
                "cycles; their completed cycles are used)"
          : "";
  std::string axes;
  for (const ReadingAxis& a : ReadingAxes(all)) {
    std::string values;
    for (const std::string& v : a.values)
      values += (values.empty() ? "" : ", ") + (v.empty() ? "plain" : v);
    axes += (axes.empty() ? "" : "; ") + a.axis + " (" + values + ")";
  }
  return "Claims computed from " + std::to_string(input.runs.size()) + " complete " +
         (swept ? "plain " : "") + "runs" + early +
         " by `bioforage report` (app/report/claims*.cc): " +
         std::to_string(count[Verdict::kAgrees]) + " agree, " +
         std::to_string(count[Verdict::kPartly]) + " partly, " +
         std::to_string(count[Verdict::kNo]) + " no, " +
         std::to_string(count[Verdict::kNotTested]) +
         " not tested. The final solution of a run is held out (its last W cycles) and S(w) is "
         "measured on the windows before it (docs/model.md). Brackets are 95 % bootstrap "
         "intervals over the runs (2000 resamples, fixed seed); a ranking or a difference agrees "
         "only where its interval supports it. " +
         std::to_string(unspecialised) +
         " runs never specialised (every threshold still >= I_ina at the end): they are left out "
         "of the convergence and S(w)-end rows. Readings: " +
         (axes.empty() ? "no axis the paper leaves open varies in this campaign" : axes) +
         (swept ? "; the verdict column is over the plain runs (the default model), the readings "
                  "column judges each claim again on each reading's runs alone: "
                : "; the verdict column is over all the runs, the readings column judges each "
                  "claim again on each reading's runs alone") +
         (swept ? ReadingRunsText(all) + " (a variant runs only where its spec lists it)" : "") +
         ".\n\n";
}

std::string PaperTable(const std::vector<PaperComparison>& paper) {
  if (paper.empty()) return "";
  MarkdownTable t({"Quantity", "Source", "Paper", "Ours", "Ours - paper"}, "-");
  for (const PaperComparison& p : paper) {
    const int precision = p.id.rfind("a5_", 0) == 0 ? 0 : p.id.rfind("d_", 0) == 0 ? 3 : 2;
    t.Row({p.what + (p.note.empty() ? "" : " (" + p.note + ")"), p.source,
           campaign::Num(p.paper, precision), WithInterval(p.ours, precision),
           WithInterval(p.difference, precision)});
  }
  return "### The paper's numbers beside ours\n\nEach number the paper prints or fixes in words "
         "(configs/paper_values.json, with its source), ours from the plain runs the "
         "claims table judges, with its 95 % interval, and the difference.\n\n" +
         t.str();
}

// The robustness matrix: a row per claim, a column per reading, the verdict in each cell (every
// claim has the same readings, in the same order: EvaluateClaims).
std::string ReadingMatrix(const std::vector<Claim>& claims) {
  if (claims.empty() || claims.front().readings.empty()) return "";
  std::vector<std::string> header{"Claim", "Verdict"};
  for (const ReadingVerdict& r : claims.front().readings) {
    header.push_back((r.axis == "variant" ? "" : r.axis + " ") + ReadingName(r));
  }
  MarkdownTable t(header, "-");
  for (const Claim& c : claims) {
    std::vector<std::string> row{"`" + c.id + "`", "**" + VerdictName(c.verdict) + "**"};
    for (const ReadingVerdict& r : c.readings) row.push_back(VerdictName(r.verdict));
    t.Row(row);
  }
  return "### Each claim under each reading\n\nThe claims above again, one column per reading "
         "of what the paper leaves open: \"Verdict\" is the table's (the plain runs: the default "
         "model over the whole design, as the plain column), each variant column judges the claim "
         "on that variant's runs "
         "alone (on the part of the design its spec lists), each ltm_mode column on the STM runs "
         "and that reading's LTM runs. \"not tested\" where a reading's runs cannot answer the "
         "claim (e.g. an arena it does not run).\n\n" +
         t.str();
}

}  // namespace

std::string ClaimsMarkdown(const std::vector<Claim>& claims, const ReportInput& input,
                           const std::vector<PaperComparison>& paper) {
  MarkdownTable t({"The paper's claim", "Criterion", "Ours", "Verdict", "By reading", "Rule"}, "-");
  for (const Claim& c : claims) {
    t.Row({c.paper, c.criterion, c.figure, "**" + VerdictName(c.verdict) + "**", ByReading(c),
           c.rule});
  }
  return Intro(claims, input) + t.str() + ReadingMatrix(claims) + PaperTable(paper);
}

std::string ClaimsJson(const std::vector<Claim>& claims, const ReportInput& input,
                       const std::vector<PaperComparison>& paper) {
  Json js;
  js["format"] = "bioforage-claims/2";
  const ReportInput plain = PlainRuns(input);
  js["runs"] = plain.runs.size();
  js["ended_early"] = plain.stopped_by_time;
  js["stalled"] = StallsJson(input);  // each run the stall detector ended (any reading), its cause
  int unspecialised = 0;
  for (const ReportRun& r : plain.runs) unspecialised += claims::Unspecialised(r.metrics);
  js["unspecialised"] = unspecialised;
  js["sources"] = input.sources;
  Json axes = Json::object();
  for (const ReadingAxis& a : ReadingAxes(input)) axes[a.axis] = a.values;
  js["reading_axes"] = axes;
  Json reading_runs = Json::array();
  for (const ReadingRuns& r : CountReadingRuns(input)) {
    reading_runs.push_back(
        {{"axis", r.axis}, {"value", r.value}, {"runs", r.runs}, {"ended_early", r.ended_early}});
  }
  js["reading_runs"] = reading_runs;
  Json list = Json::array();
  for (const Claim& c : claims) {
    Json readings = Json::object();
    for (const ReadingVerdict& r : c.readings) {
      readings[r.axis][r.value] = {{"verdict", VerdictName(r.verdict)}, {"figure", r.figure}};
    }
    list.push_back({{"id", c.id},
                    {"paper", c.paper},
                    {"criterion", c.criterion},
                    {"rule", c.rule},
                    {"figure", c.figure},
                    {"verdict", VerdictName(c.verdict)},
                    {"readings", readings},
                    {"values", c.values}});
  }
  js["claims"] = list;
  Json values = Json::array();
  for (const PaperComparison& p : paper) {
    values.push_back({{"id", p.id},
                      {"what", p.what},
                      {"source", p.source},
                      {"note", p.note},
                      {"paper", p.paper},
                      {"ours", claims::IntervalJson(p.ours)},
                      {"difference", claims::IntervalJson(p.difference)}});
  }
  js["paper_values"] = values;
  return js.dump(2) + "\n";
}

}  // namespace bioforage::report
