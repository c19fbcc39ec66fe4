// The run log records a tick's poses without allocating: the pose entry and the record's frame
// buffer are kept. This binary counts every malloc / calloc / realloc
// (tests/util/count_allocations.h).
#include <gtest/gtest.h>

#include <vector>

#include "core/config.h"
#include "core/record_io.h"
#include "supervisor/run_log.h"
#include "tests/util/count_allocations.h"
#include "tests/util/test_util.h"

namespace bioforage::supervisor {
namespace {

using testing::Allocations;

TEST(RunLogAllocationTest, RecordingATicksPosesAllocatesNothing) {
  testing::ScratchDir dir("runlog-alloc");
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(4);
  cfg.mutable_timing()->set_record_pose_every(1);
  int poses = 0;
  {
    RunLog log(dir.path(), cfg, 42);
    std::vector<RobotTick> robots(4);
    for (RobotTick& r : robots) r.alive = true;
    log.OnTick(0, 0.0, 0, 0, robots);  // the first entry sizes the kept messages and buffer
    log.OnTick(1, 0.05, 0, 0, robots);
    const long before = Allocations();
    for (int t = 2; t < 52; ++t) {
      robots[t % 4].pose.x += 0.01;
      log.OnTick(t, 0.05 * t, 0, 0, robots);
    }
    EXPECT_EQ(Allocations() - before, 0);
  }
  ASSERT_TRUE(ReadRecord(dir.path() + "/run.pb", [&](const record::RecordEntry& e) {
    if (!e.has_poses()) return;
    EXPECT_EQ(e.poses().tick(), poses);
    EXPECT_EQ(e.poses().robot_size(), 4);
    ++poses;
  }));
  EXPECT_EQ(poses, 52);
}

}  // namespace
}  // namespace bioforage::supervisor
