// Labour division emerges over DDS: in the default arena, four robots after 150 Rw cycles each
// keep exactly one colour above I_ina = 14 (their own targets) and the four share out the
// targets; the run's summary says so in the paper's notation.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>
#include <vector>

#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::ReadFile;

TEST(IntegrationLearningTest, FourRobotsShareOutTheFourTargets) {
  testing::ScratchDir dir("learn");
  const std::string out = dir.path() + "/out";
  const std::string log = dir.path() + "/launcher.log";
  // One deadline under the ctest timeout (600 s); the run takes about 15 s here.
  ASSERT_EQ(testing::RunCommand(testing::BinDir() +
                                    "/bioforage run --robots 4 --cycles 150 "
                                    "--seed 1 --max-sim-time 20000 --quiet --out " +
                                    out + " --domain " + std::to_string(testing::UniqueDomain()),
                                log, 500),
            0)
      << ReadFile(log);
  const nlohmann::json summary = testing::ReadJson(out + "/summary.json");
  // Each robot's thresholds: exactly one colour above 14, and no colour kept twice.
  std::set<std::string> kept;
  ASSERT_EQ(summary.at("robots").size(), 4u) << summary.dump(2);
  for (const nlohmann::json& robot : summary.at("robots")) {
    const nlohmann::json& thresholds = robot.at("thresholds");
    EXPECT_EQ(thresholds.size(), 4u) << robot.dump(2);
    int above = 0;
    for (const auto& [colour, value] : thresholds.items()) {
      if (value.get<double>() > 14.0) {
        ++above;
        EXPECT_TRUE(kept.insert(colour).second) << "two robots keep " << colour << "\n"
                                                << summary.at("robots").dump(2);
      }
    }
    EXPECT_EQ(above, 1) << robot.dump(2);
  }
  EXPECT_EQ(kept.size(), 4u);
  // The solution: four robots with one colour each.
  EXPECT_TRUE(std::regex_match(summary.at("solution").get<std::string>(),
                               std::regex("R_[BYRV] - R_[BYRV] - R_[BYRV] - R_[BYRV]")))
      << summary.at("solution");
  EXPECT_EQ(summary.at("cycles_completed"), 150);
  // Learning made the group faster: the last ten Rw times are shorter than the first ten.
  std::vector<double> rw_times;
  ReadRecord(out + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_cycle()) rw_times.push_back(e.cycle().rw_time_s());
  });
  ASSERT_EQ(rw_times.size(), 150u);
  double first = 0, last = 0;
  for (int i = 0; i < 10; ++i) {
    first += rw_times[i];
    last += rw_times[140 + i];
  }
  EXPECT_LT(last, first / 2) << "first ten Rw " << first << " s, last ten " << last << " s";
}

}  // namespace
}  // namespace bioforage
