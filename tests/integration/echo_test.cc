// bioforage topics and bioforage echo against real runs: echo prints live samples one line each,
// topics lists the run's topics with their writers, and neither disturbs the run (they only
// read: the same seed gives the same events with and without them).
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <string>
#include <vector>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using std::chrono::seconds;
using testing::BinDir;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;
using testing::Start;
using testing::UniqueDomain;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Runs `bioforage ARGS` to completion: its exit code; stdout in *out (stderr in the dir).
int Tool(const ScratchDir& dir, const std::string& args, std::string* out) {
  const std::string out_file = dir.path() + "/tool.out";
  const int rc = RunCommand(BinDir() + "/bioforage " + args + " > " + out_file + " 2>> " +
                            dir.path() + "/tool.err");
  *out = ReadFile(out_file);
  return rc;
}

std::vector<std::string> RunArgs(const std::string& domain, const std::string& out,
                                 std::vector<std::string> extra) {
  std::vector<std::string> args = {
      BinDir() + "/bioforage", "run", "--robots", "2", "--domain", domain, "--quiet", "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(IntegrationEchoTest, EchoPrintsLivePosesAndTopicsListsTheRun) {
  ScratchDir dir("echo");
  const std::string d = std::to_string(UniqueDomain());
  auto run = Start(RunArgs(d, dir.path() + "/out", {"--cycles", "100", "--realtime"}),
                   dir.path() + "/run.log");
  // SIGTERM, so the launcher stops the world, supervisor and agents it started (each in its own
  // process group) before it goes.
  struct StopRun {
    decltype(run)& child;
    ~StopRun() { child.Stop(seconds(20)); }
  } stop_run{run};
  std::string out;
  ASSERT_EQ(Tool(dir, "echo world-state --domain " + d + " --count 5 --timeout 60", &out), 0)
      << out << ReadFile(dir.path() + "/tool.err");
  const auto lines = Lines(out);
  ASSERT_EQ(lines.size(), 5u) << out;
  for (const std::string& line : lines) {
    EXPECT_EQ(line.rfind("tick=", 0), 0u) << line;
    EXPECT_NE(line.find("{id=0 x="), std::string::npos) << line;
    EXPECT_NE(line.find("{id=1 x="), std::string::npos) << line;
  }

  ASSERT_EQ(
      Tool(dir, "echo sensor-frame --robot 1 --domain " + d + " --count 2 --timeout 60", &out), 0)
      << ReadFile(dir.path() + "/tool.err");
  for (const std::string& line : Lines(out)) {
    EXPECT_EQ(line.rfind("robot=1 tick=", 0), 0u) << line;
    EXPECT_NE(line.find("image=64x32 rgb8 6144 B colours={"), std::string::npos) << line;
  }

  ASSERT_EQ(Tool(dir, "topics --domain " + d + " --wait 2", &out), 0)
      << ReadFile(dir.path() + "/tool.err");
  auto row = [&](const std::string& topic) {
    for (const std::string& line : Lines(out)) {
      if (line.rfind(topic + " ", 0) == 0) return line;
    }
    return std::string();
  };
  EXPECT_NE(row("bioforage_WorldState")
                .find("world-state      bioforage::msg::WorldState     "
                      "      1"),
            std::string::npos)
      << out;
  EXPECT_NE(row("bioforage_SensorFrame").find("2       2  robot0,robot1"), std::string::npos)
      << out;
  EXPECT_NE(row("bioforage_MotorCommand").find("2       2  robot0,robot1"), std::string::npos)
      << out;

  // None of it joined the lockstep: the world still has the two agents it started with.
  const std::string world_log = ReadFile(dir.path() + "/out/logs/world.log");
  EXPECT_NE(world_log.find("starting with 2 of 2 agents"), std::string::npos) << world_log;
  EXPECT_EQ(world_log.find("joined at tick 0"), std::string::npos) << world_log;
}

TEST(IntegrationEchoTest, ObserversDoNotChangeTheRun) {
  ScratchDir dir("echo-same");
  const std::vector<std::string> seed = {"--cycles", "2", "--seed", "3"};
  auto plain = Start(RunArgs(std::to_string(UniqueDomain()), dir.path() + "/plain", seed),
                     dir.path() + "/plain.log");
  ASSERT_TRUE(plain.Wait(seconds(200))) << ReadFile(dir.path() + "/plain.log");
  ASSERT_EQ(plain.exit_code(), 0) << ReadFile(dir.path() + "/plain.log");

  const std::string d = std::to_string(UniqueDomain());
  const std::string bin = BinDir() + "/bioforage";
  auto echo_commands = Start({bin, "echo", "motor-command", "--domain", d}, dir.path() + "/mc.log");
  auto echo_frames = Start({bin, "echo", "sensor-frame", "--domain", d}, dir.path() + "/sf.log");
  auto rates =
      Start({bin, "topics", "--rate", "--wait", "100", "--domain", d}, dir.path() + "/rates.log");
  auto observed = Start(RunArgs(d, dir.path() + "/observed", seed), dir.path() + "/observed.log");
  ASSERT_TRUE(observed.Wait(seconds(200))) << ReadFile(dir.path() + "/observed.log");
  ASSERT_EQ(observed.exit_code(), 0) << ReadFile(dir.path() + "/observed.log");
  EXPECT_NE(ReadFile(dir.path() + "/mc.log").find("robot=1 tick="), std::string::npos);
  EXPECT_EQ(ReadFile(dir.path() + "/plain/events.csv"),
            ReadFile(dir.path() + "/observed/events.csv"));
}

}  // namespace
}  // namespace bioforage
