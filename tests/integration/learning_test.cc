// Labour division emerges over DDS: in the default arena, four robots after 150 Rw cycles each
// keep exactly one colour above I_ina = 14 (their own targets) and the four share out the
// targets; the run's summary says so in the paper's notation.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>
#include <vector>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::ReadFile;

TEST(IntegrationLearningTest, FourRobotsShareOutTheFourTargets) {
  testing::ScratchDir dir("learn");
  const std::string out = dir.path() + "/out";
  const std::string log = dir.path() + "/launcher.log";
  ASSERT_EQ(testing::RunCommand(testing::BinDir() +
                                    "/bioforage run --robots 4 --cycles 150 "
                                    "--seed 1 --max-sim-time 20000 --quiet --out " +
                                    out + " --domain " + std::to_string(testing::UniqueDomain()),
                                log),
            0)
      << ReadFile(log);
  const std::string summary = ReadFile(out + "/summary.json");
  // Each robot's thresholds block: exactly one colour above 14, and no colour kept twice.
  const std::regex block("\"thresholds\": \\{([^}]*)\\}");
  const std::regex entry("\"([BYRV])\": ([0-9.eE+-]+)");
  std::set<std::string> kept;
  int robots = 0;
  for (auto it = std::sregex_iterator(summary.begin(), summary.end(), block);
       it != std::sregex_iterator(); ++it) {
    ++robots;
    const std::string body = (*it)[1];
    int above = 0;
    int colours = 0;
    for (auto e = std::sregex_iterator(body.begin(), body.end(), entry);
         e != std::sregex_iterator(); ++e) {
      ++colours;
      if (std::stod((*e)[2]) > 14.0) {
        ++above;
        EXPECT_TRUE(kept.insert((*e)[1]).second) << "two robots keep " << (*e)[1] << summary;
      }
    }
    EXPECT_EQ(colours, 4) << body;
    EXPECT_EQ(above, 1) << body;
  }
  EXPECT_EQ(robots, 4) << summary;
  EXPECT_EQ(kept.size(), 4u);
  // The solution: four robots with one colour each.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(summary, m, std::regex("\"solution\": \"([^\"]*)\"")));
  EXPECT_TRUE(
      std::regex_match(std::string(m[1]), std::regex("R_[BYRV] - R_[BYRV] - R_[BYRV] - R_[BYRV]")))
      << m[1];
  EXPECT_NE(summary.find("\"cycles_completed\": 150"), std::string::npos);
  // Learning made the group faster: the last ten Rw times are shorter than the first ten.
  std::vector<double> rw_times;
  const std::string events = ReadFile(out + "/events.csv");
  const std::regex rw("rw,[0-9]+,[0-9]+,[0-9.]+,,,,,([0-9.]+)");
  for (auto it = std::sregex_iterator(events.begin(), events.end(), rw);
       it != std::sregex_iterator(); ++it) {
    rw_times.push_back(std::stod((*it)[1]));
  }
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
