#include "app/report/report_json.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "app/report/stats.h"

namespace bioforage::report {
namespace {

using Json = nlohmann::ordered_json;
using Runs = std::vector<const RunMetrics*>;

// Mean and SEM curves of S(w) by window end.
void AddSpecialisation(const Runs& runs, Json* group) {
  int max_end = 0;
  for (const RunMetrics* m : runs) {
    if (!m->specialisation.empty()) {
      max_end = std::max(max_end, m->window + static_cast<int>(m->specialisation.size()) - 1);
    }
  }
  Json end = Json::array(), mean = Json::array(), sem = Json::array();
  for (int e = 1; e <= max_end; ++e) {
    const Stat s =
        Describe(Values(runs, [&](const RunMetrics& m) { return SpecialisationAt(m, e); }));
    if (s.n == 0) continue;
    end.push_back(e);
    mean.push_back(s.mean);
    sem.push_back(std::isfinite(s.sem) ? s.sem : 0.0);
  }
  (*group)["s_end"] = end;
  (*group)["s_mean"] = mean;
  (*group)["s_sem"] = sem;
}

// Mean and SEM curves of D(k) and of caste D by k.
void AddDiversity(const Runs& runs, Json* group) {
  int max_k = -1;
  for (const RunMetrics* m : runs)
    max_k = std::max(max_k, static_cast<int>(m->diversity.size()) - 1);
  Json k_values = Json::array(), d_mean = Json::array(), d_sem = Json::array();
  Json c_mean = Json::array(), c_sem = Json::array();
  for (int k = 0; k <= max_k; ++k) {
    const Stat d =
        Describe(Values(runs, [&](const RunMetrics& m) { return DiversityAt(m.diversity, k); }));
    const Stat c = Describe(
        Values(runs, [&](const RunMetrics& m) { return DiversityAt(m.caste_diversity, k); }));
    if (d.n == 0) continue;
    k_values.push_back(k);
    d_mean.push_back(d.mean);
    d_sem.push_back(std::isfinite(d.sem) ? d.sem : 0.0);
    c_mean.push_back(c.mean);
    c_sem.push_back(std::isfinite(c.sem) ? c.sem : 0.0);
  }
  (*group)["d_k"] = k_values;
  (*group)["d_mean"] = d_mean;
  (*group)["d_sem"] = d_sem;
  (*group)["caste_mean"] = c_mean;
  (*group)["caste_sem"] = c_sem;
}

Json Group(const std::string& cls, int robots, double alpha, const Runs& runs) {
  Json g;
  g["arena_class"] = cls;
  g["robots"] = robots;
  g["alpha"] = alpha;
  g["memory"] = MemoryLabel(alpha);
  g["runs"] = runs.size();
  Json space = Json::array(), rw = Json::array(), rise = Json::array();
  for (const RunMetrics* m : runs) {
    space.push_back(Improvement(m->space_first, m->space_last));  // NaN is written as null
    rw.push_back(Improvement(m->rw_time_first, m->rw_time_last));
    if (m->diversity_rise >= 0) rise.push_back(m->diversity_rise);
  }
  g["space_improvement"] = space;
  g["rw_improvement"] = rw;
  AddSpecialisation(runs, &g);
  AddDiversity(runs, &g);
  g["rise"] = rise;
  return g;
}

}  // namespace

std::string ReportJson(const ReportInput& input) {
  const Axes ax = MakeAxes(input);
  Json js;
  js["format"] = "bioforage-report-data/1";
  js["title"] = input.title;
  js["window"] = input.window;
  js["classes"] = ax.classes;
  js["robots"] = ax.robots;
  js["alphas"] = ax.alphas;
  js["memories"] = ax.memories;
  std::vector<double> all_alphas = ax.alphas;
  for (double m : ax.memories) {
    if (std::find(all_alphas.begin(), all_alphas.end(), m) == all_alphas.end()) {
      all_alphas.push_back(m);
    }
  }
  Json groups = Json::array();
  for (const std::string& cls : ax.classes) {
    for (int robots : ax.robots) {
      for (double alpha : all_alphas) {
        const auto runs = Select(input, [&](const RunMetrics& m) {
          return m.arena_class == cls && m.robots == robots && m.alpha == alpha;
        });
        groups.push_back(Group(cls, robots, alpha, runs));
      }
    }
  }
  js["groups"] = groups;
  return js.dump(2) + "\n";
}

}  // namespace bioforage::report
