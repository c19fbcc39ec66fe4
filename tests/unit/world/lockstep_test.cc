// The world's lockstep bookkeeping: who is waited for, drops, rejoins and bad samples.
#include "world/lockstep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/config.h"
#include "world/world_sim.h"

namespace bioforage {
namespace {

using R = Lockstep::CommandResult;

Lockstep Joined(int robots) {
  Lockstep l(robots, 3.0);
  for (int r = 0; r < robots; ++r) EXPECT_EQ(l.OnCommand(r, -1, 100 + r, {}, 0.0), R::kJoined);
  return l;
}

TEST(LockstepTest, CompleteNeedsEveryLiveAgentAndTheSupervisor) {
  Lockstep l = Joined(3);
  l.BeginTick(0, 1.0);
  EXPECT_FALSE(l.Complete());
  EXPECT_EQ(l.OnCommand(0, 0, 100, {0.1, 0.2}, 1.0), R::kAccepted);
  EXPECT_EQ(l.OnCommand(2, 0, 102, {0.1, 0.2}, 1.0), R::kAccepted);
  EXPECT_FALSE(l.Complete());
  EXPECT_EQ(l.DescribeWaiting(), "agents 1; supervisor");
  l.OnSupervisorAck(0);
  EXPECT_FALSE(l.Complete());
  EXPECT_EQ(l.OnCommand(1, 0, 101, {0.3, -0.3}, 1.0), R::kAccepted);
  EXPECT_TRUE(l.Complete());
  EXPECT_DOUBLE_EQ(l.command(1).left, 0.3);
  EXPECT_DOUBLE_EQ(l.command(1).right, -0.3);
}

TEST(LockstepTest, NewTickClearsAnswers) {
  Lockstep l = Joined(1);
  l.BeginTick(0, 0.0);
  l.OnCommand(0, 0, 100, {0.1, 0.1}, 0.0);
  l.OnSupervisorAck(0);
  ASSERT_TRUE(l.Complete());
  l.BeginTick(1, 0.1);
  EXPECT_FALSE(l.Complete());
  EXPECT_FALSE(l.answered(0));
  EXPECT_DOUBLE_EQ(l.command(0).left, 0.0);
}

TEST(LockstepTest, StaleFutureDuplicateAndUnknownAreDroppedAndCounted) {
  Lockstep l = Joined(2);
  l.BeginTick(5, 0.0);
  EXPECT_EQ(l.OnCommand(0, 4, 100, {1, 1}, 0.0), R::kStale);
  EXPECT_EQ(l.OnCommand(0, 6, 100, {1, 1}, 0.0), R::kFuture);
  EXPECT_FALSE(l.answered(0));
  EXPECT_EQ(l.OnCommand(0, 5, 100, {0.1, 0.1}, 0.0), R::kAccepted);
  EXPECT_EQ(l.OnCommand(0, 5, 100, {0.9, 0.9}, 0.0), R::kDuplicate);
  EXPECT_DOUBLE_EQ(l.command(0).left, 0.1);
  EXPECT_EQ(l.OnCommand(7, 5, 1, {0, 0}, 0.0), R::kUnknownRobot);
  EXPECT_EQ(l.OnCommand(-1, 5, 1, {0, 0}, 0.0), R::kUnknownRobot);
  EXPECT_EQ(l.dropped(), 5);
}

// Commands travel in their robot's DDS partition; one in another robot's partition (an agent
// claiming a robot its permissions do not grant it) neither answers for nor moves that robot,
// and its writer going away does not drop that robot either.
TEST(LockstepTest, ACommandFromAnotherRobotsPartitionIsDropped) {
  Lockstep l = Joined(3);
  l.BeginTick(4, 0.0);
  EXPECT_EQ(l.OnCommand(2, 4, 900, {1, 1}, 0.0, /*partition=*/1), R::kWrongPartition);
  EXPECT_FALSE(l.answered(2));
  EXPECT_DOUBLE_EQ(l.command(2).left, 0.0);
  EXPECT_EQ(l.dropped(), 1);
  EXPECT_FALSE(l.OnAgentGone(2, 0, /*partition=*/1));
  EXPECT_TRUE(l.live(2));
  EXPECT_EQ(l.OnCommand(2, 4, 102, {0.3, 0.3}, 0.0, /*partition=*/2), R::kAccepted);
  EXPECT_DOUBLE_EQ(l.command(2).left, 0.3);
  // An unknown id is said so, whatever the partition.
  EXPECT_EQ(l.OnCommand(9, 4, 900, {1, 1}, 0.0, /*partition=*/1), R::kUnknownRobot);
  EXPECT_STREQ(ToString(R::kWrongPartition), "written in another robot's partition");
}

TEST(LockstepTest, NonFiniteSpeedsHoldTheRobotStill) {
  Lockstep l = Joined(1);
  l.BeginTick(0, 0.0);
  EXPECT_EQ(l.OnCommand(0, 0, 100, {std::nan(""), 0.1}, 0.0), R::kBadValue);
  EXPECT_TRUE(l.answered(0));
  EXPECT_DOUBLE_EQ(l.command(0).left, 0.0);
  EXPECT_DOUBLE_EQ(l.command(0).right, 0.0);
  l.BeginTick(1, 0.0);
  EXPECT_EQ(l.OnCommand(0, 1, 100, {std::numeric_limits<double>::infinity(), 0}, 0.0),
            R::kBadValue);
}

TEST(LockstepTest, SilentAgentIsDroppedAfterTheTimeoutOnly) {
  Lockstep l = Joined(2);
  l.BeginTick(3, 10.0);
  l.OnSupervisorAck(3);
  l.OnCommand(0, 3, 100, {}, 10.0);
  EXPECT_TRUE(l.ExpireSilent(12.9).empty());
  EXPECT_FALSE(l.Complete());
  const auto dropped = l.ExpireSilent(13.0);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0], 1);
  EXPECT_FALSE(l.live(1));
  EXPECT_TRUE(l.Complete());
  EXPECT_EQ(l.live_count(), 1);
}

TEST(LockstepTest, GoneAgentIsDroppedAtOnceAndRejoins) {
  Lockstep l = Joined(2);
  l.BeginTick(0, 0.0);
  l.OnSupervisorAck(0);
  l.OnCommand(0, 0, 100, {}, 0.0);
  EXPECT_TRUE(l.OnAgentGone(1, 101));
  EXPECT_FALSE(l.OnAgentGone(1, 101));  // already gone
  EXPECT_TRUE(l.Complete());
  // A restarted agent (a new writer) answering the current tick is live and answered.
  l.BeginTick(1, 0.1);
  l.OnSupervisorAck(1);
  l.OnCommand(0, 1, 100, {}, 0.1);
  EXPECT_TRUE(l.Complete());
  EXPECT_EQ(l.OnCommand(1, 1, 555, {0.2, 0.2}, 0.2), R::kJoined);
  EXPECT_TRUE(l.live(1));
  EXPECT_TRUE(l.answered(1));
  EXPECT_DOUBLE_EQ(l.command(1).left, 0.2);
  // A late report about the old writer does not drop the new one.
  EXPECT_FALSE(l.OnAgentGone(1, 101));
  EXPECT_TRUE(l.live(1));
  // A hello from yet another writer (a second agent with this id) does not take the robot.
  EXPECT_EQ(l.OnCommand(1, -1, 777, {}, 0.3), R::kHello);
  EXPECT_FALSE(l.OnAgentGone(1, 777));
  EXPECT_TRUE(l.live(1));
  EXPECT_TRUE(l.OnAgentGone(1, 555));
}

TEST(LockstepTest, RejoinWithHelloIsWaitedForWithAFreshTimeout) {
  Lockstep l = Joined(1);
  l.BeginTick(0, 0.0);
  l.OnSupervisorAck(0);
  EXPECT_EQ(l.ExpireSilent(5.0).size(), 1u);
  EXPECT_TRUE(l.Complete());
  EXPECT_EQ(l.OnCommand(0, -1, 7, {}, 5.0), R::kJoined);
  EXPECT_FALSE(l.Complete());
  EXPECT_TRUE(l.ExpireSilent(7.9).empty());
  EXPECT_EQ(l.OnCommand(0, 0, 7, {}, 6.0), R::kAccepted);
  EXPECT_TRUE(l.Complete());
}

TEST(LockstepTest, SupervisorAckMustReachTheCurrentTick) {
  Lockstep l(0, 1.0);
  l.BeginTick(2, 0.0);
  l.OnSupervisorAck(1);
  EXPECT_FALSE(l.Complete());
  l.OnSupervisorAck(2);
  EXPECT_TRUE(l.Complete());
  EXPECT_EQ(l.DescribeWaiting(), "nothing");
}

// The bad-sample rows of the bad-input catalogue (tests/unit/app/bad_input_catalogue_test.cc has
// the others): each a command sample for tick 5, after `answered` (robot 0's first answer from
// writer 100, when set), and what the world makes of it.
TEST(LockstepTest, BadSampleCatalogue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Row {
    std::string name;
    bool answered;
    int robot;
    int64_t tick;
    uint64_t writer;
    WheelSpeeds speeds;
    R want;
  };
  const std::vector<Row> rows = {
      {"NaN", false, 0, 5, 100, {nan, 0.1}, R::kBadValue},
      {"inf", false, 0, 5, 100, {0.1, -inf}, R::kBadValue},
      {"huge (clamped by WorldSim)", false, 0, 5, 100, {1e30, 1e30}, R::kAccepted},
      {"stale tick", false, 0, 4, 100, {0.1, 0.1}, R::kStale},
      {"future tick", false, 0, 6, 100, {0.1, 0.1}, R::kFuture},
      {"unknown robot", false, 7, 5, 107, {0.1, 0.1}, R::kUnknownRobot},
      {"negative robot", false, -1, 5, 99, {0.1, 0.1}, R::kUnknownRobot},
      {"a second answer", true, 0, 5, 100, {0.2, 0.2}, R::kDuplicate},
      {"a second agent with a live id", true, 0, 5, 555, {0.3, 0.3}, R::kDuplicate},
  };
  for (const Row& row : rows) {
    Lockstep l = Joined(2);
    l.BeginTick(5, 0.0);
    if (row.answered) {
      ASSERT_EQ(l.OnCommand(0, 5, 100, {0.1, 0.1}, 0.0), R::kAccepted);
    }
    const int64_t dropped = l.dropped();
    EXPECT_EQ(l.OnCommand(row.robot, row.tick, row.writer, row.speeds, 0.0), row.want) << row.name;
    EXPECT_EQ(l.dropped(), dropped + (row.want == R::kAccepted ? 0 : 1)) << row.name;
    if (row.answered) {
      EXPECT_DOUBLE_EQ(l.command(0).left, 0.1) << row.name;  // the first holds
    }
  }
  // A huge command is accepted by the lockstep, then clamped to the top speed by the world.
  world::WorldSim sim(DefaultExperiment());
  EXPECT_FALSE(sim.SetCommand(0, WheelSpeeds{1e30, -1e30}));
}

}  // namespace
}  // namespace bioforage
