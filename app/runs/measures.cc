#include "app/runs/measures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "app/runs/format.h"
#include "app/runs/runs.h"
#include "core/colours.h"
#include "core/config.h"

namespace bioforage::campaign {
namespace {

// "BY = 1.98, BR = 2.49, ...": the distance between every two targets.
std::string TargetDistances(const config::Experiment& c) {
  std::string distances;
  for (int i = 0; i < c.target_size(); ++i) {
    for (int j = i + 1; j < c.target_size(); ++j) {
      const auto& a = c.target(i);
      const auto& b = c.target(j);
      if (a.colour() < 1 || a.colour() > kNumColours || b.colour() < 1 ||
          b.colour() > kNumColours) {
        continue;
      }
      if (!distances.empty()) distances += ", ";
      distances +=
          std::string(1, Letter(a.colour())) + Letter(b.colour()) + " = " +
          Num(std::hypot(a.position().x() - b.position().x(), a.position().y() - b.position().y()),
              2);
    }
  }
  return distances;
}

// D(k), caste D and the learned sets, from the telemetry (metrics::DiversityOverCycles).
void AddDiversity(const RunRecord& record, RunMetrics* m) {
  const config::Experiment& c = record.config;
  const size_t robots = static_cast<size_t>(std::max(m->robots, 0));
  std::vector<int> arena_colours;
  for (const config::Target& t : c.target()) arena_colours.push_back(t.colour());
  std::vector<std::vector<int>> colours(robots, arena_colours);
  std::vector<size_t> neurons(robots);
  for (size_t r = 0; r < robots; ++r) {
    if (r < record.telemetry_colours.size() && !record.telemetry_colours[r].empty()) {
      colours[r] = record.telemetry_colours[r];
    }
    neurons[r] = colours[r].size();
  }
  const metrics::DiversitySeries d = metrics::DiversityOverCycles(
      record.telemetry, neurons, c.brain().vth_initial(), c.brain().i_ina());
  m->diversity = d.diversity;
  m->caste_diversity = d.caste_diversity;
  m->diversity_rise = d.rise;
  m->caste_diversity_rise = d.caste_rise;
  m->has_telemetry = d.has_telemetry;
  m->learned_entropy =
      metrics::SocialEntropy(metrics::ActiveSets(colours, d.last, c.brain().i_ina()));
  m->lowest_threshold_first_window = std::nan("");
  for (size_t k = 0; k < record.telemetry.size(); ++k) {
    float lowest = std::numeric_limits<float>::infinity();
    for (const std::vector<float>& robot : record.telemetry[k]) {
      for (float v : robot) lowest = std::min(lowest, v);
    }
    if (!std::isfinite(lowest)) continue;  // no robot's telemetry for this cycle
    if (static_cast<int>(k) + 1 == m->window) m->lowest_threshold_first_window = lowest;
    if (m->first_below_ina < 0 && lowest < c.brain().i_ina()) {
      m->first_below_ina = static_cast<int>(k) + 1;
    }
  }
  m->learned_colours = std::move(colours);
  m->learned_thresholds = d.last;
}

}  // namespace

RunMetrics AnalyseRun(const RunRecord& record, int window) {
  RunMetrics m;
  const config::Experiment& c = record.config;
  m.arena = c.arena().name();
  m.arena_class = c.arena().arena_class();
  m.robots = c.robots();
  m.sequence = c.sequence();
  try {
    const auto seq = ParseSequence(c.sequence());
    m.sequence = NormalisedSequence(seq);
    for (config::Colour col : seq) m.sequence_colours.push_back(col);
  } catch (const std::invalid_argument&) {
  }
  m.alpha = c.brain().alpha();
  m.seed = c.seed();
  m.cycles_requested = c.cycles();
  const size_t n = record.cycles.size();
  m.cycles = static_cast<int>(n);
  m.complete = IsComplete(record) && n > 0;
  m.ltm_mode = c.brain().ltm_mode();
  window = std::max(window, 1);
  metrics::RunSpecialisation s = metrics::SpecialisationOfRun(record.cycles, m.robots, window);
  m.window = s.window;
  m.solution = std::move(s.solution);
  m.solution_string = metrics::SolutionString(m.solution, m.sequence_colours);
  m.specialisation = std::move(s.cycles);
  m.specialisation_retrievals = std::move(s.retrievals);
  m.solution_entropy = metrics::SocialEntropy(m.solution);

  std::vector<double> space;
  for (const metrics::CycleRecord& cycle : record.cycles) {
    m.rw_times.push_back(cycle.rw_time_s);
    space.push_back(cycle.space);
  }
  const metrics::EarlyLate rw = metrics::EarlyLateOf(m.rw_times, window);
  const metrics::EarlyLate sp = metrics::EarlyLateOf(space, window);
  m.early_window = rw.window;
  m.rw_time_first = rw.early;
  m.rw_time_last = rw.late;
  m.space_first = sp.early;
  m.space_last = sp.late;
  AddDiversity(record, &m);
  m.target_distances = TargetDistances(c);
  return m;
}

}  // namespace bioforage::campaign
