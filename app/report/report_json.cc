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
  Json r_mean = Json::array(), r_sem = Json::array();
  for (int e = 1; e <= max_end; ++e) {
    const Stat s =
        Describe(Values(runs, [&](const RunMetrics& m) { return SpecialisationAt(m, e); }));
    if (s.n == 0) continue;
    const Stat r = Describe(
        Values(runs, [&](const RunMetrics& m) { return RetrievalSpecialisationAt(m, e); }));
    end.push_back(e);
    mean.push_back(s.mean);
    sem.push_back(std::isfinite(s.sem) ? s.sem : 0.0);
    r_mean.push_back(r.mean);
    r_sem.push_back(std::isfinite(r.sem) ? r.sem : 0.0);
  }
  (*group)["s_end"] = end;
  (*group)["s_mean"] = mean;
  (*group)["s_sem"] = sem;
  (*group)["s_retrieval_mean"] = r_mean;  // the single-retrieval count of eq. 6
  (*group)["s_retrieval_sem"] = r_sem;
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

Json Group(const std::string& cls, int robots, const Memory& memory, const Runs& runs) {
  Json g;
  g["arena_class"] = cls;
  g["robots"] = robots;
  g["alpha"] = memory.alpha;
  g["ltm_mode"] = memory.ltm_mode;
  g["memory"] = MemoryLabel(memory);
  g["runs"] = runs.size();
  Json space = Json::array(), rw = Json::array(), rise = Json::array();
  for (const RunMetrics* m : runs) {
    space.push_back(Improvement(m->space_first, m->space_last));  // NaN is written as null
    rw.push_back(Improvement(m->rw_time_first, m->rw_time_last));
    if (m->diversity_rise >= 0) rise.push_back(m->diversity_rise);
  }
  g["space_improvement"] = space;
  g["rw_improvement"] = rw;
  // Fig. 3's bars: mean +- SEM over the runs, the markdown table's numbers (MeanSem).
  const auto bar = [&](const std::string& key, double RunMetrics::*first,
                       double RunMetrics::*last) {
    const Stat st =
        Describe(Values(runs, [&](const RunMetrics& m) { return Improvement(m.*first, m.*last); }));
    g[key + "_mean"] = st.mean;  // NaN (no runs) is written as null
    g[key + "_sem"] = std::isfinite(st.sem) ? st.sem : 0.0;
  };
  bar("space_improvement", &RunMetrics::space_first, &RunMetrics::space_last);
  bar("rw_improvement", &RunMetrics::rw_time_first, &RunMetrics::rw_time_last);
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
  // The memories by their labels (each group's "memory"): those with S(w) curves, and those
  // Table 5 and Fig. 4 compare.
  Json alphas = Json::array(), memories = Json::array();
  for (const Memory& m : ax.alphas) alphas.push_back(MemoryLabel(m));
  for (const Memory& m : ax.memories) memories.push_back(MemoryLabel(m));
  js["alphas"] = alphas;
  js["memories"] = memories;
  std::vector<Memory> all = ax.alphas;
  for (const Memory& m : ax.memories) {
    if (std::find(all.begin(), all.end(), m) == all.end()) all.push_back(m);
  }
  Json groups = Json::array();
  for (const std::string& cls : ax.classes) {
    for (int robots : ax.robots) {
      for (const Memory& memory : all) {
        const auto runs = Select(input, [&](const RunMetrics& m) {
          return m.arena_class == cls && m.robots == robots && MemoryOf(m) == memory;
        });
        groups.push_back(Group(cls, robots, memory, runs));
      }
    }
  }
  js["groups"] = groups;
  return js.dump(2) + "\n";
}

}  // namespace bioforage::report
