// The poses of a stalled run's last minute: the ring keeps every kEveryTicks-th tick of the last
// kSeconds, and the run log writes them as stall_poses entries before the End of a stalled run,
// and of no other.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/config.h"
#include "core/record_io.h"
#include "supervisor/pose_trail.h"
#include "supervisor/run_log.h"
#include "tests/util/test_util.h"

namespace bioforage::supervisor {
namespace {

std::vector<RobotTick> Robots(int n, int64_t tick) {
  std::vector<RobotTick> robots(static_cast<size_t>(n));
  for (int r = 0; r < n; ++r) {
    robots[static_cast<size_t>(r)].pose = Pose2{0.001 * static_cast<double>(tick), 0.1 * r, 0.0};
    robots[static_cast<size_t>(r)].alive = true;
  }
  return robots;
}

TEST(PoseTrailTest, KeepsEveryFifthTickOfTheLastMinuteOldestFirst) {
  PoseTrail trail(3, 0.05);
  EXPECT_EQ(trail.capacity(), 240u);  // 60 s / (5 x 0.05 s)
  for (int64_t tick = 0; tick <= 3000; ++tick) {
    const std::vector<RobotTick> robots = Robots(3, tick);
    trail.Add(TickRecord{tick, 0.05 * tick, 1, 7, &robots, false});
  }
  ASSERT_EQ(trail.size(), 240u);
  std::vector<int64_t> ticks;
  trail.ForEach([&](const PoseTrail::Sample& s) {
    ticks.push_back(s.tick);
    ASSERT_EQ(s.robots.size(), 3u);
    EXPECT_DOUBLE_EQ(s.robots[2].pose.x, 0.001 * static_cast<double>(s.tick));
    EXPECT_EQ(s.active_target, 1);
    EXPECT_EQ(s.cycle, 7);
  });
  ASSERT_EQ(ticks.size(), 240u);
  EXPECT_EQ(ticks.front(), 3000 - 5 * 239);
  EXPECT_EQ(ticks.back(), 3000);
  for (size_t i = 1; i < ticks.size(); ++i) EXPECT_EQ(ticks[i] - ticks[i - 1], 5);
}

TEST(PoseTrailTest, TheRingIsBoundedWhateverTheControlPeriod) {
  EXPECT_EQ(PoseTrail(2, 1e-6).capacity(), PoseTrail::kMaxSamples);
  EXPECT_EQ(PoseTrail(2, 100.0).capacity(), 1u);
  PoseTrail short_run(2, 0.05);
  const std::vector<RobotTick> robots = Robots(2, 0);
  for (int64_t tick = 0; tick < 12; ++tick) {
    short_run.Add(TickRecord{tick, 0.05 * tick, 0, 0, &robots, false});
  }
  EXPECT_EQ(short_run.size(), 3u);  // ticks 0, 5, 10
}

// A run log fed 150 s of ticks (pose records once a minute) and ended with `reason`: the
// stall_poses entries of its record, and whether each came before the End.
struct Ended {
  std::vector<int64_t> stall_ticks;
  int poses = 0;
  bool before_end = true;
};
Ended RunAndEnd(const std::string& reason) {
  testing::ScratchDir dir("pose-trail");
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(3);
  cfg.mutable_timing()->set_record_pose_every(1200);
  {
    RunLog log(dir.path(), cfg, 3);
    for (int64_t tick = 0; tick <= 3000; ++tick) {
      log.OnTick(tick, 0.05 * tick, 1, 0, Robots(3, tick));
    }
    log.Finish(reason, 3001, 150.05, 1.0);
  }
  Ended out;
  bool ended = false;
  EXPECT_TRUE(ReadRecord(dir.path() + "/run.pb", [&](const record::RecordEntry& e) {
    out.poses += e.has_poses();
    ended = ended || e.has_end();
    if (!e.has_stall_poses()) return;
    out.before_end = out.before_end && !ended;
    out.stall_ticks.push_back(e.stall_poses().tick());
    EXPECT_EQ(e.stall_poses().robot_size(), 3);
    EXPECT_EQ(e.stall_poses().active_target(), 1);
    EXPECT_DOUBLE_EQ(e.stall_poses().robot(1).y(), 0.1);
  }));
  return out;
}

TEST(PoseTrailTest, AStalledRunsRecordKeepsItsLastMinuteBeforeItsEnd) {
  const Ended stalled = RunAndEnd("stalled");
  EXPECT_EQ(stalled.poses, 3);  // ticks 0, 1200, 2400: record_pose_every as before
  ASSERT_EQ(stalled.stall_ticks.size(), 240u);
  EXPECT_EQ(stalled.stall_ticks.front(), 1805);
  EXPECT_EQ(stalled.stall_ticks.back(), 3000);
  EXPECT_TRUE(stalled.before_end);
}

TEST(PoseTrailTest, ARunThatDoesNotStallWritesNoneOfThem) {
  for (const char* reason : {"cycles done", "max sim time", "stable", "interrupted"}) {
    const Ended e = RunAndEnd(reason);
    EXPECT_EQ(e.poses, 3) << reason;
    EXPECT_TRUE(e.stall_ticks.empty()) << reason;
  }
}

}  // namespace
}  // namespace bioforage::supervisor
