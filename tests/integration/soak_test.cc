// The soak, short: scripts/soak for 2 minutes (--chaos with --chaos-all, a fault about every
// 12 s on 3 robots): the run goes on through every kill and restart, no Rw is lost or counted
// twice, and no process is left behind. The 30-minute soak is `scripts/soak` by hand.
#include <gtest/gtest.h>

#include <string>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::ReadFile;

TEST(IntegrationSoakTest, TwoMinutesOfChaosLoseNothing) {
  testing::ScratchDir dir("soak");
  const std::string log = dir.path() + "/soak.log";
  const int code = testing::RunCommand(
      "BIOFORAGE_BIN=" + testing::BinDir() + " " + testing::DataDir() +
          "/scripts/soak --minutes 2 --robots 3 --seed 3 --mean 12 --out " + dir.path() +
          "/run --domain " + std::to_string(testing::UniqueDomain()),
      log, 240);
  const std::string text = ReadFile(log);
  EXPECT_EQ(code, 0) << text << ReadFile(dir.path() + "/run.log");
  EXPECT_NE(text.find("records lost         0"), std::string::npos) << text;
  EXPECT_NE(text.find("processes left       0"), std::string::npos) << text;
  EXPECT_EQ(text.find("cycles completed     0 "), std::string::npos) << text;
}

}  // namespace
}  // namespace bioforage
