#include "app/report/controllers.h"

#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "app/report/faults.h"
#include "app/report/stats.h"
#include "core/util/atomic_file.h"

namespace bioforage::report {
namespace {

using Key = std::pair<std::string, int>;  // controller label, robots

// Per run: mean colours per robot, share of specialists (one colour), share idle (none).
std::tuple<double, double, double> Division(const RunMetrics& m) {
  if (m.solution.empty()) return {NAN, NAN, NAN};
  double colours = 0, one = 0, none = 0;
  for (const std::set<int>& s : m.solution) {
    colours += static_cast<double>(s.size());
    one += s.size() == 1;
    none += s.empty();
  }
  const double n = static_cast<double>(m.solution.size());
  return {colours / n, one / n, none / n};
}

double Last(const std::vector<double>& v) { return v.empty() ? NAN : v.back(); }

std::string Mean(const std::vector<double>& v, int precision) {
  return WithInterval(Bootstrap(v, MeanOf), precision);
}

std::string Row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const std::string& c : cells) out += " " + c + " |";
  return out + "\n";
}

std::string MeasuresTable(const std::map<Key, std::vector<const ReportRun*>>& groups) {
  std::string out =
      Row({"controller", "robots", "runs", "all Rw", "colours per robot", "specialists", "idle",
           "S(w), last window", "D(k), end", "Rw time early -> late, s", "space early -> late"});
  out += Row(std::vector<std::string>(11, "---"));
  for (const auto& [key, runs] : groups) {
    std::vector<double> all, colours, one, none, s, d, t0, t1, x0, x1;
    for (const ReportRun* r : runs) {
      const RunMetrics& m = r->metrics;
      all.push_back(m.cycles >= m.cycles_requested ? 1.0 : 0.0);
      const auto [c, o, z] = Division(m);
      colours.push_back(c);
      one.push_back(o);
      none.push_back(z);
      s.push_back(Last(m.specialisation));
      d.push_back(Last(m.diversity));
      t0.push_back(m.rw_time_first);
      t1.push_back(m.rw_time_last);
      x0.push_back(m.space_first);
      x1.push_back(m.space_last);
    }
    out += Row({key.first, std::to_string(key.second), std::to_string(runs.size()), Mean(all, 2),
                Mean(colours, 2), Mean(one, 2), Mean(none, 2), Mean(s, 2), Mean(d, 2),
                Mean(t0, 1) + " -> " + Mean(t1, 1), Mean(x0, 2) + " -> " + Mean(x1, 2)});
  }
  return out;
}

// The recovery table over the fault runs of both lists.
std::string RecoveryTable(const ReportInput& input,
                          const std::map<std::string, std::string>& label) {
  ReportInput both = input;
  both.runs.insert(both.runs.end(), input.other_controllers.begin(), input.other_controllers.end());
  std::map<Key, std::vector<FaultRun>> groups;
  for (FaultRun& f : AnalyseFaults(both)) {
    if (f.fault_cycle <= 0) continue;
    groups[{label.at(f.id), f.robots}].push_back(std::move(f));
  }
  if (groups.empty()) return "";
  std::string out =
      "\n**Recovery after the loss of a robot** (the runs with a fault; app/report/faults.h has "
      "each measure):\n\n" +
      Row({"controller", "robots", "runs", "all Rw", "Rw done", "recovered", "adopted",
           "cycles to adopt", "Rw time before, s", "Rw time after, s"});
  out += Row(std::vector<std::string>(10, "---"));
  for (const auto& [key, runs] : groups) {
    std::vector<double> all, done, recovered, adopted, cycles, before, after;
    for (const FaultRun& f : runs) {
      all.push_back(f.stalled ? 0.0 : 1.0);
      done.push_back(f.cycles);
      recovered.push_back(f.recovered ? 1.0 : 0.0);
      adopted.push_back(f.adopted_cycle > 0 ? 1.0 : 0.0);
      cycles.push_back(f.adopted_cycle > 0 ? f.adopted_cycle - f.fault_cycle : NAN);
      before.push_back(f.before);
      after.push_back(f.adopted_cycle > 0 ? f.after : NAN);
    }
    out += Row({key.first, std::to_string(key.second), std::to_string(runs.size()), Mean(all, 2),
                Mean(done, 1), Mean(recovered, 2), Mean(adopted, 2), Mean(cycles, 1),
                Mean(before, 1), Mean(after, 1)});
  }
  return out;
}

}  // namespace

std::string ControllerLabel(const ReportRun& run) {
  std::string label = !run.controller.empty() ? run.controller
                      : run.team.empty()      ? "spiking"
                                              : run.team;
  if (!run.variant.empty()) label += " + " + run.variant;
  return label;
}

std::string ControllersMarkdown(const ReportInput& input) {
  std::map<Key, std::vector<const ReportRun*>> groups;
  std::map<std::string, std::string> label;
  for (const auto* list : {&input.runs, &input.other_controllers}) {
    for (const ReportRun& r : *list) {
      label[r.id] = ControllerLabel(r);
      // A run with a fault is the recovery table's, not the measures'.
      if (r.fault.empty() || r.fault == "none")
        groups[{label[r.id], r.metrics.robots}].push_back(&r);
    }
  }
  std::set<std::string> controllers;
  for (const ReportRun& r : input.runs) controllers.insert(r.controller + "|" + r.team);
  for (const ReportRun& r : input.other_controllers)
    controllers.insert(r.controller + "|" + r.team);
  if (controllers.size() < 2) return "";
  return "## Controllers\n\n"
         "Each controller of the campaign (its controller axis, docs/controllers.md) side by side; "
         "a variant's runs are their own rows. Means over runs with 95 % bootstrap intervals; the "
         "solution is the held-out last w cycles' (docs/model.md, \"The metrics\"); thresholds "
         "read on the g_a V_th scale for every controller (docs/model.md, \"The "
         "response-threshold controller\").\n\n" +
         MeasuresTable(groups) + RecoveryTable(input, label) + "\n";
}

std::string ControllersSection(const ReportInput& input, const std::string& out_dir) {
  const std::string md = ControllersMarkdown(input);
  if (!md.empty()) WriteFileAtomically(out_dir + "/controllers.md", md);
  return md;
}

}  // namespace bioforage::report
