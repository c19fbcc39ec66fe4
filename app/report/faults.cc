#include "app/report/faults.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>

#include "app/report/markdown.h"
#include "app/report/plots.h"
#include "app/report/stats.h"
#include "app/runs/format.h"
#include "app/runs/records.h"
#include "app/runs/runs.h"
#include "core/colours.h"
#include "core/config.h"
#include "core/faults.h"
#include "core/metrics.h"
#include "core/util/atomic_file.h"

namespace bioforage::report {
namespace {

namespace fs = std::filesystem;

// The late Rw time of a run had it ended after Rw `cycles` (clipped to the run): the one rule of
// early and late (metrics::EarlyLate, the mean of the last min(w, cycles / 2)); NaN for none.
double LateRwTime(const std::vector<double>& rw, int cycles) {
  const size_t n = std::min(rw.size(), static_cast<size_t>(std::max(cycles, 0)));
  return metrics::EarlyLateOf(std::vector<double>(rw.begin(), rw.begin() + n)).late;
}

// Mean Rw time of cycles first .. last (1-based, clipped to the run); NaN for none.
double StretchRwTime(const std::vector<double>& rw, int first, int last) {
  const size_t a = static_cast<size_t>(std::max(first, 1) - 1);
  const size_t b = std::min(rw.size(), static_cast<size_t>(std::max(last, 0)));
  return a < b ? Describe(std::vector<double>(rw.begin() + a, rw.begin() + b)).mean : NAN;
}

// The threshold of `colour` for `robot` after Rw `cycle`, from its latest telemetry at or
// before that Rw (a sample can be missing, e.g. of an agent killed just after the Rw); NaN
// without any.
double Threshold(const campaign::RunRecord& rec, int cycle, int robot, int colour) {
  cycle = std::min(cycle, static_cast<int>(rec.telemetry.size()));
  while (cycle >= 1 && rec.telemetry[cycle - 1][robot].empty()) --cycle;
  if (cycle < 1) return NAN;
  const std::vector<float>& v = rec.telemetry[cycle - 1][robot];
  const std::vector<int>& colours = rec.telemetry_colours[robot];
  for (size_t i = 0; i < colours.size() && i < v.size(); ++i) {
    if (colours[i] == colour) return v[i];
  }
  return NAN;
}

// The schedule's first kill of an agent at a cycle (the events of `--kill-agent ID@K`, else of the
// schedule: "kill agent-2 @cycle 40", "kill agent-specialist-Y @cycle 40"), parsed as the launcher
// does; nullopt if there is none or the text does not parse.
std::optional<faults::Event> FirstKill(const std::string& kill_agent, const std::string& spec) {
  std::vector<faults::Event> events;
  try {
    events = kill_agent.empty() ? faults::ParseSchedule(spec, "faults")
                                : std::vector{faults::ParseKillAgent(kill_agent, "kill_agent")};
  } catch (const faults::FaultSpecError&) {
    return std::nullopt;
  }
  for (const faults::Event& e : events) {
    const bool agent = e.target.kind != faults::Target::Kind::kWorld &&
                       e.target.kind != faults::Target::Kind::kSupervisor;
    if (e.action == faults::Action::kKill && e.trigger == faults::Trigger::kCycle && agent) {
      return e;
    }
  }
  return std::nullopt;
}

// K and the killed robot of the run's first kill; the killed robot -1 if it cannot be told.
std::pair<int, int> ParseKill(const std::string& kill_agent, const std::string& spec,
                              const campaign::RunRecord& rec) {
  const std::optional<faults::Event> kill = FirstKill(kill_agent, spec);
  if (!kill) return {0, -1};
  const int cycle = static_cast<int>(std::min<int64_t>(kill->at, 1 << 30));
  switch (kill->target.kind) {
    case faults::Target::Kind::kAgent:
      return {cycle, kill->target.agent};
    case faults::Target::Kind::kAgentSpecialist: {
      int best = -1;
      double best_v = -1;
      for (int r = 0; r < rec.config.robots(); ++r) {
        const double v = Threshold(rec, cycle, r, kill->target.colour);
        if (v > best_v) best_v = v, best = r;
      }
      return {cycle, best};
    }
    default:
      return {cycle, -1};
  }
}

// The fault as it happened: the first robot the record shows gone after the start is the killed
// one, and the Rw cycles recorded before that are K (the launcher kills once it has seen Rw K,
// and a fast colony may complete one or two more first). A later return of that robot marks a
// restart. Without a recorded death the schedule's K and robot stay.
void KillFromLiveness(const campaign::RunRecord& rec, FaultRun* f) {
  if (f->fault_cycle <= 0) return;
  for (const campaign::RunRecord::Liveness& l : rec.liveness) {
    if (f->restarted) break;
    if (!l.alive && l.cycles_done > 0 && !f->dead_seen) {
      f->killed = l.robot;
      f->fault_cycle = l.cycles_done;
      f->dead_seen = true;
    } else if (l.alive && f->dead_seen && l.robot == f->killed) {
      f->restarted = true;
    }
  }
}

// Every orphaned colour attracts a live robot other than `killed` after Rw k.
bool Adopted(const campaign::RunRecord& rec, const FaultRun& f, int k) {
  const double i_ina = rec.config.brain().i_ina();
  for (int c : f.orphaned) {
    bool held = false;
    for (int r = 0; r < rec.config.robots() && !held; ++r) {
      if (r != f.killed) held = Threshold(rec, k, r, c) >= i_ina;
    }
    if (!held) return false;
  }
  return true;
}

void MeasureFault(const campaign::RunRecord& rec, FaultRun* f) {
  const int K = f->fault_cycle;
  const double i_ina = rec.config.brain().i_ina();
  if (f->killed >= 0) {
    for (int c : ParseSequence(rec.config.sequence())) {
      if (!(Threshold(rec, K, f->killed, c) >= i_ina)) continue;
      bool other = false;
      for (int r = 0; r < rec.config.robots(); ++r) {
        if (r != f->killed && Threshold(rec, K, r, c) >= i_ina) other = true;
      }
      if (!other) f->orphaned.push_back(c);
    }
  }
  f->before = LateRwTime(f->rw_time_s, K);
  // The first Rw completed by the survivors alone: a cycle in progress when the agent died may
  // still hold the dead robot's retrieval.
  for (int k = K + 1; k <= f->cycles && !f->recovered; ++k) {
    const std::vector<int>& who = rec.cycles[k - 1].retrievers;
    f->resume_s += f->rw_time_s[k - 1];
    f->recovered = std::find(who.begin(), who.end(), f->killed) == who.end() || f->restarted;
  }
  if (!f->recovered) f->resume_s = 0.0;
  for (int k = K + 1; k <= f->cycles && f->adopted_cycle < 0; ++k) {
    if (Adopted(rec, *f, k)) f->adopted_cycle = k;
  }
  double t = 0.0;
  for (int k = K + 1; k <= f->adopted_cycle; ++k) t += f->rw_time_s[k - 1];
  f->adopted_s = t;
  const int during_end = f->adopted_cycle > 0 ? f->adopted_cycle : f->cycles;
  f->during = StretchRwTime(f->rw_time_s, K + 1, during_end);
  const int late_window = metrics::EarlyLateWindow(static_cast<size_t>(std::max(f->cycles, 0)));
  f->after = f->adopted_cycle > 0 && f->cycles - f->adopted_cycle >= late_window
                 ? LateRwTime(f->rw_time_s, f->cycles)
                 : NAN;
  if (f->restarted && !f->orphaned.empty()) {
    f->taken_back = true;
    for (int c : f->orphaned) {
      const double own = Threshold(rec, f->cycles, f->killed, c);
      for (int r = 0; r < rec.config.robots(); ++r) {
        if (r != f->killed && Threshold(rec, f->cycles, r, c) >= std::max(own, i_ina)) {
          f->taken_back = false;
        }
      }
      if (!(own >= i_ina)) f->taken_back = false;
    }
  }
}

// Sets same_events of every variant's run without a fault that has a plain twin.
void CompareWithPlain(std::vector<FaultRun>* runs) {
  auto twin = [](const FaultRun& a, const FaultRun& b) {
    return a.arena == b.arena && a.robots == b.robots && a.alpha == b.alpha && a.seed == b.seed &&
           a.fault_cycle == 0 && b.fault_cycle == 0 && a.fault == b.fault;
  };
  for (FaultRun& f : *runs) {
    if (f.variant.empty() || f.fault_cycle > 0) continue;
    for (const FaultRun& p : *runs) {
      if (!p.variant.empty() || !twin(f, p)) continue;
      try {
        f.same_events =
            ReadFileOrThrow(f.dir + "/events.csv") == ReadFileOrThrow(p.dir + "/events.csv");
      } catch (const std::exception&) {
        f.same_events = -1;
      }
    }
  }
}

// Sets survivors_late of every run with a fault: the mean late Rw time of the plain runs
// without a fault of the same arena and alpha with one robot fewer (NaN if there are none).
void SetSurvivorsLate(std::vector<FaultRun>* runs) {
  for (FaultRun& f : *runs) {
    if (f.fault_cycle <= 0) continue;
    std::vector<double> late;
    for (const FaultRun& p : *runs) {
      if (p.variant.empty() && p.fault_cycle == 0 && p.arena == f.arena && p.alpha == f.alpha &&
          p.robots == f.robots - 1) {
        late.push_back(LateRwTime(p.rw_time_s, p.cycles));
      }
    }
    f.survivors_late = late.empty() ? NAN : Describe(late).mean;
  }
}

std::string Letters(const std::vector<int>& colours) {
  std::string s;
  for (int c : colours) s += Letter(c);
  return s.empty() ? "-" : s;
}

std::string Num(double v, int precision) {
  return std::isfinite(v) ? campaign::Num(v, precision) : "-";
}

// mean ± sd of the finite values, "-" for none.
std::string MeanSd(const std::vector<double>& v, int precision) {
  const Stat s = Describe(v);
  if (s.n == 0) return "-";
  if (s.n == 1) return Num(s.mean, precision);
  double ss = 0.0;
  for (double x : v) {
    if (std::isfinite(x)) ss += (x - s.mean) * (x - s.mean);
  }
  return Num(s.mean, precision) + " ± " + Num(std::sqrt(ss / (s.n - 1)), precision);
}

std::string Mechanism(const FaultRun& f) {
  std::string m = f.alpha == 1.0 ? "STM" : "STM + LTM (α = " + campaign::FormatAlpha(f.alpha) + ")";
  if (!f.variant.empty()) m += ", " + f.variant;
  return m;
}

using GroupKey = std::tuple<std::string, int, std::string, std::string>;  // arena, robots, ...

// f(run) for each member.
template <typename F>
std::vector<double> Each(const std::vector<const FaultRun*>& members, F f) {
  std::vector<double> v;
  for (const FaultRun* r : members) v.push_back(f(*r));
  return v;
}

// The measure cells of one group of the recovery table (see the header for each measure).
std::vector<std::string> GroupCells(const std::vector<const FaultRun*>& members) {
  int recovered = 0, faulted = 0, restarted = 0, back = 0, compared = 0, same = 0;
  std::map<std::string, int> solutions;
  for (const FaultRun* r : members) {
    faulted += r->fault_cycle > 0;
    recovered += r->fault_cycle > 0 && r->recovered;
    restarted += r->restarted;
    back += r->taken_back;
    compared += r->same_events >= 0;
    same += r->same_events == 1;
    ++solutions[r->solution];
  }
  std::string sols;
  for (const auto& [s, n] : solutions) {
    sols += (sols.empty() ? "" : "; ") + s + " ×" + std::to_string(n);
  }
  const bool has_fault = faulted > 0;
  auto only = [&](std::string s) { return has_fault ? s : std::string("-"); };
  auto late = [](const FaultRun& r) {
    return r.fault_cycle > 0 ? r.after : LateRwTime(r.rw_time_s, r.cycles);
  };
  return {
      std::to_string(members.size()),
      only(std::to_string(recovered) + "/" + std::to_string(faulted)),
      only(MeanSd(Each(members, [](const FaultRun& r) { return r.recovered ? r.resume_s : NAN; }),
                  1)),
      only(MeanSd(Each(members,
                       [](const FaultRun& r) {
                         return r.adopted_cycle > 0 ? double(r.adopted_cycle - r.fault_cycle) : NAN;
                       }),
                  1)),
      only(MeanSd(
          Each(members, [](const FaultRun& r) { return r.adopted_cycle > 0 ? r.adopted_s : NAN; }),
          0)),
      only(MeanSd(Each(members, [](const FaultRun& r) { return r.before; }), 1)),
      only(MeanSd(Each(members, [](const FaultRun& r) { return r.during; }), 1)),
      MeanSd(Each(members, late), 1),
      only(MeanSd(Each(members, [](const FaultRun& r) { return r.before / r.after; }), 2)),
      only(MeanSd(Each(members, [](const FaultRun& r) { return r.survivors_late / r.after; }), 2)),
      restarted > 0 ? std::to_string(back) + "/" + std::to_string(restarted) : "-",
      MeanSd(Each(members, [](const FaultRun& r) { return r.rise >= 0 ? double(r.rise) : NAN; }),
             1),
      compared > 0 ? std::to_string(same) + "/" + std::to_string(compared) : "-",
      sols};
}

// One row per run with a fault.
std::string PerRunTable(const std::vector<FaultRun>& runs) {
  MarkdownTable t({"run", "K", "killed", "orphaned", "end", "cycles", "Rw resumes (s)",
                   "adopted at", "taken back"},
                  "-");
  for (const FaultRun& f : runs) {
    if (f.fault_cycle <= 0) continue;
    t.Row({f.id, std::to_string(f.fault_cycle), f.killed >= 0 ? std::to_string(f.killed) : "-",
           Letters(f.orphaned), f.stalled ? "stalled" : "cycles done", std::to_string(f.cycles),
           f.recovered ? Num(f.resume_s, 1) : "never",
           f.adopted_cycle > 0 ? "Rw " + std::to_string(f.adopted_cycle) : "never",
           f.restarted ? (f.taken_back ? "yes" : "no") : "-"});
  }
  return t.str();
}

// The longest Rw time of the runs without a fault, the bound a starvation time T_s must exceed
// for hunger never to act without a fault.
std::string LongestFaultFreeRwTime(const std::vector<FaultRun>& runs) {
  double longest = 0.0;
  std::string where;
  int cycle = 0;
  for (const FaultRun& f : runs) {
    if (f.fault_cycle > 0) continue;
    for (size_t k = 0; k < f.rw_time_s.size(); ++k) {
      if (f.rw_time_s[k] > longest) {
        longest = f.rw_time_s[k];
        where = f.id;
        cycle = static_cast<int>(k) + 1;
      }
    }
  }
  if (where.empty()) return "";
  return "The longest Rw time of the runs without a fault: " + Num(longest, 1) + " s (" + where +
         ", cycle " + std::to_string(cycle) + ").\n\n";
}

}  // namespace

std::vector<FaultRun> AnalyseFaults(const ReportInput& input) {
  std::vector<FaultRun> out;
  for (const ReportRun& run : input.runs) {
    const fs::path axes_path = fs::path(run.dir) / "axes.json";
    if (!campaign::IsFile(axes_path)) continue;
    nlohmann::json axes;
    try {
      axes = nlohmann::json::parse(ReadFileOrThrow(axes_path.string()));
    } catch (const std::exception&) {
      continue;
    }
    FaultRun f;
    f.id = run.id;
    f.variant = axes.value("variant", "");
    f.fault = axes.value("fault", "");
    f.faults = axes.value("faults", "");
    f.kill_agent = axes.value("kill_agent", "");
    if (f.variant.empty() && f.fault.empty()) continue;
    const campaign::RunRecord rec =
        campaign::ReadRunRecord((fs::path(run.dir) / "run.pb").string());
    const RunMetrics& m = run.metrics;
    f.arena = m.arena;
    f.robots = m.robots;
    f.alpha = m.alpha;
    f.seed = m.seed;
    f.hunger = rec.config.brain().hunger_after_s() > 0;
    f.cycles = static_cast<int>(rec.cycles.size());
    f.stalled = rec.end_status == metrics::RunStatus::kStalled;
    f.rise = m.diversity_rise;
    f.solution = m.solution_string;
    for (const metrics::CycleRecord& c : rec.cycles) f.rw_time_s.push_back(c.rw_time_s);
    std::tie(f.fault_cycle, f.killed) = ParseKill(f.kill_agent, f.faults, rec);
    KillFromLiveness(rec, &f);
    if (f.fault_cycle > 0 && f.fault_cycle <= f.cycles) MeasureFault(rec, &f);
    f.dir = run.dir;
    out.push_back(std::move(f));
  }
  CompareWithPlain(&out);
  SetSurvivorsLate(&out);
  return out;
}

std::string FaultsMarkdown(const std::vector<FaultRun>& runs, const std::string& figure,
                           const std::string& plot_error) {
  if (runs.empty()) return "";
  std::map<GroupKey, std::vector<const FaultRun*>> groups;
  std::map<std::string, std::string> schedules;
  for (const FaultRun& f : runs) {
    groups[{f.arena, f.robots, f.fault.empty() ? "none" : f.fault, Mechanism(f)}].push_back(&f);
    schedules[f.fault.empty() ? "none" : f.fault] =
        !f.faults.empty()       ? "--faults \"" + f.faults + "\""
        : !f.kill_agent.empty() ? "--kill-agent " + f.kill_agent
                                : "(no fault)";
  }
  std::string md = "## Fault tolerance: recovery after the loss of a specialist\n\n";
  md +=
      "Faults of the campaign (flags of `bioforage run`; the per-run table names the robot "
      "each run lost):";
  for (const auto& [name, spec] : schedules) md += " **" + name + "**: `" + spec + "`;";
  md.back() = '.';
  md +=
      "\n\nPer group (mean ± sd over seeds): K, the Rw cycles done when the record shows the "
      "agent gone; *recovered*, runs with an Rw after K completed by the survivors alone; *Rw "
      "resumes*, simulated time from Rw K to that Rw; *adopted*, cycles and simulated "
      "time from Rw K until every orphaned colour attracts a survivor; Rw time (s) *before* (the "
      "late Rw time of cycles 1 to K: the mean of their last min(10, K / 2)), *during* (K + 1 "
      "to the adoption, or to the end), *after* (the run's late Rw time, its last min(10, "
      "cycles / 2) cycles, all after the adoption); "
      "*efficiency* before / after; *vs R - 1*, the late Rw time of the plain runs without a "
      "fault with one robot fewer (same arena and alpha, mean over seeds) / after, i.e. 1 when the "
      "survivors do as well as a colony that never had the lost robot; *taken back*, runs where "
      "the restarted robot holds its colour "
      "again at the end. Runs without a fault show the rise time of D and the late Rw time; "
      "*events = plain's*, a mechanism's runs without a fault whose events.csv is byte-identical "
      "to the plain run's of the same seed.\n\n";
  MarkdownTable t({"arena", "robots", "fault", "mechanism", "runs", "recovered", "Rw resumes (s)",
                   "adopted (cycles)", "adopted (s)", "before", "during", "after", "efficiency",
                   "vs R - 1", "taken back", "rise of D", "events = plain's", "solutions"},
                  "-");
  for (const auto& [key, members] : groups) {
    const auto& [arena, robots, fault, mechanism] = key;
    std::vector<std::string> row = {arena, std::to_string(robots), fault, mechanism};
    for (std::string& cell : GroupCells(members)) row.push_back(std::move(cell));
    t.Row(row);
  }
  md += t.str();
  md += LongestFaultFreeRwTime(runs);
  md += "Per run:\n\n" + PerRunTable(runs);
  if (!figure.empty()) {
    md += "![Rw time against the cycle, the fault marked](" + figure + ")\n\n";
  } else if (!plot_error.empty()) {
    md += "(The recovery figure is missing: " + plot_error + ".)\n\n";
  }
  return md;
}

std::string FaultsJson(const std::vector<FaultRun>& runs) {
  nlohmann::ordered_json j;
  j["format"] = "bioforage-faults-data/1";
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const FaultRun& f : runs) {
    nlohmann::ordered_json r;
    r["id"] = f.id;
    r["arena"] = f.arena;
    r["robots"] = f.robots;
    r["mechanism"] = Mechanism(f);
    r["fault"] = f.fault.empty() ? "none" : f.fault;
    r["seed"] = f.seed;
    r["fault_cycle"] = f.fault_cycle;
    r["stalled"] = f.stalled;
    r["rw_time_s"] = f.rw_time_s;
    list.push_back(r);
  }
  j["runs"] = list;
  return j.dump(1) + "\n";
}

std::string FaultsSection(const ReportInput& input, const std::string& python,
                          const std::string& data_dir, const std::string& out_dir) {
  const std::vector<FaultRun> runs = AnalyseFaults(input);
  if (runs.empty()) return "";
  const fs::path data = fs::path(out_dir) / "faults_data.json";
  std::error_code ec;
  fs::remove(fs::path(out_dir) / kFaultsFigure, ec);
  WriteFileAtomically(data.string(), FaultsJson(runs));
  std::string error =
      RunPlots(python, (fs::path(data_dir) / "scripts" / "report_plots.py").string(), data.string(),
               out_dir, (fs::path(out_dir) / "faults_plots.log").string());
  const bool drawn = campaign::IsFile(fs::path(out_dir) / kFaultsFigure);
  if (error.empty() && !drawn)
    error = std::string("the plotting script did not write ") + kFaultsFigure;
  const std::string md = FaultsMarkdown(runs, drawn ? kFaultsFigure : "", error);
  WriteFileAtomically((fs::path(out_dir) / "faults.md").string(), md);
  return md;
}

}  // namespace bioforage::report
