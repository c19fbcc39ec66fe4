#include "app/report/markdown.h"

#include <algorithm>
#include <sstream>

#include "app/report/stats.h"
#include "app/runs/format.h"

namespace bioforage::report {

std::string MarkdownTable::str() const {
  std::string out = Line(header_) + "|";
  for (size_t i = 0; i < header_.size(); ++i) out += " --- |";
  out += "\n";
  for (const auto& r : rows_) out += Line(r);
  return out + "\n";
}

std::string MarkdownTable::Line(const std::vector<std::string>& cells) const {
  std::string out = "|";
  for (const std::string& c : cells) {
    const std::string cell = c.empty() ? empty_cell_ : c;
    std::string escaped;
    for (char ch : cell) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
    out += " " + escaped + " |";
  }
  return out + "\n";
}

namespace {

using campaign::Num;

// A Markdown table; an empty cell is shown as kNoRuns.
class Table : public MarkdownTable {
 public:
  explicit Table(std::vector<std::string> header) : MarkdownTable(std::move(header), kNoRuns) {}
};

using Runs = std::vector<const RunMetrics*>;

std::string Count(const Runs& runs) { return runs.empty() ? kNoRuns : std::to_string(runs.size()); }

std::string SolutionsCell(const Runs& runs) {
  if (runs.empty()) return kNoRuns;
  std::map<std::string, int> counts;
  for (const RunMetrics* m : runs) {
    counts[m->solution_string.empty() ? "(no robot kept a target)" : m->solution_string]++;
  }
  std::vector<std::pair<int, std::string>> sorted;
  for (const auto& [s, n] : counts) sorted.emplace_back(-n, s);
  std::sort(sorted.begin(), sorted.end());
  std::string out;
  for (const auto& [neg, s] : sorted) {
    if (!out.empty()) out += "<br>";
    out += "`" + s + "` " + std::to_string(-neg) + "/" + std::to_string(runs.size());
  }
  return out;
}

std::string RiseCell(const Runs& runs, bool caste) {
  if (runs.empty()) return kNoRuns;
  std::vector<double> rises;
  for (const RunMetrics* m : runs) {
    const int rise = caste ? m->caste_diversity_rise : m->diversity_rise;
    if (rise >= 0) rises.push_back(rise);
  }
  if (rises.empty()) {
    return "n/a (D never rose in " + std::to_string(runs.size()) + " run" +
           (runs.size() == 1 ? "" : "s") + ")";
  }
  std::string out = MeanSem(rises, 1);
  if (rises.size() < runs.size()) {
    out += " (" + std::to_string(runs.size() - rises.size()) + " never rose)";
  }
  return out;
}

std::string RwEarlyLate(const Runs& runs) {
  return EarlyLate(Values(runs, [](const RunMetrics& m) { return m.rw_time_first; }),
                   Values(runs, [](const RunMetrics& m) { return m.rw_time_last; }), 1);
}

class Writer {
 public:
  Writer(const ReportInput& input, const std::vector<std::string>& plots,
         const std::string& plot_error)
      : in_(input), ax_(MakeAxes(input)), plots_(plots), plot_error_(plot_error) {}

  std::string Write() {
    Intro();
    Tables123();
    Fig3();
    Table4();
    Table5();
    Table5Castes();
    Fig4();
    AllRuns();
    return md_.str();
  }

 private:
  void Image(const std::string& file, const std::string& caption) {
    if (std::find(plots_.begin(), plots_.end(), file) != plots_.end()) {
      md_ << "![" << caption << "](" << file << ")\n\n";
    } else {
      md_ << "*Plot " << file << " missing" << (plot_error_.empty() ? "" : " (see above)")
          << ".*\n\n";
    }
  }

  void Intro() {
    md_ << "# Campaign report" << (in_.title.empty() ? "" : ": " + in_.title) << "\n\n";
    md_ << "Sources: ";
    for (size_t i = 0; i < in_.sources.size(); ++i) {
      md_ << (i ? ", " : "") << "`" << in_.sources[i] << "`";
    }
    md_ << ".\n\n";
    md_ << "Runs: " << in_.runs.size() + in_.other_controllers.size() << " complete";
    if (!in_.other_controllers.empty()) {
      md_ << " (" << in_.runs.size() << " of all-spiking teams, which the paper's tables below "
          << "use; " << in_.other_controllers.size()
          << " of other controllers, in the Controllers section)";
    }
    md_ << "; " << in_.incomplete << " incomplete or not started (left out)";
    if (in_.unreadable > 0) md_ << "; " << in_.unreadable << " unreadable";
    if (in_.duplicates > 0) md_ << "; " << in_.duplicates << " duplicates";
    if (in_.stopped_by_time > 0) {
      md_ << "; " << in_.stopped_by_time
          << " of the complete runs were ended by max_sim_time_s or the stall detector "
             "(stall_time_s) before all their cycles (their completed cycles are used)";
    }
    md_ << ".\n\n";
    for (const std::string& note : in_.notes) md_ << "- " << note << "\n";
    if (!in_.notes.empty()) md_ << "\n";
    md_ << "Measures (see `core/metrics.h`): w = " << in_.window
        << " Rw. The final solution of a run is held out: taken over its last W = min(w, "
           "cycles / 2) cycles (a robot keeps a colour it retrieved in at least 20 % of them), "
           "and S(w) is measured only over the windows of W cycles that end before it, so no "
           "measured cycle is one the solution came from. *Early* and *late* are the means over "
           "the first and the last min(w, cycles / 2) cycles. Rw time: simulated seconds between "
           "two Rw. Space: the group's distance in a cycle divided by the closed tour through the "
           "targets in sequence order. S(w) (eq. 6), two counts: *cycles*, the share of a "
           "window's cycles whose retrievals all fit the final solution; *retrievals*, the share "
           "of its single retrievals made by the robot the final solution gives that colour. "
           "D(k) (eqs. 7, 8 as printed): 1 - sum_i "
           "(q_i / R)^2, q_i the share of robot i's vision neurons with g_a V_th >= I_ina; it "
           "starts at 1 - 1/R. Caste D: Simpson's diversity of the robots' sets of active "
           "neurons (0 while all robots are alike). Rise time: cycles until a series first "
           "reaches 90 % of its range. Runs shorter than w use their length as the window. "
           "Mean ± SEM over runs.\n\n";
    if (!plot_error_.empty()) md_ << "**Plots missing**: " << plot_error_ << "\n\n";
  }

  // One arena class and memory of Tables 1-3: a column per arena.
  void Table123(const Memory& alpha, size_t ci) {
    const std::string& cls = ax_.classes[ci];
    md_ << "### Table " << (ci < 3 ? std::to_string(ci + 1) : "3+") << " like: " << ClassLabel(cls)
        << " arenas, " << MemoryLabel(alpha) << "\n\n";
    std::vector<std::string> arenas;
    for (const std::string& a : ax_.arenas) {
      if (ax_.arena_class.at(a) == cls) arenas.push_back(a);
    }
    if (arenas.empty()) {
      Table t({"Arena class", ClassLabel(cls)});
      t.Row({"Runs", kNoRuns});
      md_ << t.str();
      return;
    }
    std::vector<std::string> header = {"Arena"};
    header.insert(header.end(), arenas.begin(), arenas.end());
    Table t(header);
    std::vector<std::string> dist = {"Target distances (m)"};
    for (const std::string& a : arenas) {
      const auto any = Select(in_, [&](const RunMetrics& m) { return m.arena == a; });
      dist.push_back(any.empty() || any[0]->target_distances.empty() ? kNoRuns
                                                                     : any[0]->target_distances);
    }
    t.Row(dist);
    for (int robots : ax_.robots) {
      const std::string n = std::to_string(robots);
      std::vector<std::string> count = {"**" + n + " robots**: runs"};
      std::vector<std::string> sol = {"Solutions (" + n + " robots)"};
      std::vector<std::string> rw = {"Rw time (s), early → late (" + n + " robots)"};
      std::vector<std::string> space = {"Space, early → late (" + n + " robots)"};
      for (const std::string& a : arenas) {
        const auto runs = Select(in_, [&](const RunMetrics& m) {
          return m.arena == a && m.robots == robots && MemoryOf(m) == alpha;
        });
        count.push_back(Count(runs));
        sol.push_back(SolutionsCell(runs));
        rw.push_back(RwEarlyLate(runs));
        space.push_back(EarlyLate(Values(runs, [](const RunMetrics& m) { return m.space_first; }),
                                  Values(runs, [](const RunMetrics& m) { return m.space_last; }),
                                  2));
      }
      t.Row(count);
      t.Row(sol);
      t.Row(rw);
      t.Row(space);
    }
    md_ << t.str();
  }

  void Tables123() {
    md_ << "## Tables 1-3 like: emerging solutions, Rw time and space per arena\n\n";
    for (const Memory& alpha : ax_.alphas) {
      for (size_t ci = 0; ci < ax_.classes.size(); ++ci) Table123(alpha, ci);
    }
  }

  void Fig3() {
    md_ << "## Fig. 3 like: improvement through learning\n\n"
           "Improvement = (early - late) / early, per run, then mean ± SEM over the runs. Space "
           "per robot = space / robots.\n\n";
    Table t({"Arena class", "Robots", "Memory", "Runs", "Space per robot, early → late",
             "Space improvement (%)", "Rw time (s), early → late", "Rw time improvement (%)"});
    auto per_robot = [](double v, const RunMetrics& m) { return v / std::max(1, m.robots); };
    for (const std::string& cls : ax_.classes) {
      for (int robots : ax_.robots) {
        for (const Memory& alpha : ax_.alphas) {
          const auto runs = Select(in_, [&](const RunMetrics& m) {
            return m.arena_class == cls && m.robots == robots && MemoryOf(m) == alpha;
          });
          t.Row({ClassLabel(cls), std::to_string(robots), MemoryLabel(alpha), Count(runs),
                 EarlyLate(
                     Values(runs, [&](const RunMetrics& m) { return per_robot(m.space_first, m); }),
                     Values(runs, [&](const RunMetrics& m) { return per_robot(m.space_last, m); }),
                     3),
                 MeanSem(Values(runs,
                                [](const RunMetrics& m) {
                                  return Improvement(m.space_first, m.space_last);
                                }),
                         1),
                 RwEarlyLate(runs),
                 MeanSem(Values(runs,
                                [](const RunMetrics& m) {
                                  return Improvement(m.rw_time_first, m.rw_time_last);
                                }),
                         1)});
        }
      }
    }
    md_ << t.str();
    Image("fig3_improvement.png", "Fig. 3 like: improvement of space per robot and Rw time");
  }

  void Table4() {
    md_ << "## Table 4 like: specialisation index S(w), w = " << in_.window << "\n\n"
        << "Rows: the Rw at the end of the window (windows before each run's held-out final "
           "window). Per group two columns side by side: S(w) counted by whole *cycles* and by "
           "single *retrievals*. Cells: mean ± SEM (n = runs).\n\n";
    const std::vector<int> s_rows = SpecialisationRows(in_);
    for (const Memory& alpha : ax_.alphas) {
      md_ << "### S(w), " << MemoryLabel(alpha) << "\n\n";
      std::vector<std::string> header = {"Window end (Rw)"};
      for (const std::string& cls : ax_.classes) {
        for (int robots : ax_.robots) {
          const std::string g = ClassLabel(cls) + ", " + std::to_string(robots) + " robots";
          header.push_back(g + ": cycles");
          header.push_back(g + ": retrievals");
        }
      }
      Table t(header);
      if (s_rows.empty()) {
        std::vector<std::string> row = {"any"};
        for (size_t i = 1; i < header.size(); ++i) row.push_back(kNoRuns);
        t.Row(row);
      }
      for (int end : s_rows) {
        std::vector<std::string> row = {std::to_string(end)};
        for (const std::string& cls : ax_.classes) {
          for (int robots : ax_.robots) {
            const auto runs = Select(in_, [&](const RunMetrics& m) {
              return m.arena_class == cls && m.robots == robots && MemoryOf(m) == alpha;
            });
            row.push_back(MeanSemN(
                Values(runs, [&](const RunMetrics& m) { return SpecialisationAt(m, end); }), 2));
            row.push_back(MeanSemN(
                Values(runs,
                       [&](const RunMetrics& m) { return RetrievalSpecialisationAt(m, end); }),
                2));
          }
        }
        t.Row(row);
      }
      md_ << t.str();
    }
    Image("table4_specialisation.png",
          "Table 4 like: S(w) against Rw windows (solid: cycles, dashed: retrievals)");
  }

  std::vector<std::string> Table5Arenas() const {
    return ax_.arenas.empty() ? std::vector<std::string>{"any"} : ax_.arenas;
  }

  Runs ArenaRuns(const std::string& arena, int robots, const Memory& alpha) const {
    return Select(in_, [&](const RunMetrics& m) {
      return m.arena == arena && m.robots == robots && MemoryOf(m) == alpha;
    });
  }

  void Table5() {
    const std::vector<int> ks = DiversitySamples(in_);
    md_ << "## Table 5 like: diversity D(k), STM alone against STM + LTM\n\n"
        << "D(k) (eq. 7 as printed) after k Rw, mean ± SEM over the runs; rise time of D in "
           "cycles.\n\n";
    std::vector<std::string> header = {"Arena", "Robots", "Memory", "Runs"};
    for (int k : ks) header.push_back("D(" + std::to_string(k) + ")");
    header.push_back("Rise time of D (cycles)");
    Table t(header);
    for (const std::string& arena : Table5Arenas()) {
      for (int robots : ax_.robots) {
        for (const Memory& alpha : ax_.memories) {
          const Runs runs = ArenaRuns(arena, robots, alpha);
          std::vector<std::string> row = {arena, std::to_string(robots), MemoryLabel(alpha),
                                          Count(runs)};
          for (int k : ks) {
            row.push_back(MeanSem(
                Values(runs, [&](const RunMetrics& m) { return DiversityAt(m.diversity, k); }), 3));
          }
          row.push_back(RiseCell(runs, false));
          t.Row(row);
        }
      }
    }
    md_ << t.str();
  }

  void Table5Castes() {
    md_ << "Second view: Simpson's diversity of the robots' sets of active vision neurons (caste "
           "D), and Balch's simple social entropy H (bits) of the final solution and of the "
           "final sets of active neurons.\n\n";
    Table v({"Arena", "Robots", "Memory", "Runs", "Caste D, start → end",
             "Rise time of caste D (cycles)", "H of the solution", "H of the active sets"});
    for (const std::string& arena : Table5Arenas()) {
      for (int robots : ax_.robots) {
        for (const Memory& alpha : ax_.memories) {
          const Runs runs = ArenaRuns(arena, robots, alpha);
          v.Row({arena, std::to_string(robots), MemoryLabel(alpha), Count(runs),
                 EarlyLate(
                     Values(runs, [](const RunMetrics& m) { return m.caste_diversity.front(); }),
                     Values(runs, [](const RunMetrics& m) { return m.caste_diversity.back(); }), 3),
                 RiseCell(runs, true),
                 MeanSem(Values(runs, [](const RunMetrics& m) { return m.solution_entropy; }), 3),
                 MeanSem(Values(runs, [](const RunMetrics& m) { return m.learned_entropy; }), 3)});
        }
      }
    }
    md_ << v.str();
    Image("table5_diversity.png", "Table 5 like: D(k) with STM alone and with STM + LTM");
  }

  void Fig4() {
    md_ << "## Fig. 4 like: rise time of D, STM alone against STM + LTM\n\n";
    Table t({"Robots", "Memory", "Runs", "Runs where D rose", "Median (cycles)", "25th pct",
             "75th pct", "Min", "Max", "Mean ± SEM"});
    for (int robots : ax_.robots) {
      for (const Memory& alpha : ax_.memories) {
        const auto runs = Select(
            in_, [&](const RunMetrics& m) { return m.robots == robots && MemoryOf(m) == alpha; });
        std::vector<double> rises;
        for (const RunMetrics* m : runs) {
          if (m->diversity_rise >= 0) rises.push_back(m->diversity_rise);
        }
        const Stat s = Describe(rises);
        const std::string none = runs.empty() ? kNoRuns : "n/a (D never rose)";
        auto cell = [&](double v) { return s.n == 0 ? none : Num(v, 1); };
        t.Row({std::to_string(robots), MemoryLabel(alpha), Count(runs),
               runs.empty() ? kNoRuns : std::to_string(rises.size()), cell(s.median), cell(s.q1),
               cell(s.q3), cell(s.min), cell(s.max), s.n == 0 ? none : MeanSem(rises, 1)});
      }
    }
    md_ << t.str();
    Image("fig4_rise_time.png", "Fig. 4 like: box plots of the rise time of D");
  }

  void AllRuns() {
    md_ << "## All runs\n\n";
    Table t({"Run", "Cycles", "Solution", "Last S(w) before it, cycles / retrievals",
             "Rise time of D", "Rw time (s), early → late", "Space, early → late"});
    if (in_.runs.empty()) t.Row({kNoRuns, kNoRuns, kNoRuns, kNoRuns, kNoRuns, kNoRuns, kNoRuns});
    for (const ReportRun& r : in_.runs) {
      const RunMetrics& m = r.metrics;
      t.Row({r.id, std::to_string(m.cycles),
             m.solution_string.empty() ? "(no robot kept a target)" : "`" + m.solution_string + "`",
             m.specialisation.empty() ? "n/a (fewer than 2 cycles)"
                                      : Num(m.specialisation.back(), 2) + " / " +
                                            Num(m.specialisation_retrievals.back(), 2),
             m.diversity_rise >= 0 ? std::to_string(m.diversity_rise) : "n/a (never rose)",
             Num(m.rw_time_first, 1) + " → " + Num(m.rw_time_last, 1),
             Num(m.space_first, 2) + " → " + Num(m.space_last, 2)});
    }
    md_ << t.str();
  }

  const ReportInput& in_;
  const Axes ax_;
  const std::vector<std::string>& plots_;
  const std::string& plot_error_;
  std::ostringstream md_;
};

}  // namespace

std::string ReportMarkdown(const ReportInput& input, const std::vector<std::string>& plots,
                           const std::string& plot_error) {
  return Writer(input, plots, plot_error).Write();
}

}  // namespace bioforage::report
