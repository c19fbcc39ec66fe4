// The world's state for the supervisor goes into a message the node keeps: filling it again
// allocates nothing. (The camera still allocates inside OpenCV: cv::fillConvexPoly and
// cv::polylines copy their points into a std::vector<Point2l> even in their pointer overloads;
// docs/performance.md, section 4.) This binary counts every malloc / calloc / realloc
// (tests/util/count_allocations.h).
#include <gtest/gtest.h>

#include "core/config.h"
#include "tests/unit/world/two_robots.h"
#include "tests/util/count_allocations.h"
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

}  // namespace
}  // namespace bioforage::world
