// Labour division emerges over DDS: in the default arena, four robots after 150 Rw cycles each
// hold a different colour highest (the four share out the targets), every robot keeps at least
// one colour above I_ina = 14 and every colour is kept; the run's summary says so in the paper's
// notation; and the Rw time falls to a plateau of a few seconds (the robots forage between
// activations). What is asserted holds across seeds: seeds 1-8 all end with four different
// highest colours, seeds 2-8 with one colour per robot exactly, seed 1 (this test's) with two of
// the robots sharing blue and violet (R_B - R_{B,V} - R_Y - R_R), as the paper's shared solutions.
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
  // Each robot's thresholds: its highest colour is no other robot's highest, it keeps at least
  // one colour above 14, and every colour is kept by some robot.
  std::set<std::string> highest, kept;
  ASSERT_EQ(summary.at("robots").size(), 4u) << summary.dump(2);
  for (const nlohmann::json& robot : summary.at("robots")) {
    const nlohmann::json& thresholds = robot.at("thresholds");
    EXPECT_EQ(thresholds.size(), 4u) << robot.dump(2);
    std::string top;
    double top_value = -1;
    int above = 0;
    for (const auto& [colour, value] : thresholds.items()) {
      if (value.get<double>() > top_value) {
        top = colour;
        top_value = value.get<double>();
      }
      if (value.get<double>() > 14.0) {
        ++above;
        kept.insert(colour);
      }
    }
    EXPECT_TRUE(highest.insert(top).second) << "two robots hold " << top << " highest\n"
                                            << summary.at("robots").dump(2);
    EXPECT_GE(above, 1) << robot.dump(2);
  }
  EXPECT_EQ(kept.size(), 4u) << summary.at("robots").dump(2);
  // The solution: four robots, each with one colour or more.
  const std::string group = "R_([BYRV]|\\{[BYRV](,[BYRV])+\\})";
  EXPECT_TRUE(std::regex_match(summary.at("solution").get<std::string>(),
                               std::regex(group + " - " + group + " - " + group + " - " + group)))
      << summary.at("solution");
  EXPECT_EQ(summary.at("cycles_completed"), 150);
  // Learning made the group faster, and the late Rw time is still a foraging time (each
  // specialist leaves its target after a retrieval and comes back to it): in summary.json the
  // late Rw time (the mean of the last 10, metrics::EarlyLate) is above 2 s and below the early.
  const nlohmann::json& rw = summary.at("rw_time");
  EXPECT_EQ(rw.at("window_cycles"), 10);
  const double first = rw.at("early_mean_s").get<double>();
  const double last = rw.at("late_mean_s").get<double>();
  EXPECT_GT(last, 2.0) << rw.dump();
  EXPECT_LT(last, first) << rw.dump();
  // The same from the record's Rw times: the last 10 of 150.
  std::vector<double> rw_times;
  ReadRecord(out + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_cycle()) rw_times.push_back(e.cycle().rw_time_s());
  });
  ASSERT_EQ(rw_times.size(), 150u);
  double late = 0.0;
  for (size_t k = 140; k < 150; ++k) late += rw_times[k];
  EXPECT_NEAR(last, late / 10, 1e-9);
}

}  // namespace
}  // namespace bioforage
