// The report's fault section (app/report/faults.h) on synthetic runs whose numbers are known:
// four robots with one colour each lose robot 2 (red) after Rw 5; robot 0 takes red after Rw 7.
// A plain three-robot run gives the "vs R - 1" reference; a variant's run without a fault has
// the same events.csv as its plain twin. No Python runs here.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "app/report/faults.h"
#include "app/runs/runs.h"
#include "core/config.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage::report {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::ScratchDir;
using bioforage::testing::WriteFile;

using Thresholds = std::vector<std::vector<float>>;  // per robot, B Y R V

struct Synthetic {
  std::string id;
  int robots = 4;
  int cycles = 20;
  std::string variant;
  std::string fault;
  std::string kill_agent;
  int killed = -1;       // the robot the record shows gone ...
  int death_after = -1;  // ... after this Rw (its telemetry of this Rw is missing)
  std::function<double(int)> rw_time;
  std::function<Thresholds(int)> thresholds;  // after Rw k; an empty row: no telemetry
};

ReportRun WriteRun(const std::string& dir, const Synthetic& s) {
  config::Experiment c = DefaultExperiment();  // A1, targets B, Y, R, V
  c.set_robots(s.robots);
  c.set_cycles(s.cycles);
  const fs::path run_dir = fs::path(dir) / s.id;
  fs::create_directories(run_dir);
  RecordWriter w((run_dir / "run.pb").string());
  record::RecordEntry h;
  *h.mutable_header()->mutable_config() = c;
  w.Write(h);
  for (int k = 1; k <= s.cycles; ++k) {
    record::RecordEntry e;
    e.mutable_cycle()->set_cycle(k);
    e.mutable_cycle()->set_rw_time_s(s.rw_time(k));
    w.Write(e);
    if (k == s.death_after) {
      record::RecordEntry l;
      l.mutable_liveness()->set_robot_id(s.killed);
      l.mutable_liveness()->set_alive(false);
      w.Write(l);
    }
    const Thresholds th = s.thresholds(k);
    for (int r = 0; r < s.robots; ++r) {
      if (th[r].empty()) continue;
      record::RecordEntry t;
      t.mutable_telemetry()->set_robot_id(r);
      t.mutable_telemetry()->set_cycle(k);
      for (int col : {config::BLUE, config::YELLOW, config::RED, config::VIOLET}) {
        t.mutable_telemetry()->add_colour(static_cast<config::Colour>(col));
      }
      for (float v : th[r]) t.mutable_telemetry()->add_threshold(v);
      w.Write(t);
    }
  }
  record::RecordEntry end;
  end.mutable_end()->set_cycles_completed(s.cycles);
  end.mutable_end()->set_reason("cycles done");
  w.Write(end);
  WriteFile((run_dir / "axes.json").string(), "{\"variant\": \"" + s.variant + "\", \"fault\": \"" +
                                                  s.fault + "\", \"kill_agent\": \"" +
                                                  s.kill_agent + "\"}\n");
  WriteFile((run_dir / "events.csv").string(), "kind,cycle\nrw," + std::to_string(s.cycles) + "\n");
  ReportRun run;
  run.id = s.id;
  run.dir = run_dir.string();
  run.metrics.arena = "A1";
  run.metrics.robots = s.robots;
  run.metrics.alpha = 1.0;
  run.metrics.seed = 1;
  return run;
}

Thresholds OneEach(int k) {
  Thresholds t = {{22, 0, 0, 0}, {0, 22, 0, 0}, {0, 0, 22, 0}, {0, 0, 0, 22}};
  if (k > 5) t[2].clear();               // robot 2 is dead after Rw 5
  if (k >= 7) t[0] = {22, 0, 15.8f, 0};  // robot 0 attracted to red again after Rw 7
  return t;
}

TEST(FaultsReport, RecoveryMeasuresOfAKilledSpecialist) {
  ScratchDir dir("faults-report");
  ReportInput input;
  Synthetic killed;
  killed.id = "A1-r4-BYRV-a1.0-s1-hunger-kill2";
  killed.variant = "hunger";
  killed.fault = "kill2";
  // An old record's axes.json with kill_agent (a spec may no longer give it; the record still
  // reads). The launcher saw Rw 4; the agent was gone after Rw 5.
  killed.kill_agent = "2@4";
  killed.killed = 2;
  killed.death_after = 5;
  killed.rw_time = [](int k) { return k <= 5 ? 1.0 : k == 6 ? 50.0 : 10.0; };
  killed.thresholds = OneEach;
  input.runs.push_back(WriteRun(dir.path(), killed));
  Synthetic three;  // the plain three-robot colony, late Rw time 5 s
  three.id = "A1-r3-BYRV-a1.0-s1-none";
  three.robots = 3;
  three.fault = "none";
  three.rw_time = [](int) { return 5.0; };
  three.thresholds = [](int) { return Thresholds{{22, 0, 0, 22}, {0, 22, 0, 0}, {0, 0, 22, 0}}; };
  input.runs.push_back(WriteRun(dir.path(), three));
  Synthetic twin = three;  // the mechanism's run without a fault: the same events
  twin.id = "A1-r3-BYRV-a1.0-s1-hunger-none";
  twin.variant = "hunger";
  input.runs.push_back(WriteRun(dir.path(), twin));

  const std::vector<FaultRun> runs = AnalyseFaults(input);
  ASSERT_EQ(runs.size(), 3u);
  const FaultRun& f = runs[0];
  EXPECT_EQ(f.fault_cycle, 5);
  EXPECT_EQ(f.killed, 2);
  EXPECT_EQ(f.orphaned, (std::vector<int>{config::RED}));
  EXPECT_TRUE(f.recovered);
  EXPECT_DOUBLE_EQ(f.resume_s, 50.0);
  EXPECT_EQ(f.adopted_cycle, 7);
  EXPECT_DOUBLE_EQ(f.adopted_s, 60.0);  // Rw 6 and 7
  EXPECT_DOUBLE_EQ(f.before, 1.0);
  EXPECT_DOUBLE_EQ(f.during, 30.0);  // cycles 6 and 7
  EXPECT_DOUBLE_EQ(f.after, 10.0);   // the last 10 cycles
  EXPECT_DOUBLE_EQ(f.survivors_late, 5.0);
  EXPECT_TRUE(f.dead_seen);
  EXPECT_FALSE(f.restarted);
  EXPECT_EQ(runs[1].fault_cycle, 0);
  EXPECT_EQ(runs[2].same_events, 1);
  EXPECT_EQ(runs[1].same_events, -1);  // the plain run is the reference

  const std::string md = FaultsMarkdown(runs, kFaultsFigure, "");
  EXPECT_NE(md.find("**kill2**: `--kill-agent 2@4`"), std::string::npos) << md;
  // 1 run, recovered 1/1, resumes 50 s, adopted after 2 cycles (60 s), before 1, during 30,
  // after 10, efficiency 0.1, vs R - 1 0.5.
  EXPECT_NE(md.find("| A1 | 4 | kill2 | STM, hunger | 1 | 1/1 | 50.0 | 2.0 | 60 | 1.0 | 30.0 | "
                    "10.0 | 0.10 | 0.50 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| A1-r4-BYRV-a1.0-s1-hunger-kill2 | 5 | 2 | R | cycles done | 20 | 50.0 | "
                    "Rw 7 |"),
            std::string::npos)
      << md;
  const size_t twin_row = md.find("| A1 | 3 | none | STM, hunger | 1 |");
  ASSERT_NE(twin_row, std::string::npos) << md;
  const std::string row = md.substr(twin_row, md.find('\n', twin_row) - twin_row);
  EXPECT_NE(row.find("| 1/1 |"), std::string::npos) << row;  // events = plain's
}

}  // namespace
}  // namespace bioforage::report
