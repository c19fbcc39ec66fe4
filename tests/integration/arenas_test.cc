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
  const int rc =
      testing::RunCommand(testing::BinDir() + "/bioforage run --config " + testing::DataDir() +
                              "/arenas/" + arena + ".textproto --robots " + std::to_string(robots) +
                              " --cycles 1 --seed 5 --max-sim-time 1500 --quiet --out " + out +
                              " --domain " + std::to_string(testing::UniqueDomain()),
                          log, 400);  // one deadline under the ctest timeout (600 s)
  ASSERT_EQ(rc, 0) << ReadFile(log) << ReadFile(out + "/logs/world.log");
  const nlohmann::json summary = testing::ReadJson(out + "/summary.json");
  EXPECT_EQ(summary.at("arena"), arena) << summary.dump(2);
  EXPECT_EQ(summary.at("robot_count"), robots);
  EXPECT_EQ(summary.at("cycles_completed"), 1);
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
