// bioforage run --mcap: the run's run.mcap read whole by an MCAP reader that is not ours,
// @mcap/core from the npm registry under Node.js (tests/integration/mcap_reader.mjs, installed
// into the build tree by the ctest fixture mcap_reader), its channels' message counts checked
// against the counts of the run's own record. The run is over DDS on loopback on its own domain.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::ReadFile;
using testing::RunCommand;

// What the MCAP must hold, counted from the record itself.
nlohmann::json ExpectedCounts(const std::string& record) {
  int robots = 0;
  int64_t poses = 0, cycles = 0, scene = 0, events = 0;
  std::vector<int64_t> thresholds;
  int active = -2;
  std::vector<bool> alive;
  ReadRecord(record, [&](const record::RecordEntry& e) {
    if (e.has_header() && robots == 0) {
      robots = e.header().config().robots();
      thresholds.assign(robots, 0);
    }
    if (e.has_poses()) {
      ++poses;
      std::vector<bool> now(robots, false);
      for (const auto& r : e.poses().robot()) now[r.robot_id()] = r.alive();
      // The scene is drawn again whenever the active target or a robot's liveness changes.
      if (e.poses().active_target() != active || now != alive) ++scene;
      active = e.poses().active_target();
      alive = now;
    }
    if (e.has_cycle()) ++cycles;
    if (e.has_telemetry()) ++thresholds.at(e.telemetry().robot_id());
    if (e.has_retrieval() || e.has_cycle() || e.has_fault() || e.has_liveness() || e.has_end()) {
      ++events;
    }
  });
  return {{"robots", robots},
          {"poses", poses},
          {"cycles", cycles},
          {"scene", scene},
          {"events", events},
          {"thresholds", thresholds},
          {"schemas",
           {{"/scene", "foxglove.SceneUpdate"},
            {"/tf", "foxglove.FrameTransforms"},
            {"/rw", "bioforage.Rw"},
            {"/events", "foxglove.Log"}}}};
}

// Runs the npm reader on `mcap` against `expected`; its output goes to `log`.
int ReadWithMcapCore(const std::string& mcap, const nlohmann::json& expected,
                     const std::string& dir, const std::string& log) {
  const std::string expected_path = dir + "/expected.json";
  testing::WriteFile(expected_path, expected.dump(1));
  return RunCommand(std::string("node ") + BIOFORAGE_MCAP_READER + " " + BIOFORAGE_NPM_DIR + " " +
                        mcap + " " + expected_path,
                    log, 120);
}

TEST(IntegrationMcapTest, TheRunsMcapReadsWholeWithTheRunsCounts) {
  testing::ScratchDir dir("mcap");
  const std::string out = dir.path() + "/D";
  ASSERT_EQ(RunCommand(BinDir() + "/bioforage run --robots 4 --cycles 5 --mcap --quiet " +
                           "--no-pictures --max-sim-time 2000 --domain " +
                           std::to_string(testing::UniqueDomain()) + " --out " + out,
                       dir.path() + "/run.log", 300),
            0)
      << ReadFile(dir.path() + "/run.log");
  ASSERT_TRUE(std::filesystem::exists(out + "/run.mcap")) << ReadFile(dir.path() + "/run.log");
  const nlohmann::json expected = ExpectedCounts(out + "/run.pb");
  EXPECT_EQ(expected["robots"], 4);
  EXPECT_EQ(expected["cycles"], 5);
  EXPECT_GT(expected["poses"].get<int>(), 10);
  const std::string log = dir.path() + "/reader.log";
  EXPECT_EQ(ReadWithMcapCore(out + "/run.mcap", expected, dir.path(), log), 0) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("0 failed"), std::string::npos) << ReadFile(log);

  // The same from `bioforage record`; and a count the file does not have fails the reader.
  const std::string again = dir.path() + "/again.mcap";
  ASSERT_EQ(RunCommand(BinDir() + "/bioforage record " + out + "/run.pb --mcap " + again,
                       dir.path() + "/record.log", 120),
            0)
      << ReadFile(dir.path() + "/record.log");
  EXPECT_NE(ReadFile(dir.path() + "/record.log").find("wrote " + again), std::string::npos);
  EXPECT_EQ(ReadWithMcapCore(again, expected, dir.path(), log), 0) << ReadFile(log);
  nlohmann::json wrong = expected;
  wrong["poses"] = expected["poses"].get<int>() + 1;
  EXPECT_EQ(ReadWithMcapCore(again, wrong, dir.path(), log), 1) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("FAILED: /tf"), std::string::npos) << ReadFile(log);
}

TEST(IntegrationMcapTest, RecordMcapOfNoRecordIsBadInput) {
  testing::ScratchDir dir("mcap-bad");
  const std::string bad = dir.path() + "/not.pb";
  testing::WriteFile(bad, "this is no record\n");
  const std::string log = dir.path() + "/record.log";
  EXPECT_EQ(RunCommand(BinDir() + "/bioforage record " + bad + " --mcap " + dir.path() + "/x.mcap",
                       log, 60),
            kExitBadInput)
      << ReadFile(log);
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/x.mcap"));
  EXPECT_NE(ReadFile(log).find("not.pb"), std::string::npos) << ReadFile(log);
}

}  // namespace
}  // namespace bioforage
