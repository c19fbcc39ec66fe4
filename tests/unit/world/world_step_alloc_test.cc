// The world's state for the supervisor goes into a message the node keeps: filling it again
// allocates nothing. The camera renders a frame without allocating: its polygons are filled by
// world/raster.h, not by OpenCV's cv::fillConvexPoly and cv::polylines, which copy their points
// into a std::vector<Point2l> on every call (docs/performance.md, section 4). This binary counts
// every malloc / calloc / realloc (tests/util/count_allocations.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/colours.h"
#include "core/config.h"
#include "tests/unit/world/two_robots.h"
#include "tests/util/count_allocations.h"
#include "world/camera.h"
#include "world/world_sim.h"
#include "world/world_step.h"

namespace bioforage::world {
namespace {

using testing::Allocations;

TEST(WorldStepAllocationTest, StateIntoAKeptMessageAllocatesNothing) {
  const config::Experiment cfg = TwoRobots();  // robot 1 on the blue disc
  WorldStep w(cfg, 0.0);
  w.OnCommand(MotorCommandMsg{0, -1, {}}, 100, 0.0);
  w.OnCommand(MotorCommandMsg{1, -1, {}}, 101, 0.0);
  TargetStateMsg hello;
  hello.tick = -1;
  hello.active_target = 0;  // robot 1 starts on the active disc
  w.OnTarget(hello);
  ASSERT_EQ(w.TryStart(0.1), WorldStep::Start::kStarted);
  w.Sense();
  WorldStateMsg kept;
  w.State(&kept);  // sizes its vectors
  const long before = Allocations();
  for (int i = 0; i < 20; ++i) w.State(&kept);
  EXPECT_EQ(Allocations() - before, 0);
  ASSERT_EQ(kept.robots.size(), 2u);
  EXPECT_EQ(kept.on_target, std::vector<int>{1});
  const WorldStateMsg fresh = w.State();
  EXPECT_EQ(fresh.robots.size(), kept.robots.size());
  EXPECT_EQ(fresh.robots[1].pose.x, kept.robots[1].pose.x);
}

// A physics step (Bullet, the contacts, who is on the active disc) allocates nothing once the
// world is running; robot 1 stands on the active disc, robot 0 drives.
TEST(WorldStepAllocationTest, APhysicsStepAllocatesNothing) {
  const config::Experiment cfg = TwoRobots();
  WorldSim sim(cfg);
  sim.SetActiveTarget(0);
  sim.SetCommand(0, WheelSpeeds{0.1, 0.12});
  for (int i = 0; i < 5; ++i) sim.Step();  // warm-up: Bullet sizes its pools
  const long before = Allocations();
  for (int i = 0; i < 50; ++i) sim.Step();
  EXPECT_EQ(Allocations() - before, 0);
}

TEST(WorldStepAllocationTest, CameraRendersWithoutAllocating) {
  const config::Experiment cfg = TwoRobots();
  const Camera camera(cfg);
  // Robot 0 looks along +x at robot 2 and, beyond it, robot 1 on the blue disc (active target
  // 0): walls, robots and the disc (filled, its boundary included) are all drawn.
  const std::vector<Pose2> poses = {{-1.0, 0.0, 0.0}, {0.55, 0.3, 1.0}, {-0.2, -0.15, 0.5}};
  std::vector<uint8_t> rgb(static_cast<size_t>(camera.width()) * camera.height() * 3);
  camera.Render(poses, 0, 0, rgb.data());  // warm-up
  const long before = Allocations();
  for (int i = 0; i < 20; ++i) camera.Render(poses, i % 3, 0, rgb.data());
  EXPECT_EQ(Allocations() - before, 0);
  camera.Render(poses, 0, 0, rgb.data());
  const auto shows = [&](const std::array<uint8_t, 3>& c) {
    for (size_t i = 0; i < rgb.size(); i += 3) {
      if (rgb[i] == c[0] && rgb[i + 1] == c[1] && rgb[i + 2] == c[2]) return true;
    }
    return false;
  };
  EXPECT_TRUE(shows(kWallRgb));
  EXPECT_TRUE(shows(kRobotRgb));
  EXPECT_TRUE(shows(Info(config::BLUE).rgb));
}

}  // namespace
}  // namespace bioforage::world
