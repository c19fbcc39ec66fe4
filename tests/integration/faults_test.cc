// The fault schedule (bioforage run --faults, docs/faults.md) end to end: each kind of fault once
// (an agent, the supervisor and the world killed and restarted; an agent, the world and the
// supervisor paused), each run ending complete with every Rw counted once, in order, and every
// fault a row of events.csv and a Fault entry of the record. The launcher owns every process
// (process/child.h); each test runs on its own DDS domain and waits only for exits, with deadlines.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::CountLines;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;
using testing::UniqueDomain;

struct FaultRun {
  int exit = -1;
  std::string log, events, world_log;
  std::vector<int> cycles;          // the record's Cycle entries, in order
  std::vector<std::string> faults;  // "kill:world", ... from the record
  int summary_cycles = -1;
  bool record_whole = false;
};

FaultRun RunWithFaults(const std::string& args, const std::string& spec, double timeout_s = 150) {
  ScratchDir dir("faults");
  const std::string out = dir.path() + "/out";
  FaultRun r;
  const std::string log = dir.path() + "/launcher.log";
  r.exit = RunCommand(BinDir() + "/bioforage run " + args + " --faults \"" + spec + "\" --out " +
                          out + " --domain " + std::to_string(UniqueDomain()) +
                          " --quiet --no-pictures --max-sim-time 3000",
                      log, timeout_s);
  r.log = ReadFile(log);
  r.events = ReadFile(out + "/events.csv");
  r.world_log = ReadFile(out + "/logs/world.log");
  r.record_whole = ReadRecord(out + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_cycle()) r.cycles.push_back(e.cycle().cycle());
    if (e.has_fault()) r.faults.push_back(e.fault().action() + ":" + e.fault().process());
  });
  r.summary_cycles = testing::ReadJson(out + "/summary.json").at("cycles_completed").get<int>();
  return r;
}

// Every Rw 1..n once, in order: in the record, in events.csv and in summary.json.
void ExpectContinuous(const FaultRun& r, int n) {
  EXPECT_EQ(r.exit, kExitOk) << r.log;
  EXPECT_TRUE(r.record_whole);
  std::vector<int> want;
  for (int k = 1; k <= n; ++k) want.push_back(k);
  EXPECT_EQ(r.cycles, want);
  EXPECT_EQ(CountLines(r.events, "rw,"), n) << r.events;
  EXPECT_EQ(r.summary_cycles, n);
}

void ExpectFaults(const FaultRun& r, const std::vector<std::string>& kinds) {
  for (const std::string& kind : kinds) {
    EXPECT_EQ(CountLines(r.events, kind + ","), 1) << kind << "\n" << r.events;
    int recorded = 0;
    for (const std::string& f : r.faults) recorded += f == kind;
    EXPECT_EQ(recorded, 1) << kind;
  }
}

TEST(IntegrationFaultsTest, AKilledAgentRestartedResumesItsState) {
  const FaultRun r = RunWithFaults("--robots 3 --cycles 5 --seed 4",
                                   "kill agent-1 @cycle 2; restart agent-1 @+1s");
  ExpectContinuous(r, 5);
  ExpectFaults(r, {"kill:agent-1", "restart:agent-1"});
  EXPECT_NE(r.log.find("from its state saved at the last Rw"), std::string::npos) << r.log;
  EXPECT_NE(r.world_log.find("agent 1 joined at tick"), std::string::npos) << r.world_log;
}

TEST(IntegrationFaultsTest, AKilledSupervisorRestartedCountsEveryCycleOnce) {
  const FaultRun r = RunWithFaults("--robots 3 --cycles 5 --seed 5",
                                   "kill supervisor @cycle 2; restart supervisor @+1s");
  ExpectContinuous(r, 5);
  ExpectFaults(r, {"kill:supervisor", "restart:supervisor", "resumed:supervisor"});
}

TEST(IntegrationFaultsTest, AKilledWorldRestartedGoesOnFromItsCheckpoint) {
  const FaultRun r =
      RunWithFaults("--robots 3 --cycles 5 --seed 6", "kill world @cycle 2; restart world @+1s");
  ExpectContinuous(r, 5);
  ExpectFaults(r, {"kill:world", "restart:world"});
  EXPECT_NE(r.world_log.find("from the checkpoint of tick"), std::string::npos) << r.world_log;
}

TEST(IntegrationFaultsTest, APausedAgentIsDroppedAndRejoinsWhenContinued) {
  // Paused longer than agent_timeout_s (3 s): the world drops it, then takes it back. Paced to
  // the wall clock (--realtime), so the run's length does not depend on the machine's speed: a Rw
  // is 20-35 s of simulated time before the robots specialise (seed 7: Rw 1 at 23 s, Rw 2 at
  // 56 s), against the 4 s pause and the rejoin about 5 s of simulated time after the pause
  // began. As fast as the processes go, a quiet machine ran 9 cycles in 4.3 s and ended before
  // the rejoin. Paused at tick 20 (1 s into Rw 1), so Rw 1 spans the drop and the rejoin and Rw 2
  // is a whole cycle with the rejoined agent: two cycles of wall time, where a pause at Rw 1
  // needed a third.
  const FaultRun r =
      RunWithFaults("--robots 3 --cycles 2 --seed 7 --realtime", "pause agent-2 @tick 20 for 4s");
  ExpectContinuous(r, 2);
  ExpectFaults(r, {"pause:agent-2", "continue:agent-2"});
  size_t dropped = r.world_log.find("agent 2 silent");
  if (dropped == std::string::npos) dropped = r.world_log.find("agent 2 is gone");
  ASSERT_NE(dropped, std::string::npos) << r.world_log << r.log;
  EXPECT_NE(r.world_log.find("agent 2 joined at tick", dropped), std::string::npos) << r.world_log;
}

// The default experiment with the world and the supervisor lost after 4 s of silence (not 15 s),
// so a pause of 8 s is past the deadline.
std::string ShortPeerTimeout(const ScratchDir& dir) {
  const std::string path = dir.path() + "/short-peer-timeout.textproto";
  testing::WriteFile(
      path, ReadFile(testing::DataDir() + "/default.textproto") + "timing { peer_timeout_s: 4 }\n");
  return path;
}

TEST(IntegrationFaultsTest, APausedWorldIsLostThenRejoinsWithoutDroppingItsAgents) {
  ScratchDir dir("faults-cfg");
  const FaultRun r = RunWithFaults("--config " + ShortPeerTimeout(dir) + " --robots 3 --cycles 3",
                                   "pause world @cycle 1 for 8s");
  ExpectContinuous(r, 3);
  ExpectFaults(r, {"pause:world", "continue:world", "lost:world", "rejoined:world"});
  // The world was the one asleep: it keeps every agent (DDS's expired view of them is ignored).
  EXPECT_NE(r.world_log.find("the world was asleep"), std::string::npos) << r.world_log;
  EXPECT_EQ(r.world_log.find(" is gone ("), std::string::npos) << r.world_log;
  EXPECT_EQ(r.world_log.find(" silent for "), std::string::npos) << r.world_log;
}

TEST(IntegrationFaultsTest, APausedSupervisorIsLostThenRejoinsCountingNoCycleTwice) {
  ScratchDir dir("faults-cfg");
  const FaultRun r = RunWithFaults("--config " + ShortPeerTimeout(dir) + " --robots 3 --cycles 3",
                                   "pause supervisor @cycle 1 for 8s");
  ExpectContinuous(r, 3);
  ExpectFaults(
      r, {"pause:supervisor", "continue:supervisor", "lost:supervisor", "rejoined:supervisor"});
  EXPECT_NE(r.world_log.find("the supervisor is back"), std::string::npos) << r.world_log;
}

TEST(IntegrationFaultsTest, ABadScheduleExitsTwoNamingTheEvent) {
  ScratchDir dir("faults-bad");
  const std::string log = dir.path() + "/log";
  EXPECT_EQ(RunCommand(BinDir() +
                           "/bioforage run --faults \"kill world @cycle 1; kill agent-7 "
                           "@cycle 2\" --out " +
                           dir.path() + "/o",
                       log, 60),
            kExitBadInput);
  EXPECT_NE(ReadFile(log).find("fault 2 ('kill agent-7 @cycle 2')"), std::string::npos)
      << ReadFile(log);
  testing::WriteFile(dir.path() + "/f", "kill world @cycle 1\npause world @cycle 2\n");
  EXPECT_EQ(RunCommand(BinDir() + "/bioforage run --faults-file " + dir.path() + "/f --out " +
                           dir.path() + "/o",
                       log, 60),
            kExitBadInput);
  EXPECT_NE(ReadFile(log).find("pause needs 'for DURATION'"), std::string::npos) << ReadFile(log);
}

}  // namespace
}  // namespace bioforage
