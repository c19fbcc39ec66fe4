// Wheel slip (robot.wheel_speed_noise): each tick each wheel drives at max(0, 1 + e) times its
// speed, e normal, from a stream of the robot's own seeded by config.seed and its id.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/config.h"
#include "world/world_sim.h"

namespace bioforage::world {
namespace {

// `robots` robots in a row, in a 3 m x 2 m arena, with the given seed and wheel noise.
config::Experiment Row(int robots, uint64_t seed, double noise) {
  std::string text =
      "arena { name: \"T\" shape: RECTANGLE width_m: 3.0 height_m: 2.0 }\n"
      "target { colour: BLUE position { x: 1.2 y: 0.75 } }\n"
      "sequence: \"B\"\n"
      "robots: " +
      std::to_string(robots) + "\nseed: " + std::to_string(seed) +
      "\nrobot { wheel_speed_noise: " + std::to_string(noise) + " }\n";
  for (int i = 0; i < robots; ++i) {
    text += "start { id: " + std::to_string(i) +
            " position { x: " + std::to_string(-1.0 + 0.5 * i) + " y: -0.5 } heading_deg: 90 }\n";
  }
  return ParseExperiment(text, "test");
}

// Robot `robot`'s slip factors over `ticks` ticks (the robots driving forward).
std::vector<std::array<double, 2>> Slips(const config::Experiment& cfg, int robot, int ticks) {
  WorldSim sim(cfg);
  std::vector<std::array<double, 2>> out;
  for (int t = 0; t < ticks; ++t) {
    for (int r = 0; r < sim.num_robots(); ++r) sim.SetCommand(r, {0.2, 0.2});
    sim.Step();
    out.push_back(sim.wheel_slip(robot));
  }
  return out;
}

TEST(WheelNoiseTest, SeededPerRobotAndIndependentOfTheGroupSize) {
  const auto a = Slips(Row(2, 7, 0.1), 0, 200);
  EXPECT_EQ(a, Slips(Row(2, 7, 0.1), 0, 200));  // same seed, same factors
  EXPECT_NE(a, Slips(Row(2, 8, 0.1), 0, 200));  // another seed, others
  EXPECT_NE(a, Slips(Row(2, 7, 0.1), 1, 200));  // another robot, others
  // Robot 0's slip does not depend on how many robots there are.
  EXPECT_EQ(a, Slips(Row(3, 7, 0.1), 0, 200));
  EXPECT_NE(a[0][0], a[0][1]);  // the two wheels draw their own
}

TEST(WheelNoiseTest, FactorsHaveTheConfiguredSpread) {
  const auto s = Slips(Row(1, 3, 0.1), 0, 4000);
  double sum = 0, sq = 0;
  for (const auto& f : s) {
    for (double x : f) {
      sum += x;
      sq += (x - 1.0) * (x - 1.0);
      EXPECT_GE(x, 0.0);
    }
  }
  const double n = 2.0 * s.size();
  EXPECT_NEAR(sum / n, 1.0, 0.005);            // standard error 0.0011
  EXPECT_NEAR(std::sqrt(sq / n), 0.1, 0.005);  // relative standard deviation 0.1
}

TEST(WheelNoiseTest, OffGivesExactlyTheNoiselessDrive) {
  for (const auto& f : Slips(Row(2, 7, 0.0), 1, 50)) EXPECT_EQ(f, (std::array<double, 2>{1, 1}));
  // With noise the path differs, without it it is the same bit for bit.
  auto path = [](const config::Experiment& cfg) {
    WorldSim sim(cfg);
    std::vector<Pose2> poses;
    for (int t = 0; t < 100; ++t) {
      sim.SetCommand(0, {0.2, 0.25});
      sim.Step();
      poses.push_back(sim.pose(0));
    }
    return poses;
  };
  const std::vector<Pose2> off = path(Row(1, 7, 0.0)), off2 = path(Row(1, 9, 0.0));
  const std::vector<Pose2> on = path(Row(1, 7, 0.2));
  EXPECT_EQ(std::memcmp(off.data(), off2.data(), off.size() * sizeof(Pose2)), 0);
  EXPECT_GT(std::hypot(on.back().x - off.back().x, on.back().y - off.back().y), 1e-3);
}

}  // namespace
}  // namespace bioforage::world
