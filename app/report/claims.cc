#include "app/report/claims.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "app/report/claims_rules.h"
#include "app/runs/format.h"
#include "app/runs/runs.h"

namespace bioforage::report {
namespace claims {

using campaign::Num;

bool IsStm(const RunMetrics& m) { return m.alpha >= 1.0; }

bool Unspecialised(const RunMetrics& m) {
  return m.has_telemetry && !m.diversity.empty() &&
         m.diversity.back() <= m.diversity.front() + 1e-12;
}

Runs Specialised(const Runs& runs, int* left_out) {
  Runs out;
  *left_out = 0;
  for (const RunMetrics* m : runs) {
    if (Unspecialised(*m)) {
      ++*left_out;
    } else {
      out.push_back(m);
    }
  }
  return out;
}

int ConvergedAt(const RunMetrics& m) {
  for (size_t j = 0; j < m.specialisation.size(); ++j) {
    if (m.specialisation[j] >= kConverged - 1e-12) return m.window + static_cast<int>(j);
  }
  return -1;
}

std::vector<double> ConvergenceTimes(const Runs& runs) {
  std::vector<double> v;
  for (const RunMetrics* m : runs) {
    const int at = ConvergedAt(*m);
    v.push_back(at >= 0 ? at : m->cycles + 1);
  }
  return v;
}

int RwTimeSettledAt(const RunMetrics& m) {
  return SettledAt(m.rw_times, metrics::kSolutionWindow, kRwBand);
}

std::string Share(int k, size_t n) {
  if (n == 0) return "no runs";
  const Interval i = ShareInterval(k, n);
  return std::to_string(k) + "/" + std::to_string(n) + " (" +
         WithInterval({100.0 * i.estimate, 100.0 * i.lo, 100.0 * i.hi}, 0, " %") + ")";
}

Json IntervalJson(const Interval& i) {
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  return {{"estimate", num(i.estimate)}, {"lo", num(i.lo)}, {"hi", num(i.hi)}};
}

std::vector<double> LtmAlphas(const Axes& ax) {
  std::vector<double> out;
  for (const Memory& m : ax.alphas) {
    if (m.alpha < 1.0 && std::find(out.begin(), out.end(), m.alpha) == out.end()) {
      out.push_back(m.alpha);
    }
  }
  return out;
}

bool HasAlpha(const RunMetrics& m, double alpha) { return m.alpha == alpha; }

Claim& AddLtmClaim(ClaimContext& x, const std::string& stem, double alpha, const std::string& paper,
                   const std::string& criterion, const std::string& rule) {
  const std::string label = MemoryLabel(alpha);
  return x.Add(stem + "/a" + campaign::FormatAlpha(alpha), paper + " -- " + label,
               criterion + label + " (every LTM reading pooled; the readings split them)", rule);
}

std::string Listing(const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  for (const auto& [name, v] : values) out += (out.empty() ? "" : ", ") + name + " " + v;
  return out.empty() ? "no runs" : out;
}

Verdict FullSomeNone(int full, int some, int tested) {
  if (tested == 0) return Verdict::kNotTested;
  if (full == tested) return Verdict::kAgrees;
  return some > 0 ? Verdict::kPartly : Verdict::kNo;
}

Verdict AllSomeNone(int holds, int tested) { return FullSomeNone(holds, holds, tested); }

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

std::vector<ReadingAxis> ReadingAxes(const ReportInput& input) {
  std::set<std::string> variants;
  std::set<int> modes;
  for (const ReportRun& r : input.runs) {
    variants.insert(r.variant);
    if (r.metrics.alpha < 1.0) modes.insert(r.metrics.ltm_mode);
  }
  std::vector<ReadingAxis> out;
  if (variants.size() >= 2) out.push_back({"variant", {variants.begin(), variants.end()}});
  if (modes.size() >= 2) {
    ReadingAxis ltm{"ltm_mode", {}};
    for (int mode : modes) ltm.values.push_back(LtmModeName(mode));
    out.push_back(std::move(ltm));
  }
  return out;
}

ReportInput UnderReading(const ReportInput& input, const std::string& axis,
                         const std::string& value) {
  ReportInput out = input;
  out.runs.clear();
  out.stopped_by_time = 0;
  for (const ReportRun& r : input.runs) {
    const RunMetrics& m = r.metrics;
    const bool keep = axis == "variant" ? r.variant == value
                                        : axis == "ltm_mode" &&
                                              (m.alpha >= 1.0 || LtmModeName(m.ltm_mode) == value);
    if (!keep) continue;
    out.runs.push_back(r);
    if (m.cycles < m.cycles_requested) ++out.stopped_by_time;
  }
  return out;
}

std::vector<Claim> EvaluateClaimsOnce(const ReportInput& input) {
  claims::ClaimContext x(input);
  claims::SolutionClaims(x);
  claims::TrendClaims(x);
  claims::GroupClaims(x);
  return std::move(x.claims);
}

ReportInput PlainRuns(const ReportInput& input) {
  bool plain = false;
  bool other = false;
  for (const ReportRun& r : input.runs) (r.variant.empty() ? plain : other) = true;
  return plain && other ? UnderReading(input, "variant", "") : input;
}

namespace {

// The runs a reading judges: a variant over its own runs (any LTM reading), an LTM reading over
// the plain runs only (`plain` is PlainRuns(input)).
ReportInput RunsOfReading(const ReportInput& input, const ReportInput& plain,
                          const std::string& axis, const std::string& value) {
  return UnderReading(axis == "variant" ? input : plain, axis, value);
}

}  // namespace

std::vector<ReadingRuns> CountReadingRuns(const ReportInput& input) {
  std::vector<ReadingRuns> out;
  const ReportInput plain = PlainRuns(input);
  for (const ReadingAxis& axis : ReadingAxes(input)) {
    for (const std::string& value : axis.values) {
      const ReportInput under = RunsOfReading(input, plain, axis.axis, value);
      out.push_back({axis.axis, value, static_cast<int>(under.runs.size()), under.stopped_by_time});
    }
  }
  return out;
}

std::vector<Claim> EvaluateClaims(const ReportInput& input) {
  const ReportInput plain = PlainRuns(input);
  std::vector<Claim> out = EvaluateClaimsOnce(plain);
  for (const ReadingAxis& axis : ReadingAxes(input)) {
    for (const std::string& value : axis.values) {
      const std::vector<Claim> under =
          EvaluateClaimsOnce(RunsOfReading(input, plain, axis.axis, value));
      std::map<std::string, const Claim*> by_id;
      for (const Claim& c : under) by_id[c.id] = &c;
      for (Claim& c : out) {
        const auto it = by_id.find(c.id);
        ReadingVerdict r{axis.axis, value, Verdict::kNotTested, "no runs under this reading"};
        if (it != by_id.end()) {
          r.verdict = it->second->verdict;
          r.figure = it->second->figure;
        }
        c.readings.push_back(std::move(r));
      }
    }
  }
  return out;
}

}  // namespace bioforage::report
