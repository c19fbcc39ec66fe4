// The loss of a specialist, as the shipped configs run it: with the hunger mechanism
// (configs/fault-tolerance.textproto) four robots in A1 lose robot 1, the red specialist, after
// Rw 40 and still complete 80 cycles; the same experiment without the mechanism (hunger_after_s
// 0) cannot recover and the supervisor's stall detector ends the run by itself, "stalled", exit
// 3, naming the colour no live robot is attracted to. That config keeps the retrieval rule before
// the leave move existed (specialists wait on their targets). Robot 1's colour is held by it
// alone at Rw 40 (robot 2's violet is still above I_ina for the blue specialist, so its loss
// orphans none; docs/results.md, "Fault tolerance"). Each run on its own domain; deadlines below
// the ctest timeout.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/exit_codes.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::ReadFile;
using testing::ReadJson;
using testing::RunCommand;
using testing::ScratchDir;
using testing::SourceDir;
using testing::UniqueDomain;

// `bioforage run ARGS --out OUT` on a fresh domain; its exit code.
int RunFault(const std::string& args, const std::string& out, double timeout_s) {
  return RunCommand(BinDir() + "/bioforage run " + args + " --out " + out + " --domain " +
                        std::to_string(UniqueDomain()) + " --quiet --no-pictures",
                    out + ".log", timeout_s);
}

TEST(FaultToleranceTest, WithHungerTheColonyCompletesItsCyclesAfterLosingItsRedSpecialist) {
  ScratchDir dir("faulttol");
  const std::string out = dir.path() + "/hunger";
  const int rc = RunFault("--config " + SourceDir() +
                              "/configs/fault-tolerance.textproto --kill-agent 1@40 --cycles 80",
                          out, 280);
  ASSERT_EQ(rc, kExitOk) << ReadFile(out + ".log");
  const auto summary = ReadJson(out + "/summary.json");
  EXPECT_EQ(summary["cycles_completed"], 80) << summary.dump(1);
  EXPECT_EQ(summary["end_reason"], "cycles done");
  EXPECT_FALSE(std::filesystem::exists(out + "/stall.json"));
}

TEST(FaultToleranceTest, WithoutItTheStallDetectorEndsTheRunNamingTheOrphanedColour) {
  ScratchDir dir("faultstall");
  const std::string out = dir.path() + "/nohunger";
  std::string config = ReadFile(SourceDir() + "/configs/fault-tolerance.textproto");
  const std::string hunger = "hunger_after_s: 120";
  ASSERT_NE(config.find(hunger), std::string::npos);
  config.replace(config.find(hunger), hunger.size(), "hunger_after_s: 0");
  // The detector after 150 s of simulated time without a Rw, not its default 600 s (12000 ticks
  // at the end of a run that had 9800 until the kill): still well above the longest Rw time of
  // an unbroken run (40.2 s, docs/results.md), and without hunger no threshold changes without
  // a Rw, so a run stalled for 150 s is stalled for good.
  ASSERT_EQ(config.find("stall_time_s"), std::string::npos);
  config += "stall_time_s: 150\n";
  testing::WriteFile(dir.path() + "/nohunger.textproto", config);
  const int rc = RunFault(
      "--config " + dir.path() + "/nohunger.textproto --kill-agent 1@40 --cycles 80", out, 280);
  const std::string log = ReadFile(out + ".log");
  ASSERT_EQ(rc, kExitStalled) << log;
  const auto summary = ReadJson(out + "/summary.json");
  EXPECT_EQ(summary["end_reason"], "stalled") << summary.dump(1);
  // The launcher kills after it sees Rw 40; with four specialists a cycle takes 4 ticks, so one
  // or two more Rw may come before the agent is gone.
  EXPECT_GE(summary["cycles_completed"], 40);
  EXPECT_LT(summary["cycles_completed"], 80);
  const auto stall = ReadJson(out + "/stall.json");
  ASSERT_FALSE(stall["unattracted"].empty()) << stall.dump(1);
  EXPECT_EQ(stall["last_rw_cycle"], summary["cycles_completed"]);
  EXPECT_EQ(stall["live_robots"], (nlohmann::json{0, 2, 3}));
  EXPECT_NE(log.find("no live robot is attracted to"), std::string::npos) << log;
}

}  // namespace
}  // namespace bioforage
