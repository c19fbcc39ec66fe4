// Labour division begins over DDS under the default model (retrieval by entering the disc,
// robots that keep foraging between activations): in the default arena, four robots, two seeds
// of 25 Rw cycles each. What holds across seeds (not one seed's exact partition): every colour
// still attracts some robot, every robot still keeps some colour, the robots have already
// dropped colours they do not win (below I_ina = 14), and every Rw time is a real foraging time
// (the sequence is not retrieved by robots standing on their targets). The full-length figures
// (150 Rw, the late Rw time against the early one) are in docs/model.md, "Retrieval".
#include <gtest/gtest.h>

#include <algorithm>
#include <future>
#include <set>
#include <string>
#include <vector>

#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::ReadFile;

constexpr int kCycles = 25;

struct SeedRun {
  int rc = -1;
  std::string out, log;
};

SeedRun Start(const testing::ScratchDir& dir, int seed) {
  SeedRun r;
  r.out = dir.path() + "/seed" + std::to_string(seed);
  r.log = r.out + ".log";
  // One deadline under the ctest timeout (600 s); a run takes about 15 s here.
  r.rc = testing::RunCommand(testing::BinDir() + "/bioforage run --robots 4 --cycles " +
                                 std::to_string(kCycles) + " --seed " + std::to_string(seed) +
                                 " --max-sim-time 5000 --quiet --no-pictures --out " + r.out +
                                 " --domain " + std::to_string(testing::UniqueDomain()),
                             r.log, 250);
  return r;
}

TEST(IntegrationLearningTest, FourRobotsBeginToShareOutTheTargetsAndKeepForaging) {
  testing::ScratchDir dir("learn");
  // The two seeds at once, each on its own domain (two cores).
  auto second = std::async(std::launch::async, [&] { return Start(dir, 2); });
  std::vector<SeedRun> runs = {Start(dir, 1), second.get()};
  for (const SeedRun& run : runs) {
    ASSERT_EQ(run.rc, 0) << ReadFile(run.log);
    const nlohmann::json summary = testing::ReadJson(run.out + "/summary.json");
    EXPECT_EQ(summary.at("cycles_completed"), kCycles) << run.out;
    ASSERT_EQ(summary.at("robots").size(), 4u) << summary.dump(2);
    std::set<std::string> kept;
    int dropped = 0;
    for (const nlohmann::json& robot : summary.at("robots")) {
      const nlohmann::json& thresholds = robot.at("thresholds");
      EXPECT_EQ(thresholds.size(), 4u) << robot.dump(2);
      int above = 0;
      for (const auto& [colour, value] : thresholds.items()) {
        if (value.get<double>() >= 14.0) {
          ++above;
          kept.insert(colour);
        } else {
          ++dropped;
        }
      }
      EXPECT_GE(above, 1) << run.out << ": " << robot.dump(2);
    }
    EXPECT_EQ(kept.size(), 4u) << run.out << ": " << summary.at("robots").dump(2);
    EXPECT_GE(dropped, 2) << run.out << ": " << summary.at("robots").dump(2);
    std::vector<double> rw_times;
    ReadRecord(run.out + "/run.pb", [&](const record::RecordEntry& e) {
      if (e.has_cycle()) rw_times.push_back(e.cycle().rw_time_s());
    });
    ASSERT_EQ(rw_times.size(), static_cast<size_t>(kCycles));
    EXPECT_GT(*std::min_element(rw_times.begin(), rw_times.end()), 2.0) << run.out;
  }
}

}  // namespace
}  // namespace bioforage
