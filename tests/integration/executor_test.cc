// The two executors of the same steps: `bioforage run --executor inproc` (the world, supervisor
// and agent steps in one process, no DDS) and the DDS lockstep run of the same config and seed
// give a byte-identical events.csv, and cycles.jsonl, summary.json and the record identical apart
// from wall-clock fields (and the domain, which only the DDS run has). Several configs: the
// default, an LTM run, three robots in another arena, a run ended by --until-stable.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/exit_codes.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::DataDir;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;
using testing::UniqueDomain;

// `bioforage run ARGS --out OUT` with the executor; its exit code.
int Run(const std::string& args, const std::string& out, bool inproc) {
  const std::string executor =
      inproc ? " --executor inproc" : " --domain " + std::to_string(UniqueDomain());
  return RunCommand(
      BinDir() + "/bioforage run " + args + executor + " --quiet --no-pictures --out " + out,
      out + ".log", 240);
}

// A JSON document without the keys that differ between two runs of one config by nature: the
// wall clock, and the DDS domain.
nlohmann::json WithoutWallClock(nlohmann::json j) {
  for (const char* key : {"wall_time_s", "ticks_per_second", "domain"}) j.erase(key);
  return j;
}

std::vector<nlohmann::json> Lines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    out.push_back(WithoutWallClock(nlohmann::json::parse(line)));
  }
  return out;
}

// The record's entries as text, wall-clock fields and the domain cleared. The agents' telemetry
// arrives at a DDS supervisor in whatever order its samples come, so it is compared as a set
// (ordered by cycle and robot); every other entry in the order it was written.
struct RecordText {
  std::vector<std::string> entries;
  std::map<std::tuple<int, int>, std::string> telemetry;
  bool complete = false;
};

RecordText ReadRecordText(const std::string& path) {
  RecordText r;
  r.complete = ReadRecord(path, [&](const record::RecordEntry& e) {
    record::RecordEntry copy = e;
    if (copy.has_header()) {
      copy.mutable_header()->clear_domain();
      copy.mutable_header()->clear_started_utc();
    }
    if (copy.has_end()) copy.mutable_end()->clear_wall_time_s();
    if (copy.has_telemetry()) {
      r.telemetry[{e.telemetry().cycle(), e.telemetry().robot_id()}] = copy.ShortDebugString();
    } else {
      r.entries.push_back(copy.ShortDebugString());
    }
  });
  return r;
}

void ExpectSameRun(const std::string& args) {
  ScratchDir dir("executors");
  const std::string dds = dir.path() + "/dds";
  const std::string inproc = dir.path() + "/inproc";
  ASSERT_EQ(Run(args, dds, false), kExitOk) << ReadFile(dds + ".log");
  ASSERT_EQ(Run(args, inproc, true), kExitOk) << ReadFile(inproc + ".log");
  const std::string events = ReadFile(dds + "/events.csv");
  EXPECT_GT(testing::CountLines(events, "rw,"), 0);
  EXPECT_EQ(ReadFile(inproc + "/events.csv"), events) << args;
  EXPECT_EQ(Lines(inproc + "/cycles.jsonl"), Lines(dds + "/cycles.jsonl")) << args;
  EXPECT_EQ(WithoutWallClock(testing::ReadJson(inproc + "/summary.json")),
            WithoutWallClock(testing::ReadJson(dds + "/summary.json")))
      << args;
  const RecordText a = ReadRecordText(dds + "/run.pb");
  const RecordText b = ReadRecordText(inproc + "/run.pb");
  EXPECT_TRUE(a.complete);
  EXPECT_TRUE(b.complete);
  EXPECT_EQ(b.entries, a.entries) << args;
  EXPECT_EQ(b.telemetry, a.telemetry) << args;
  // Each step logged where its process would have.
  for (const char* log : {"world", "supervisor", "agent-0"}) {
    EXPECT_FALSE(ReadFile(inproc + "/logs/" + log + ".log").empty()) << log;
  }
}

TEST(IntegrationExecutorTest, TheDefaultExperimentIsTheSameInOneProcess) {
  ExpectSameRun("--robots 4 --cycles 20 --seed 3");
}

TEST(IntegrationExecutorTest, AnLtmRunIsTheSameInOneProcess) {
  ExpectSameRun("--robots 4 --cycles 12 --seed 2 --alpha 0.5");
}

TEST(IntegrationExecutorTest, ThreeRobotsInAnotherArenaAreTheSameInOneProcess) {
  ExpectSameRun("--config " + DataDir() + "/arenas/A3.textproto --robots 3 --cycles 10 --seed 4");
}

TEST(IntegrationExecutorTest, ARunEndedStableIsTheSameInOneProcess) {
  ExpectSameRun("--robots 4 --cycles 80 --until-stable 5 --seed 1");
}

TEST(IntegrationExecutorTest, DdsOnlyFeaturesAreRefusedInOneProcess) {
  ScratchDir dir("executors");
  const std::vector<std::string> flags = {
      "--faults 'kill agent-1 @cycle 2'", "--kill-agent 1@2",  "--only agents --ids 0",
      "--secure " + dir.path(),           "--peers 127.0.0.1", "--domain 7"};
  for (const std::string& flag : flags) {
    const std::string log = dir.path() + "/refused.log";
    EXPECT_EQ(RunCommand(BinDir() + "/bioforage run --executor inproc --cycles 1 --out " +
                             dir.path() + "/r " + flag,
                         log, 60),
              kExitBadInput)
        << flag << ReadFile(log);
    EXPECT_NE(ReadFile(log).find("needs the processes (--executor dds)"), std::string::npos)
        << flag << ReadFile(log);
  }
  EXPECT_EQ(RunCommand(BinDir() + "/bioforage run --executor nonsense --out " + dir.path() + "/n",
                       dir.path() + "/n.log", 60),
            kExitBadInput);
}

}  // namespace
}  // namespace bioforage
