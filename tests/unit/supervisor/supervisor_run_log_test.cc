// The run log: events.csv rows, the record, and a summary.json that is valid JSON with unique
// keys and the fields docs/outputs.md promises.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/record_io.h"
#include "supervisor/run_log.h"
#include "tests/util/test_util.h"

namespace bioforage::supervisor {
namespace {

using testing::ReadFile;
using Json = nlohmann::json;

// Parses JSON, failing the test for a key given twice in one object.
Json ParseUniqueKeys(const std::string& text) {
  std::vector<std::set<std::string>> objects;
  return Json::parse(text, [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) objects.emplace_back();
    if (event == Json::parse_event_t::object_end) objects.pop_back();
    if (event == Json::parse_event_t::key) {
      const std::string key = parsed.get<std::string>();
      EXPECT_TRUE(objects.back().insert(key).second) << "key given twice: " << key;
    }
    return true;
  });
}

std::vector<float> t_thresholds() { return {21.8f, 19.4f, 21.8f, 19.4f}; }

// The lines of DIR/cycles.jsonl, parsed.
std::vector<Json> CycleLines(const std::string& dir) {
  std::vector<Json> lines;
  std::istringstream in(ReadFile(dir + "/cycles.jsonl"));
  for (std::string line; std::getline(in, line);) lines.push_back(ParseUniqueKeys(line));
  return lines;
}

// The final summary of the run below has what docs/outputs.md promises.
void ExpectFinalSummary(const Json& d, const config::Experiment& cfg) {
  EXPECT_EQ(d.at("format"), "bioforage-summary/3");
  EXPECT_EQ(d.at("cycles_completed"), 1);
  EXPECT_EQ(d.at("robot_count"), 2);
  EXPECT_EQ(d.at("seed"), 1);
  EXPECT_EQ(d.at("finished"), true);
  EXPECT_EQ(d.at("end_reason"), "cycles done");
  EXPECT_EQ(d.at("domain"), 42);
  EXPECT_DOUBLE_EQ(d.at("wall_time_s").get<double>(), 0.25);
  EXPECT_EQ(d.at("files").at("cycles"), "cycles.jsonl");
  EXPECT_EQ(d.at("files").at("cycles_written"), 1);
  ASSERT_EQ(d.at("robots").size(), 2u);
  // Thresholds are floats written as doubles: they read back exactly.
  EXPECT_EQ(d.at("robots")[0].at("thresholds").at("B").get<double>(), static_cast<double>(21.8f));
  EXPECT_EQ(d.at("robots")[0].at("retrieved"), Json({{"B", 1}, {"Y", 0}, {"R", 1}, {"V", 0}}));
  EXPECT_EQ(d.at("robots")[0].at("telemetry_cycle"), 1);
  EXPECT_EQ(d.at("robots")[1].at("telemetry_cycle"), -1);
  EXPECT_FALSE(d.contains("cycles")) << "the cycles are in cycles.jsonl";
  EXPECT_EQ(d.at("solution"), "R_{B,R} - R_{Y,V}");
  EXPECT_EQ(d.at("specialisation").at("latest"), 1.0);
  // D(k), k = 0 (every threshold at vth_initial) and k = 1 (robot 0's telemetry; robot 1 has
  // none and keeps its initial thresholds): metrics::DiversityOverCycles.
  const metrics::DiversitySeries expected = metrics::DiversityOverCycles(
      {{t_thresholds(), {}}}, {4, 4}, cfg.brain().vth_initial(), cfg.brain().i_ina());
  EXPECT_EQ(d.at("diversity").at("start").get<double>(), expected.diversity[0]);
  EXPECT_EQ(d.at("diversity").at("latest").get<double>(), expected.diversity[1]);
  EXPECT_EQ(d.at("diversity").at("cycle"), 1);
  EXPECT_EQ(d.at("diversity").at("rise_time_cycles"), expected.rise);
}

TEST(RunLogTest, WritesEventsRecordAndAValidSummary) {
  testing::ScratchDir dir("runlog");
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  cfg.set_cycles(1);
  {
    RunLog log(dir.path(), cfg, 42);
    // Written at once, so a run that dies early still has a summary.
    const Json first = ParseUniqueKeys(ReadFile(dir.path() + "/summary.json"));
    EXPECT_EQ(first.at("finished"), false);
    EXPECT_EQ(first.at("end_reason"), "running");
    std::vector<RobotTick> robots(2);
    robots[0].alive = robots[1].alive = true;
    Sequencer seq(cfg);
    for (int pos = 0; pos < 4; ++pos) {
      robots[pos % 2].travelled_m += 1.0;
      log.OnTick(pos * 10, pos * 0.5, seq.active_target(), 0, robots);
      const auto r =
          seq.Step(pos * 10, pos * 0.5, {pos % 2}, {robots[0].travelled_m, robots[1].travelled_m});
      ASSERT_TRUE(r.retrieval);
      log.OnRetrieval(*r.retrieval);
      if (r.rw) log.OnRw(*r.rw);
    }
    TelemetryEntry t;
    t.robot = 0;
    t.cycle = 1;
    t.colours = {1, 2, 3, 4};
    t.thresholds = t_thresholds();
    log.OnTelemetry(t);
    log.Finish("cycles done", 31, 1.5, 0.25);
    EXPECT_THROW(log.Finish("no such reason", 31, 1.5, 0.25), std::invalid_argument);
  }
  const std::string events = ReadFile(dir.path() + "/events.csv");
  EXPECT_EQ(events,
            "kind,cycle,tick,sim_time_s,robot,target,colour,sequence_pos,rw_time_s\n"
            "retrieval,1,0,0.000,0,0,B,0,\n"
            "retrieval,1,10,0.500,1,1,Y,1,\n"
            "retrieval,1,20,1.000,0,2,R,2,\n"
            "retrieval,1,30,1.500,1,3,V,3,\n"
            "rw,1,30,1.500,,,,,1.500\n");
  ExpectFinalSummary(ParseUniqueKeys(ReadFile(dir.path() + "/summary.json")), cfg);
  // One line for the Rw, written at the end (robot 1 never sent its telemetry).
  const std::vector<Json> lines = CycleLines(dir.path());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].at("cycle"), 1);
  EXPECT_EQ(lines[0].at("distance_m"), Json({2.0, 2.0}));
  EXPECT_EQ(lines[0].at("retrievals").size(), 4u);
  EXPECT_EQ(lines[0].at("solution"), "R_{B,R} - R_{Y,V}");
  EXPECT_EQ(lines[0].at("specialisation"), 1.0);
  const metrics::DiversitySeries expected = metrics::DiversityOverCycles(
      {{t_thresholds(), {}}}, {4, 4}, cfg.brain().vth_initial(), cfg.brain().i_ina());
  EXPECT_EQ(lines[0].at("diversity").get<double>(), expected.diversity[1]);
  // The record reads back: header, poses, four retrievals, the cycle, telemetry, the end.
  int retrievals = 0, cycles = 0, ends = 0, telemetry = 0;
  EXPECT_TRUE(ReadRecord(dir.path() + "/run.pb", [&](const record::RecordEntry& e) {
    retrievals += e.has_retrieval();
    cycles += e.has_cycle();
    ends += e.has_end();
    telemetry += e.has_telemetry();
  }));
  EXPECT_EQ(retrievals, 4);
  EXPECT_EQ(cycles, 1);
  EXPECT_EQ(telemetry, 1);
  EXPECT_EQ(ends, 1);
}

}  // namespace
}  // namespace bioforage::supervisor

namespace bioforage::supervisor {
namespace {

// Drives a run log through `cycles` Rw of a two-robot run, each robot taking two targets; robot
// 0's telemetry arrives for every Rw, robot 1's only when `robot1_reports`.
struct Drive {
  explicit Drive(const config::Experiment& cfg) : seq(cfg), robots(2) {
    robots[0].alive = robots[1].alive = true;
  }
  Sequencer seq;
  std::vector<RobotTick> robots;
  int64_t tick = 0;
};
void DriveCycles(RunLog& log, Drive& drive, int cycles, bool robot1_reports) {
  Sequencer& seq = drive.seq;
  std::vector<RobotTick>& robots = drive.robots;
  int64_t& tick = drive.tick;
  while (seq.cycles_completed() < cycles && !seq.finished()) {
    const int robot = seq.sequence_pos() % 2;
    robots[robot].travelled_m += 0.5;
    log.OnTick(tick, tick * 0.1, seq.active_target(), seq.cycles_completed(), robots);
    const auto r =
        seq.Step(tick, tick * 0.1, {robot}, {robots[0].travelled_m, robots[1].travelled_m});
    if (r.retrieval) log.OnRetrieval(*r.retrieval);
    if (r.rw) {
      log.OnRw(*r.rw);
      for (int id = 0; id < (robot1_reports ? 2 : 1); ++id) {
        log.OnTelemetry({id, r.rw->cycle, {1, 2, 3, 4}, {20.0f, 0.0f, 20.0f, 0.0f}, {}, {}});
      }
    }
    ++tick;
  }
}

TEST(RunLogTest, ALineWaitsForEveryRobotsTelemetryOrForTheWaitToPass) {
  testing::ScratchDir dir("runlog_wait");
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  cfg.set_cycles(6);
  RunLogOptions options;
  options.telemetry_wait_cycles = 3;
  RunLog log(dir.path(), cfg, 7, options);
  Drive drive(cfg);
  DriveCycles(log, drive, 2, true);
  EXPECT_EQ(log.cycles_written(), 2) << "every robot reported: written at once";
  DriveCycles(log, drive, 5, false);
  // Robot 1 is silent from Rw 3: the line of Rw k waits until Rw k + 3.
  EXPECT_EQ(log.cycles_completed(), 5);
  EXPECT_EQ(log.cycles_written(), 2);
  DriveCycles(log, drive, 6, false);
  EXPECT_EQ(log.cycles_written(), 3);
  log.Finish("cycles done", 100, 10.0, 1.0);
  EXPECT_EQ(log.cycles_written(), 6);
  EXPECT_EQ(CycleLines(dir.path()).size(), 6u);
}

TEST(RunLogTest, TheSummaryStaysSmallAndIsRewrittenAtMostEverySummaryInterval) {
  testing::ScratchDir dir("runlog_long");
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  cfg.set_cycles(2000);
  RunLogOptions options;
  options.summary_every_s = 3600.0;  // not again during this test
  RunLog log(dir.path(), cfg, 7, options);
  const std::string first = ReadFile(dir.path() + "/summary.json");
  Drive drive(cfg);
  DriveCycles(log, drive, 2000, true);
  EXPECT_EQ(ReadFile(dir.path() + "/summary.json"), first) << "rewritten within the interval";
  log.Finish("cycles done", 8000, 800.0, 1.0);
  const std::string summary = ReadFile(dir.path() + "/summary.json");
  EXPECT_LT(summary.size(), 8000u) << "the summary does not grow with the cycles";
  const Json d = ParseUniqueKeys(summary);
  EXPECT_EQ(d.at("cycles_completed"), 2000);
  EXPECT_EQ(d.at("files").at("cycles_written"), 2000);
  const std::vector<Json> lines = CycleLines(dir.path());
  ASSERT_EQ(lines.size(), 2000u);
  EXPECT_EQ(lines.back().at("cycle"), 2000);
  EXPECT_EQ(lines.back().at("diversity"), d.at("diversity").at("latest"));
  EXPECT_EQ(lines.back().at("solution"), d.at("solution"));
}

// An Rw of cycle k at tick 100 k, for the resume and write-error tests.
RwEvent RwOfCycle(int k) {
  RwEvent rw;
  rw.cycle = k;
  rw.tick = 100 * k;
  rw.sim_time = 5.0 * k;
  rw.rw_time_s = 5.0;
  rw.distance_m = {1.0, 1.0};
  rw.retrievers = {0, 1, 0, 1};
  rw.colours = {1, 2, 3, 4};
  return rw;
}

config::Experiment TwoRobots() {
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  return cfg;
}

TEST(RunLogTest, ResumedAnRwWhoseRowTheSupervisorBeforeWroteIsNotWrittenTwice) {
  testing::ScratchDir dir("runlog_resume");
  const config::Experiment cfg = TwoRobots();
  {
    RunLog log(dir.path(), cfg, 7);
    log.OnRw(RwOfCycle(1));
  }
  // Killed between the row of Rw 2 and its record entry.
  {
    std::ofstream events(dir.path() + "/events.csv", std::ios::app);
    events << "rw,2,200,10.000,,,,,5.000\n";
  }
  RunLog log(dir.path(), cfg, 7, RunLogOptions(), RunLog::Open::kResume);
  EXPECT_EQ(log.cycles_completed(), 1);
  log.OnRw(RwOfCycle(2));
  log.OnRw(RwOfCycle(3));
  const std::string events = ReadFile(dir.path() + "/events.csv");
  EXPECT_EQ(testing::CountLines(events, "rw,2,"), 1) << events;
  EXPECT_EQ(testing::CountLines(events, "rw,3,"), 1) << events;
  std::vector<int> cycles;
  ReadRecord(dir.path() + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_cycle()) cycles.push_back(e.cycle().cycle());
  });
  EXPECT_EQ(cycles, (std::vector<int>{1, 2, 3}));
}

TEST(RunLogTest, AFileThatCannotBeWrittenEndsTheSummaryNamingItAndItsErrno) {
  testing::ScratchDir dir("runlog_full");
  RunLog log(dir.path(), TwoRobots(), 7);
  log.OnRw(RwOfCycle(1));
  const WriteError error(dir.path() + "/run.pb", ENOSPC);
  EXPECT_EQ(std::string(error.what()),
            "cannot write " + dir.path() + "/run.pb: " + std::strerror(ENOSPC));
  ASSERT_TRUE(log.FinishWriteFailed(error, 101, 5.0, 1.0));
  const Json d = ParseUniqueKeys(ReadFile(dir.path() + "/summary.json"));
  EXPECT_EQ(d.at("finished"), true);
  EXPECT_EQ(d.at("end_reason"), "write failed");
  EXPECT_EQ(d.at("cycles_completed"), 1);
  EXPECT_EQ(d.at("write_error").at("file"), dir.path() + "/run.pb");
  EXPECT_EQ(d.at("write_error").at("errno"), ENOSPC);
  EXPECT_EQ(d.at("write_error").at("error"), std::strerror(ENOSPC));
}

}  // namespace
}  // namespace bioforage::supervisor
