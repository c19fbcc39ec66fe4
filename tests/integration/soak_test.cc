// The soak, short: scripts/soak for 1 minute (--chaos with --chaos-all on 3 robots, a fault about
// every 5 s): the run goes on through every kill and restart, no Rw is lost or counted twice, and
// no process is left behind. The chaos seed fixes which process each fault kills and, with the
// mean, each wait: seed 3 with a mean of 5 s draws the faults of the former 2-minute soak's
// (mean 12 s: the world, agent-1 three times, agent-2, the supervisor, agent-1) in the first 53 s,
// then agent-0 at 55 s, so the minute has 8 kills, each restarted 1 s later, in half the time. The
// 30-minute soak is `scripts/soak` by hand.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::ReadFile;

TEST(IntegrationSoakTest, AMinuteOfChaosLosesNothing) {
  testing::ScratchDir dir("soak");
  const std::string log = dir.path() + "/soak.log";
  const int code = testing::RunCommand(
      "BIOFORAGE_BIN=" + testing::BinDir() + " " + testing::DataDir() +
          "/scripts/soak --minutes 1 --robots 3 --seed 3 --mean 5 --out " + dir.path() +
          "/run --domain " + std::to_string(testing::UniqueDomain()),
      log, 180);
  const std::string text = ReadFile(log);
  EXPECT_EQ(code, 0) << text << ReadFile(dir.path() + "/run.log");
  EXPECT_NE(text.find("records lost         0"), std::string::npos) << text;
  EXPECT_NE(text.find("processes left       0"), std::string::npos) << text;
  EXPECT_EQ(text.find("cycles completed     0 "), std::string::npos) << text;
  // The faults the 2-minute soak had, at least: 7 kills, each restarted (the 8th at 55 s leaves
  // a margin for a slow start).
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(text, m, std::regex(R"(faults injected +(\d+) kills, (\d+) restarts)")))
      << text;
  EXPECT_GE(std::stoi(m[1]), 7) << text;
  EXPECT_GE(std::stoi(m[2]), 7) << text;
}

}  // namespace
}  // namespace bioforage
