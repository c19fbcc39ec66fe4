// What arrives every tick is converted without allocating once the node's kept struct has grown
// (no per-tick allocation): a sensor frame into the agent's SensorFrameMsg, a world
// state into the supervisor's WorldStateMsg, and a world state written through the scratch of
// convert::Write (here measured on the sample building only: no writer is created).
#include <gtest/gtest.h>

#include <vector>

#include "tests/util/count_allocations.h"
#include "transport/convert.h"

namespace bioforage::convert {
namespace {

using testing::Allocations;

bioforage_msg_SensorFrame Frame(std::vector<uint8_t>& rgb, long long tick) {
  bioforage_msg_SensorFrame f{};
  f.robot_id = 3;
  f.tick = tick;
  f.width = 64;
  f.height = 32;
  dds::Borrow(&f.image, rgb);
  f.range_m[1] = 0.5f;
  f.contact[2] = true;
  f.ground_colour = 2;
  return f;
}

TEST(ConvertAllocationTest, AFrameIntoAKeptMessageAllocatesNothing) {
  std::vector<uint8_t> rgb(64 * 32 * 3, 7);
  SensorFrameMsg kept;
  FromSample(Frame(rgb, 1), &kept);  // grows kept's image once
  const long before = Allocations();
  for (long long t = 2; t < 50; ++t) FromSample(Frame(rgb, t), &kept);
  EXPECT_EQ(Allocations() - before, 0);
  EXPECT_EQ(kept.data.tick, 49);
  EXPECT_EQ(kept.robot, 3);
  EXPECT_EQ(kept.data.rgb, rgb);
  EXPECT_FLOAT_EQ(kept.data.range_m[1], 0.5f);
  EXPECT_TRUE(kept.data.contact[2]);
  EXPECT_EQ(kept.data.ground_colour, 2);
}

TEST(ConvertAllocationTest, TheReturningFormGivesTheSameMessage) {
  std::vector<uint8_t> rgb(64 * 32 * 3, 9);
  SensorFrameMsg kept;
  FromSample(Frame(rgb, 5), &kept);
  const SensorFrameMsg fresh = FromSample(Frame(rgb, 5));
  EXPECT_EQ(fresh.data.rgb, kept.data.rgb);
  EXPECT_EQ(fresh.data.tick, kept.data.tick);
  EXPECT_EQ(fresh.robot, kept.robot);
}

TEST(ConvertAllocationTest, AWorldStateIntoAKeptMessageAllocatesNothing) {
  std::vector<bioforage_msg_RobotState> robots(16);
  for (int i = 0; i < 16; ++i) robots[i] = {i, {0.1 * i, -0.1 * i, 0.5}, 1.0 * i, i % 2 == 0};
  std::vector<int32_t> on = {4, 2};
  bioforage_msg_WorldState ws{};
  ws.tick = 10;
  dds::Borrow(&ws.robots, robots);
  dds::Borrow(&ws.on_target, on);
  WorldStateMsg kept;
  FromSample(ws, &kept);
  const long before = Allocations();
  for (int t = 11; t < 50; ++t) {
    ws.tick = t;
    FromSample(ws, &kept);
  }
  EXPECT_EQ(Allocations() - before, 0);
  ASSERT_EQ(kept.robots.size(), 16u);
  EXPECT_EQ(kept.tick, 49);
  EXPECT_EQ(kept.robots[5].robot, 5);
  EXPECT_DOUBLE_EQ(kept.robots[5].pose.x, 0.5);
  EXPECT_FALSE(kept.robots[5].alive);
  EXPECT_EQ(kept.on_target, (std::vector<int>{4, 2}));
  // A smaller team next: the kept message shrinks to it.
  robots.resize(4);
  dds::Borrow(&ws.robots, robots);
  FromSample(ws, &kept);
  EXPECT_EQ(kept.robots.size(), 4u);
}

}  // namespace
}  // namespace bioforage::convert
