// The run log: events.csv rows, the record, and a summary.json that is valid JSON with unique
// keys and the fields docs/outputs.md promises.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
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

// The final summary of the run below has what docs/outputs.md promises.
void ExpectFinalSummary(const Json& d, const config::Experiment& cfg) {
  EXPECT_EQ(d.at("format"), "bioforage-summary/1");
  EXPECT_EQ(d.at("cycles_completed"), 1);
  EXPECT_EQ(d.at("robot_count"), 2);
  EXPECT_EQ(d.at("seed"), 1);
  EXPECT_EQ(d.at("finished"), true);
  EXPECT_EQ(d.at("end_reason"), "cycles done");
  EXPECT_EQ(d.at("domain"), 42);
  EXPECT_DOUBLE_EQ(d.at("wall_time_s").get<double>(), 0.25);
  ASSERT_EQ(d.at("robots").size(), 2u);
  // Thresholds are floats written as doubles: they read back exactly.
  EXPECT_EQ(d.at("robots")[0].at("thresholds").at("B").get<double>(), static_cast<double>(21.8f));
  EXPECT_EQ(d.at("robots")[0].at("retrieved"), Json({{"B", 1}, {"Y", 0}, {"R", 1}, {"V", 0}}));
  EXPECT_EQ(d.at("robots")[0].at("telemetry_cycle"), 1);
  EXPECT_EQ(d.at("robots")[1].at("telemetry_cycle"), -1);
  EXPECT_EQ(d.at("cycles")[0].at("distance_m"), Json({2.0, 2.0}));
  EXPECT_EQ(d.at("cycles")[0].at("retrievals").size(), 4u);
  EXPECT_EQ(d.at("solution"), "R_{B,R} - R_{Y,V}");
  // D(k), k = 0 (every threshold at vth_initial) and k = 1 (robot 0's telemetry; robot 1 has
  // none and keeps its initial thresholds): metrics::DiversityOverCycles.
  const auto& dk = d.at("diversity").at("values");
  ASSERT_EQ(dk.size(), 2u);
  const metrics::DiversitySeries expected = metrics::DiversityOverCycles(
      {{t_thresholds(), {}}}, {4, 4}, cfg.brain().vth_initial(), cfg.brain().i_ina());
  EXPECT_EQ(dk[0].get<double>(), expected.diversity[0]);
  EXPECT_EQ(dk[1].get<double>(), expected.diversity[1]);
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
