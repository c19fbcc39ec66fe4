// `bioforage report` on synthetic campaign folders whose numbers are known: every table is
// filled, and the numbers match the data; shards are merged; without a working python the
// tables are still written and the command says the plots are missing; report_data.json parses.
// No Python runs here (tests/integration/report_test.cc draws the plots).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/report/analyse.h"
#include "app/report/claims.h"
#include "app/report/markdown.h"
#include "app/report/plots.h"
#include "app/report/report_command.h"
#include "app/report/report_json.h"
#include "app/runs/runs.h"
#include "core/config.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage::report {
namespace {

using campaign::CommandEnv;
using campaign::RunId;

namespace fs = std::filesystem;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;
using bioforage::testing::SourceDir;

struct Synthetic {
  std::string arena = "A1";
  std::string arena_class = "asymmetric";
  int robots = 3;
  double alpha = 1.0;
  config::Brain::LtmMode ltm_mode = config::Brain::LTM_LOSS_HISTORY;
  uint64_t seed = 1;
  int cycles = 20;
  bool end = true;
  int requested = 0;  // cycles asked for (0: `cycles`)
  std::string reason = "cycles done";
  std::function<std::vector<int>(int)> retrievers;  // per cycle k (1-based)
  std::function<double(int)> rw_time;
  std::function<double(int)> space;
  std::function<std::vector<std::vector<float>>(int)> thresholds;  // after Rw k, B Y R V
};

// Writes DIR/runs/<id>/run.pb for a synthetic run; returns the id.
std::string WriteRun(const std::string& dir, const Synthetic& s) {
  config::Experiment c = DefaultExperiment();  // targets B, Y, R, V
  c.mutable_arena()->set_name(s.arena);
  c.mutable_arena()->set_arena_class(s.arena_class);
  c.set_robots(s.robots);
  c.mutable_brain()->set_alpha(s.alpha);
  c.mutable_brain()->set_ltm_mode(s.ltm_mode);
  c.set_seed(s.seed);
  c.set_cycles(s.requested > 0 ? s.requested : s.cycles);
  const std::string id = RunId(s.arena, s.robots, c.sequence(), s.alpha, s.seed) +
                         (s.ltm_mode == config::Brain::LTM_RAMP ? "-ramp" : "");
  const fs::path run_dir = fs::path(dir) / "runs" / id;
  fs::create_directories(run_dir);
  RecordWriter w((run_dir / "run.pb").string());
  record::RecordEntry h;
  *h.mutable_header()->mutable_config() = c;
  h.mutable_header()->set_domain(100);
  w.Write(h);
  for (int k = 1; k <= s.cycles; ++k) {
    record::RecordEntry e;
    record::Cycle* cy = e.mutable_cycle();
    cy->set_cycle(k);
    cy->set_rw_time_s(s.rw_time(k));
    cy->set_space(s.space(k));
    for (int r : s.retrievers(k)) cy->add_retriever(r);
    w.Write(e);
    const auto th = s.thresholds(k);
    for (int r = 0; r < s.robots; ++r) {
      record::RecordEntry t;
      t.mutable_telemetry()->set_robot_id(r);
      t.mutable_telemetry()->set_cycle(k);
      for (int col : {config::BLUE, config::YELLOW, config::RED, config::VIOLET}) {
        t.mutable_telemetry()->add_colour(static_cast<config::Colour>(col));
      }
      for (float v : th[static_cast<size_t>(r)]) t.mutable_telemetry()->add_threshold(v);
      w.Write(t);
    }
  }
  if (s.end) {
    record::RecordEntry e;
    e.mutable_end()->set_cycles_completed(s.cycles);
    e.mutable_end()->set_reason(s.reason);
    w.Write(e);
  }
  return id;
}

// Three robots: robot 0 takes everything for 10 cycles, then R_{B,V} - R_Y - R_R; the
// thresholds specialise after Rw 5. Rw time and space halve after cycle 10.
Synthetic ThreeRobots(uint64_t seed, double early_rw) {
  Synthetic s;
  s.seed = seed;
  s.retrievers = [](int k) {
    return k <= 10 ? std::vector<int>{0, 0, 0, 0} : std::vector<int>{0, 1, 2, 0};
  };
  s.rw_time = [early_rw](int k) { return k <= 10 ? early_rw : early_rw / 2; };
  s.space = [](int k) { return k <= 10 ? 3.0 : 1.5; };
  s.thresholds = [](int k) {
    if (k < 5) return std::vector<std::vector<float>>(3, std::vector<float>(4, 20.0f));
    return std::vector<std::vector<float>>{{20, 0, 0, 20}, {0, 20, 0, 0}, {0, 0, 20, 0}};
  };
  return s;
}

// Four robots, one target each from the start, thresholds specialised after Rw 2.
Synthetic FourRobots(const std::string& arena, const std::string& cls, double alpha) {
  Synthetic s;
  s.arena = arena;
  s.arena_class = cls;
  s.robots = 4;
  s.alpha = alpha;
  s.retrievers = [](int) { return std::vector<int>{0, 1, 2, 3}; };
  s.rw_time = [](int) { return 80.0; };
  s.space = [](int) { return 2.0; };
  s.thresholds = [](int k) {
    if (k < 2) return std::vector<std::vector<float>>(4, std::vector<float>(4, 20.0f));
    std::vector<std::vector<float>> t(4, std::vector<float>(4, 0.0f));
    for (int r = 0; r < 4; ++r) t[r][r] = 22.0f;
    return t;
  };
  return s;
}

// The report command with a python that cannot run: it never starts a process.
constexpr char kNoPython[] = "/nonexistent/python3";
int Report(const std::vector<std::string>& args) {
  CommandEnv env;
  env.data_dir = SourceDir();  // scripts/report_plots.py
  env.python = kNoPython;
  std::vector<std::string> all = {"report"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (const std::string& a : all) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return campaign::ReportCommand(static_cast<int>(all.size()), argv.data(), env);
}

// Every Markdown table row has as many cells as its header, none empty.
void ExpectEveryTableFilled(const std::string& md, int min_tables = 12) {
  std::istringstream in(md);
  std::string line;
  size_t header_cells = 0;
  int tables = 0;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '|') {
      in_table = false;
      continue;
    }
    std::vector<std::string> cells;
    std::string cell;
    for (size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    if (!in_table) {
      in_table = true;
      ++tables;
      header_cells = cells.size();
    }
    if (line.find("| --- |") == 0) continue;
    EXPECT_EQ(cells.size(), header_cells) << line;
    for (const std::string& c : cells) {
      EXPECT_NE(c.find_first_not_of(' '), std::string::npos) << "empty cell in: " << line;
    }
  }
  EXPECT_GE(tables, min_tables);
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteRun(d1_.path(), ThreeRobots(1, 100.0));
    WriteRun(d1_.path(), ThreeRobots(2, 120.0));
    WriteRun(d1_.path(), FourRobots("A1", "asymmetric", 0.5));
    // A second shard: a symmetric arena, a run that did not finish, a duplicate.
    WriteRun(d2_.path(), FourRobots("A5", "symmetric", 1.0));
    Synthetic unfinished = FourRobots("A5", "symmetric", 0.5);
    unfinished.end = false;
    WriteRun(d2_.path(), unfinished);
    WriteRun(d2_.path(), ThreeRobots(1, 999.0));  // same id as in d1: d1's is kept
  }
  ScratchDir d1_{"report-1"};
  ScratchDir d2_{"report-2"};
};

// The report as `bioforage report` writes it once the plots are drawn.
std::string Markdown(const std::vector<std::string>& dirs, int window = 10) {
  return ReportMarkdown(CollectRuns(dirs, window), PlotFiles(), "");
}

TEST_F(ReportTest, TablesMatchTheSyntheticRuns) {
  const std::string md = Markdown({d1_.path(), d2_.path()});
  ASSERT_FALSE(md.empty());
  ExpectEveryTableFilled(md);
  auto has = [&](const std::string& s) {
    EXPECT_NE(md.find(s), std::string::npos) << "missing: " << s;
  };
  has("Runs: 4 complete; 1 incomplete or not started (left out); 1 duplicates.");
  // Tables 1-3.
  has("### Table 1 like: asymmetric arenas, STM (alpha = 1)");
  has("### Table 2 like: competitive arenas, STM (alpha = 1)");
  has("### Table 3 like: symmetric arenas, STM + LTM (alpha = 0.5)");
  has("| Arena | A1 |");
  has("| Arena class | competitive |");
  has("| Target distances (m) | BY = 1.98, BR = 2.49, BV = 0.76, YR = 1.53, YV = 2.05, RV = 2.03 "
      "|");
  has("| **3 robots**: runs | 2 |");
  has("| Solutions (3 robots) | `R_{B,V} - R_Y - R_R` 2/2 |");
  has("| Rw time (s), early → late (3 robots) | 110.0 ± 10.0 → 55.0 ± 5.0 |");
  has("| Space, early → late (3 robots) | 3.00 ± 0.00 → 1.50 ± 0.00 |");
  has("| **4 robots**: runs | n/a (no runs) |");  // no 4-robot run of A1 with alpha 1
  has("| Solutions (4 robots) | `R_B - R_Y - R_R - R_V` 1/1 |");  // A5 (alpha 1), A1 (0.5)
  // Fig. 3.
  has("| asymmetric | 3 | STM (alpha = 1) | 2 | 1.000 ± 0.000 → 0.500 ± 0.000 | 50.0 ± 0.0 | "
      "110.0 ± 10.0 → 55.0 ± 5.0 | 50.0 ± 0.0 |");
  has("| competitive | 3 | STM (alpha = 1) | n/a (no runs) |");
  // Table 4: the final solution is held out (Rw 11-20), so S(w) is measured for the window
  // ending at Rw 10 only: no cycle of it fits (cycles), two of its four retrievals do (B and V
  // by robot 0: retrievals). The window ending at Rw 20 is the held-out one: not measured.
  has("| 10 | 0.00 ± 0.00 (n=2) | 0.50 ± 0.00 (n=2) | n/a (no runs) | n/a (no runs) |");
  EXPECT_EQ(md.find("| 20 | 1.00"), std::string::npos);
  // Table 5: D starts at 1 - 1/3 and reaches 23/24 at Rw 5 (rise time 5); with 4 robots it goes
  // from 0.75 to 1 - 1/64 at Rw 2.
  has("| A1 | 3 | STM (alpha = 1) | 2 | 0.667 ± 0.000 | 0.667 ± 0.000 | 0.958 ± 0.000 | "
      "0.958 ± 0.000 | 0.958 ± 0.000 | 0.958 ± 0.000 | 5.0 ± 0.0 |");
  has("| A1 | 4 | STM + LTM (alpha = 0.5) | 1 | 0.750 | 0.984 | 0.984 | 0.984 | 0.984 | 0.984 | "
      "2.0 |");
  has("| A1 | 4 | STM (alpha = 1) | n/a (no runs) |");
  // The second view: caste D from 0 to 1 - 3/9; entropy log2(3) of both sets.
  has("| A1 | 3 | STM (alpha = 1) | 2 | 0.000 ± 0.000 → 0.667 ± 0.000 | 5.0 ± 0.0 | "
      "1.585 ± 0.000 | 1.585 ± 0.000 |");
  // Fig. 4.
  has("| 3 | STM (alpha = 1) | 2 | 2 | 5.0 | 5.0 | 5.0 | 5.0 | 5.0 | 5.0 ± 0.0 |");
  has("| 4 | STM + LTM (alpha = 0.5) | 1 | 1 | 2.0 | 2.0 | 2.0 | 2.0 | 2.0 | 2.0 |");
  has("| 3 | STM + LTM (alpha = 0.5) | n/a (no runs) |");
  // All runs, and the plots.
  has("| A1-r3-BYRV-a1.0-s2 | 20 | `R_{B,V} - R_Y - R_R` | 0.00 / 0.50 | 5 | 120.0 → 60.0 | "
      "3.00 → 1.50 |");
  EXPECT_EQ(md.find("999.0"), std::string::npos) << "the duplicate from the second shard is used";
  EXPECT_EQ(md.find("Plots missing"), std::string::npos);
  for (const std::string& png : PlotFiles()) has("](" + png + ")");
}

TEST_F(ReportTest, TheDataForThePlotsParses) {
  const nlohmann::json js = nlohmann::json::parse(ReportJson(CollectRuns({d1_.path()})));
  EXPECT_EQ(js.at("format"), "bioforage-report-data/1");
  EXPECT_EQ(js.at("window"), 10);
  EXPECT_EQ(js.at("classes"), nlohmann::json({"asymmetric", "competitive", "symmetric"}));
  EXPECT_EQ(js.at("robots"), nlohmann::json({3, 4}));
  const nlohmann::json* three = nullptr;
  for (const auto& g : js.at("groups")) {
    if (g.at("arena_class") == "asymmetric" && g.at("robots") == 3 && g.at("alpha") == 1.0) {
      three = &g;
    }
  }
  ASSERT_NE(three, nullptr) << js.dump(1);
  EXPECT_EQ(three->at("runs"), 2);
  EXPECT_EQ(three->at("memory"), "STM (alpha = 1)");
  // Rw time 110 -> 55 on average: 50 % better in both runs; D rose at Rw 5 in both.
  EXPECT_EQ(three->at("rw_improvement"), nlohmann::json({50.0, 50.0}));
  EXPECT_EQ(three->at("rise"), nlohmann::json({5, 5}));
  // D(k), k = 0 .. 20: 1 - 1/3 at the start, 23/24 from Rw 5.
  const auto& d = three->at("d_mean");
  ASSERT_EQ(d.size(), 21u);
  EXPECT_NEAR(d[0].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(d[5].get<double>(), 23.0 / 24.0, 1e-12);
  EXPECT_EQ(three->at("s_end").front(), 10);
  EXPECT_EQ(three->at("s_end").back(), 10);  // the windows before the held-out one
  EXPECT_EQ(three->at("s_mean").back(), 0.0);
  EXPECT_EQ(three->at("s_retrieval_mean").back(), 0.5);
}

TEST_F(ReportTest, BothLtmReadingsSideBySide) {
  Synthetic ramp = FourRobots("A1", "asymmetric", 0.5);
  ramp.ltm_mode = config::Brain::LTM_RAMP;
  WriteRun(d1_.path(), ramp);
  // An STM run's reading does not matter: it stays in the STM group.
  Synthetic stm = FourRobots("A2", "asymmetric", 1.0);
  stm.ltm_mode = config::Brain::LTM_RAMP;
  WriteRun(d1_.path(), stm);
  const ReportInput input = CollectRuns({d1_.path()});
  const Axes ax = MakeAxes(input);
  ASSERT_EQ(ax.alphas.size(), 3u);
  EXPECT_EQ(MemoryLabel(ax.alphas[0]), "STM (alpha = 1)");
  EXPECT_EQ(MemoryLabel(ax.alphas[1]), "STM + LTM (alpha = 0.5)");
  EXPECT_EQ(MemoryLabel(ax.alphas[2]), "STM + LTM ramp (alpha = 0.5)");
  const std::string md = ReportMarkdown(input, PlotFiles(), "");
  ExpectEveryTableFilled(md);
  EXPECT_NE(md.find("### S(w), STM + LTM ramp (alpha = 0.5)"), std::string::npos);
  EXPECT_NE(md.find("| A1 | 4 | STM + LTM ramp (alpha = 0.5) | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| A1 | 4 | STM + LTM (alpha = 0.5) | 1 |"), std::string::npos);
  EXPECT_NE(md.find("| A2 | 4 | STM (alpha = 1) | 1 |"), std::string::npos);
  const nlohmann::json js = nlohmann::json::parse(ReportJson(input));
  EXPECT_EQ(js.at("alphas"), nlohmann::json({"STM (alpha = 1)", "STM + LTM (alpha = 0.5)",
                                             "STM + LTM ramp (alpha = 0.5)"}));
}

// The header counts every complete run, and says how many the paper's tables use when some
// teams are not all spiking.
TEST_F(ReportTest, TheHeaderCountsTheRunsOfEveryController) {
  ReportInput input = CollectRuns({d1_.path()});
  ASSERT_GE(input.runs.size(), 1u);
  input.runs.resize(1);
  input.stopped_by_time = 0;
  ReportRun other = input.runs[0];
  other.team = "response-threshold x4";
  input.other_controllers = {other, other};
  const std::string md = ReportMarkdown(input, PlotFiles(), "");
  EXPECT_NE(md.find("Runs: 3 complete (1 of all-spiking teams, which the paper's tables below use; "
                    "2 of other controllers, in the Controllers section)"),
            std::string::npos)
      << md.substr(0, 600);
  input.other_controllers.clear();
  EXPECT_NE(ReportMarkdown(input, PlotFiles(), "").find("Runs: 1 complete;"), std::string::npos);
}

TEST_F(ReportTest, OutFolderAndWindow) {
  ScratchDir out("report-out");
  ASSERT_EQ(Report({d1_.path(), "--out", out.path() + "/r", "--window", "5"}), 1) << "no plots";
  const std::string md = ReadFile(out.path() + "/r/report.md");
  ExpectEveryTableFilled(md);
  EXPECT_FALSE(fs::exists(d1_.path() + "/report.md"));
  // w = 5: windows end at 5, 10, 15, 20; S is 0 up to Rw 10, 0.6 at 13, 1 from 15.
  EXPECT_NE(md.find("## Table 4 like: specialisation index S(w), w = 5"), std::string::npos);
  EXPECT_NE(md.find("| 15 | 1.00 ± 0.00 (n=2) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 10 | 0.00 ± 0.00 (n=2) |"), std::string::npos);
  // Early and late are 5 cycles now: still 110 -> 55.
  EXPECT_NE(md.find("110.0 ± 10.0 → 55.0 ± 5.0"), std::string::npos);
}

// `bioforage report` twice on the same folders writes the same claims.json byte for byte (the
// bootstrap is seeded), and every claim in it has its readings (two LTM readings here).
TEST_F(ReportTest, RegeneratingGivesTheSameClaimsJson) {
  Synthetic ramp = FourRobots("A1", "asymmetric", 0.5);
  ramp.ltm_mode = config::Brain::LTM_RAMP;
  WriteRun(d1_.path(), ramp);
  ScratchDir out("report-twice");
  ASSERT_EQ(Report({d1_.path(), d2_.path(), "--out", out.path() + "/a"}), 1) << "no plots";
  ASSERT_EQ(Report({d1_.path(), d2_.path(), "--out", out.path() + "/b"}), 1);
  const std::string a = ReadFile(out.path() + "/a/claims.json");
  EXPECT_EQ(a, ReadFile(out.path() + "/b/claims.json"));
  const nlohmann::json js = nlohmann::json::parse(a);
  EXPECT_EQ(js.at("reading_axes").at("ltm_mode"), nlohmann::json({"loss_history", "ramp"}));
  for (const auto& c : js.at("claims")) {
    EXPECT_EQ(c.at("readings").at("ltm_mode").size(), 2u) << c.at("id");
  }
  EXPECT_FALSE(js.at("paper_values").empty()) << "configs/paper_values.json is read";
}

TEST_F(ReportTest, WithoutPythonTheTablesAreWrittenAndItExitsOne) {
  ASSERT_EQ(Report({d1_.path()}), 1);
  const std::string md = ReadFile(d1_.path() + "/report.md");
  ExpectEveryTableFilled(md);
  EXPECT_NE(md.find("**Plots missing**: cannot run /nonexistent/python3"), std::string::npos) << md;
  EXPECT_NE(md.find("| Solutions (3 robots) | `R_{B,V} - R_Y - R_R` 2/2 |"), std::string::npos);
  EXPECT_NE(md.find("*Plot fig3_improvement.png missing (see above).*"), std::string::npos);
}

// The claims table: each verdict follows from the synthetic runs by its stated rule.
TEST_F(ReportTest, ClaimsAreComputedFromTheRuns) {
  Synthetic four = FourRobots("A1", "asymmetric", 1.0);  // A1: 3 robots 55 s late, 4 robots 80 s
  WriteRun(d1_.path(), four);
  const ReportInput input = CollectRuns({d1_.path(), d2_.path()});
  const std::vector<Claim> claims = EvaluateClaims(input);
  std::map<std::string, const Claim*> by_id;
  for (const Claim& c : claims) by_id[c.id] = &c;
  auto verdict = [&](const std::string& id) {
    EXPECT_TRUE(by_id.count(id)) << id;
    return by_id.count(id) ? VerdictName(by_id[id]->verdict) : std::string("missing");
  };
  // Both A1 three-robot runs end R_{B,V} - R_Y - R_R; both four-robot STM runs one colour each.
  EXPECT_EQ(verdict("a1_three"), "agrees");
  EXPECT_EQ(by_id["a1_three"]->figure, "2/2 (100 %)");
  EXPECT_EQ(verdict("labour_division"), "agrees");
  EXPECT_EQ(verdict("a2_three"), "not tested");              // no A2 runs
  EXPECT_EQ(verdict("competitive_sequence"), "not tested");  // one sequence
  // STM shares nothing here, so there is nothing for the LTM to remove; one row per reading.
  EXPECT_EQ(verdict("ltm_removes_sharing/a0.5"), "not tested");
  // The late Rw time of A1 rises from 3 robots (55 s) to 4 (80 s): the plateau claim fails.
  EXPECT_EQ(verdict("plateau_group_size"), "no");
  EXPECT_EQ(by_id["plateau_group_size"]->figure,
            "A1: 3 robots 55.0 s [50.0, 60.0], 4 robots 80.0 s; late(3) / late(4) 0.69 [0.62, "
            "0.75] against 1.33");
  // S(w) before the held-out window: the three-robot runs end at 0 by cycles, 0.5 by retrievals;
  // the four-robot ones at 1.
  EXPECT_EQ(verdict("s_end/cycles"), "partly");
  EXPECT_NE(by_id["s_end/retrievals"]->figure.find("asymmetric 3 0.50"), std::string::npos)
      << by_id["s_end/retrievals"]->figure;
  const std::string md = ClaimsMarkdown(claims, input);
  EXPECT_NE(md.find("| The paper's claim | Criterion | Ours | Verdict | By reading | Rule |"),
            std::string::npos);
  EXPECT_NE(md.find("| **agrees** |"), std::string::npos);
  const nlohmann::json js = nlohmann::json::parse(ClaimsJson(claims, input));
  EXPECT_EQ(js.at("format"), "bioforage-claims/2");
  EXPECT_EQ(js.at("claims").size(), claims.size());
  EXPECT_EQ(js.at("claims")[0].at("id"), claims[0].id);
}

// The plateau claim with three group sizes: falling from 3 to 4 robots (55 -> 40 s, a ratio of
// 1.375 where 4/3 is expected, but every run the same, so its interval is 1.375 alone) but
// rising from 4 to 5 (40 -> 50 s): one pair falls, none is proportional: partly.
TEST_F(ReportTest, APlateauThatFallsWithSomeAddedRobotsIsPartly) {
  Synthetic four = FourRobots("A1", "asymmetric", 1.0);
  four.rw_time = [](int) { return 40.0; };
  WriteRun(d1_.path(), four);
  Synthetic five = FourRobots("A1", "asymmetric", 1.0);
  five.robots = 5;
  five.rw_time = [](int) { return 50.0; };
  five.thresholds = [](int) { return std::vector<std::vector<float>>(5, {22, 0, 0, 0}); };
  WriteRun(d1_.path(), five);
  const std::vector<Claim> claims = EvaluateClaims(CollectRuns({d1_.path(), d2_.path()}));
  const auto it = std::find_if(claims.begin(), claims.end(),
                               [](const Claim& c) { return c.id == "plateau_group_size"; });
  ASSERT_NE(it, claims.end());
  EXPECT_EQ(it->figure.substr(0, 75),
            "A1: 3 robots 55.0 s [50.0, 60.0], 4 robots 40.0 s, 5 robots 50.0 s; late(3)");
  EXPECT_EQ(VerdictName(it->verdict), "partly");
}

// docs/results.md includes each generated table (the claims of the campaigns, the faults table,
// the restart study) verbatim between its two markers: `scripts/copy-results --check`, which
// also fails on a marker without its end or a file that is gone.
TEST(ResultsPage, IncludesEveryGeneratedTableVerbatim) {
  const std::string src = bioforage::testing::SourceDir();
  const std::string page = ReadFile(src + "/docs/results.md");
  ASSERT_NE(
      page.find("<!-- copied from docs/results/claims.md (generated by bioforage report) -->"),
      std::string::npos)
      << "docs/results.md lost its marker";
  bioforage::testing::ScratchDir dir("results-page");
  const std::string log = dir.path() + "/check.log";
  EXPECT_EQ(bioforage::testing::RunCommand("'" + src + "/scripts/copy-results' --check", log, 60),
            0)
      << ReadFile(log) << "run scripts/copy-results";
}

TEST(Report, RunsEndedByMaxSimTimeAreKept) {
  ScratchDir dir("report-time");
  Synthetic s = FourRobots("A6", "symmetric", 1.0);
  s.cycles = 8;  // of 20 asked for
  s.requested = 20;
  s.reason = "max sim time";
  WriteRun(dir.path(), s);
  Synthetic cut = FourRobots("A6", "symmetric", 0.5);
  cut.cycles = 8;
  cut.requested = 20;
  cut.reason = "interrupted";  // not a complete run
  WriteRun(dir.path(), cut);
  const std::string md = Markdown({dir.path()}, 4);
  ExpectEveryTableFilled(md, 9);
  EXPECT_NE(md.find("Runs: 1 complete; 1 incomplete or not started (left out); 1 of the complete "
                    "runs were ended by max_sim_time_s"),
            std::string::npos)
      << md.substr(0, 400);
  EXPECT_NE(md.find("| A6-r4-BYRV-a1.0-s1 | 8 |"), std::string::npos);
  // The claims table, copied into docs/results.md without the report, says so too.
  const ReportInput input = CollectRuns({dir.path()});
  const std::vector<Claim> claims = EvaluateClaims(input);
  EXPECT_NE(ClaimsMarkdown(claims, input)
                .find("from 1 complete runs (1 of them ended by the stall detector or "
                      "max_sim_time_s before all their cycles; their completed cycles are used)"),
            std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(ClaimsJson(claims, input)).at("ended_early"), 1);
}

TEST(Report, BadInputExitsTwo) {
  ScratchDir empty("report-empty");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Report({}), kExitBadInput);
  EXPECT_EQ(Report({empty.path()}), kExitBadInput);  // no runs/
  EXPECT_EQ(Report({empty.path(), "--window", "0"}), kExitBadInput);
  EXPECT_EQ(Report({empty.path(), "--bogus"}), kExitBadInput);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("not a campaign folder"), std::string::npos) << err;
  EXPECT_NE(err.find("--window"), std::string::npos) << err;
}

TEST(Report, AnEmptyCampaignStillFillsEveryTable) {
  ScratchDir dir("report-none");
  fs::create_directories(dir.path() + "/runs");
  const std::string md = Markdown({dir.path()});
  ExpectEveryTableFilled(md, 9);
  EXPECT_NE(md.find("Runs: 0 complete"), std::string::npos);
  EXPECT_NE(md.find("n/a (no runs)"), std::string::npos);
}

}  // namespace
}  // namespace bioforage::report
