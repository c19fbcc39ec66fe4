// The paper's six arenas run end to end with three and four robots over real DDS.
#include <gtest/gtest.h>

#include <string>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::ReadFile;

class IntegrationArenasTest : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(IntegrationArenasTest, CompletesACycle) {
  const auto& [arena, robots] = GetParam();
  testing::ScratchDir dir("arena-" + arena);
  const std::string out = dir.path() + "/out";
  const std::string log = dir.path() + "/launcher.log";
  const int rc = testing::RunCommand(
      testing::BinDir() + "/bioforage run --config " + testing::SourceDir() + "/configs/arenas/" +
          arena + ".textproto --robots " + std::to_string(robots) +
          " --cycles 1 --seed 5 --max-sim-time 1500 --quiet --out " + out + " --domain " +
          std::to_string(testing::UniqueDomain()),
      log);
  ASSERT_EQ(rc, 0) << ReadFile(log) << ReadFile(out + "/logs/world.log");
  const std::string summary = ReadFile(out + "/summary.json");
  EXPECT_NE(summary.find("\"arena\": \"" + arena + "\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"robot_count\": " + std::to_string(robots)), std::string::npos);
  EXPECT_NE(summary.find("\"cycles_completed\": 1"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(SixArenas, IntegrationArenasTest,
                         ::testing::Combine(::testing::Values("A1", "A2", "A3", "A4", "A5", "A6"),
                                            ::testing::Values(3, 4)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" +
                                  std::to_string(std::get<1>(info.param)) + "robots";
                         });

}  // namespace
}  // namespace bioforage
