// The run log: events.csv rows, the record, and a summary.json that is valid JSON with unique
// keys and the fields docs/outputs.md promises.
#include <gtest/gtest.h>

#include <string>

#include "core/config.h"
#include "core/record_io.h"
#include "supervisor/run_log.h"
#include "tests/util/test_util.h"

namespace bioforage::supervisor {
namespace {

using testing::ReadFile;

TEST(RunLogTest, WritesEventsRecordAndAValidSummary) {
  testing::ScratchDir dir("runlog");
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  cfg.set_cycles(1);
  {
    RunLog log(dir.path(), cfg, 42);
    // Written at once, so a run that dies early still has a summary.
    ASSERT_NE(ReadFile(dir.path() + "/summary.json").find("\"finished\": false"),
              std::string::npos);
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
    t.thresholds = {21.8f, 19.4f, 21.8f, 19.4f};
    log.OnTelemetry(t);
    log.Finish("cycles done", 31, 1.5, 0.25);
  }
  const std::string events = ReadFile(dir.path() + "/events.csv");
  EXPECT_EQ(events,
            "kind,cycle,tick,sim_time_s,robot,target,colour,sequence_pos,rw_time_s\n"
            "retrieval,1,0,0.000,0,0,B,0,\n"
            "retrieval,1,10,0.500,1,1,Y,1,\n"
            "retrieval,1,20,1.000,0,2,R,2,\n"
            "retrieval,1,30,1.500,1,3,V,3,\n"
            "rw,1,30,1.500,,,,,1.500\n");
  // The summary parses as JSON with no key given twice, and has what the docs promise.
  const std::string check =
      "/usr/bin/python3 -c \"import json,sys\n"
      "def pairs(p):\n"
      "  keys=[k for k,_ in p]\n"
      "  assert len(keys)==len(set(keys)), keys\n"
      "  return dict(p)\n"
      "d=json.load(open(sys.argv[1]), object_pairs_hook=pairs)\n"
      "assert d['cycles_completed']==1 and d['robot_count']==2 and d['seed']==1, d\n"
      "assert d['finished'] is True and d['end_reason']=='cycles done'\n"
      "assert len(d['robots'])==2 and d['robots'][0]['thresholds']['B']>21.7\n"
      "assert d['robots'][0]['retrieved']=={'B':1,'Y':0,'R':1,'V':0}\n"
      "assert d['cycles'][0]['distance_m']==[2.0,2.0] and d['domain']==42\n"
      "assert d['solution']=='R_{B,R} - R_{Y,V}', d['solution']\n"
      "\" " +
      dir.path() + "/summary.json";
  EXPECT_EQ(testing::RunCommand(check, dir.path() + "/check.log"), 0)
      << ReadFile(dir.path() + "/check.log") << ReadFile(dir.path() + "/summary.json");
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
