// The world's checkpoint (world/checkpoint.h): a world restarted from it has every robot's pose,
// wheels, travelled distance and liveness, the tick and the active target; it goes on moving
// the robots as the world it was taken from; a checkpoint of another run is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "core/config.h"
#include "tests/util/test_util.h"
#include "world/checkpoint.h"
#include "world/world_step.h"

namespace bioforage::world {
namespace {

TEST(WorldCheckpointTest, ARestartedWorldGoesOnFromTheCheckpoint) {
  testing::ScratchDir dir("checkpoint");
  config::Experiment cfg = DefaultExperiment();
  // Without wheel slip: a restarted world starts its slip streams again from their seeds
  // (docs/world.md, "Noise"), so with it the two worlds would part at once on purpose.
  cfg.mutable_robot()->set_wheel_speed_noise(0);
  cfg.set_robots(3);
  WorldSim sim(cfg);
  for (int k = 0; k < 40; ++k) {
    for (int r = 0; r < 3; ++r) sim.SetCommand(r, WheelSpeeds{0.2 + 0.05 * r, 0.25});
    sim.Step();
  }
  sim.SetEnabled(2, false);
  sim.SetActiveTarget(1);
  const std::string path = dir.path() + "/world.checkpoint";
  SaveCheckpoint(path, MakeCheckpoint(sim, 3));
  const std::optional<WorldCheckpoint> cp = LoadCheckpoint(path);
  ASSERT_TRUE(cp.has_value());
  EXPECT_EQ(cp->cycle(), 3);
  WorldSim again(cfg);
  ApplyCheckpoint(*cp, &again);
  EXPECT_EQ(again.tick(), sim.tick());
  EXPECT_EQ(again.active_target(), 1);
  EXPECT_FALSE(again.enabled(2));
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(again.pose(r).x, sim.pose(r).x, 1e-6) << r;
    EXPECT_NEAR(again.pose(r).y, sim.pose(r).y, 1e-6) << r;
    EXPECT_NEAR(again.pose(r).theta, sim.pose(r).theta, 1e-6) << r;
    EXPECT_DOUBLE_EQ(again.travelled(r), sim.travelled(r)) << r;
    EXPECT_DOUBLE_EQ(again.wheel_speeds(r).left, sim.wheel_speeds(r).left) << r;
  }
  // Both go on alike (physics need not be bit-identical after a restart; close is enough).
  for (int k = 0; k < 20; ++k) {
    for (WorldSim* w : {&sim, &again}) {
      w->SetCommand(0, WheelSpeeds{0.3, 0.1});
      w->SetCommand(1, WheelSpeeds{0.1, 0.3});
      w->Step();
    }
  }
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(again.pose(r).x, sim.pose(r).x, 1e-3) << r;
    EXPECT_NEAR(again.pose(r).y, sim.pose(r).y, 1e-3) << r;
  }
}

TEST(WorldCheckpointTest, ACheckpointOfAnotherRunOrNoneIsSaidSo) {
  testing::ScratchDir dir("checkpoint");
  config::Experiment cfg = DefaultExperiment();
  WorldSim sim(cfg);
  const WorldCheckpoint cp = MakeCheckpoint(sim, 0);
  config::Experiment other = cfg;
  other.set_seed(cfg.seed() + 1);
  WorldSim sim2(other);
  EXPECT_THROW(ApplyCheckpoint(cp, &sim2), std::invalid_argument);
  EXPECT_FALSE(LoadCheckpoint(dir.path() + "/missing").has_value());
  testing::WriteFile(dir.path() + "/bad", "\xff\xff\xff not a checkpoint");
  EXPECT_THROW(LoadCheckpoint(dir.path() + "/bad"), std::runtime_error);
}

// The world writes a checkpoint at its first tick, at each Rw the supervisor announces, and
// every WorldStep::kCheckpointEveryTicks in between.
TEST(WorldCheckpointTest, ACheckpointIsDueAtTheStartEachRwAndEveryKTicks) {
  const config::Experiment cfg = DefaultExperiment();
  WorldStep step(cfg, 0.0);
  ASSERT_TRUE(step.CheckpointDue().has_value());
  EXPECT_FALSE(step.CheckpointDue().has_value());
  step.OnTarget(TargetStateMsg{0, 1, 0, 1, 0, false});  // Rw 1
  const std::optional<WorldCheckpoint> at_rw = step.CheckpointDue();
  ASSERT_TRUE(at_rw.has_value());
  EXPECT_EQ(at_rw->cycle(), 1);
  EXPECT_FALSE(step.CheckpointDue().has_value());
  for (int64_t k = 0; k < WorldStep::kCheckpointEveryTicks; ++k) step.ApplyAndStep();
  ASSERT_TRUE(step.CheckpointDue().has_value());
}

}  // namespace
}  // namespace bioforage::world
