// The DDS layer over real Cyclone DDS on loopback: the shipped config loads, samples flow, the
// per-robot partitions keep agents from seeing each other's frames, and late joiners get the
// latest lockstep sample.
#include "transport/dds.h"

#include <bioforage.h>
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <thread>

#include "core/util/clock.h"
#include "tests/util/test_util.h"
#include "transport/topics.h"

namespace bioforage::dds {
namespace {

using std::chrono::milliseconds;

// Takes from `reader` until `n` valid samples arrived or 5 s passed.
template <typename T, typename F>
int TakeUntil(Reader<T>& reader, int n, F&& on_sample) {
  int got = 0;
  const double start = NowSeconds();
  while (got < n && NowSeconds() - start < 5.0) {
    reader.Wait(milliseconds(50));
    reader.TakeAll([&](const T* s, const dds::SampleInfo&) {
      if (s != nullptr) {
        ++got;
        on_sample(*s);
      }
    });
  }
  return got;
}

TEST(DdsTest, LoopbackConfigKeepsTrafficOnLoopback) {
  const std::string& xml = LoopbackConfigXml();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer Address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>110</MaxAutoParticipantIndex>"), std::string::npos);
}

TEST(DdsTest, CommandsFlowBetweenTwoParticipants) {
  const int domain = testing::UniqueDomain();
  Participant a(domain);
  Participant b(domain);
  Topic<bioforage_msg_MotorCommand> ta(a, &bioforage_msg_MotorCommand_desc, topics::kMotorCommand);
  Topic<bioforage_msg_MotorCommand> tb(b, &bioforage_msg_MotorCommand_desc, topics::kMotorCommand);
  Writer<bioforage_msg_MotorCommand> w(a, ta, topics::LockstepQos());
  Reader<bioforage_msg_MotorCommand> r(b, tb, topics::LockstepQos());
  for (int robot = 0; robot < 3; ++robot) {
    bioforage_msg_MotorCommand c{};
    c.robot_id = robot;
    c.tick = 7;
    c.left_mps = 0.1 * robot;
    w.Write(c);
  }
  std::set<int> robots;
  EXPECT_EQ(TakeUntil(r, 3,
                      [&](const bioforage_msg_MotorCommand& c) {
                        EXPECT_EQ(c.tick, 7);
                        EXPECT_DOUBLE_EQ(c.left_mps, 0.1 * c.robot_id);
                        robots.insert(c.robot_id);
                      }),
            3);
  EXPECT_EQ(robots, (std::set<int>{0, 1, 2}));
}

TEST(DdsTest, SensorFramePartitionsSeparateRobots) {
  const int domain = testing::UniqueDomain();
  Participant world(domain);
  Participant agent1(domain);
  Topic<bioforage_msg_SensorFrame> tw(world, &bioforage_msg_SensorFrame_desc, topics::kSensorFrame);
  Topic<bioforage_msg_SensorFrame> ta(agent1, &bioforage_msg_SensorFrame_desc,
                                      topics::kSensorFrame);
  Writer<bioforage_msg_SensorFrame> w0(world, tw, topics::SensorFrameQos(0));
  Writer<bioforage_msg_SensorFrame> w1(world, tw, topics::SensorFrameQos(1));
  Reader<bioforage_msg_SensorFrame> r1(agent1, ta, topics::SensorFrameQos(1));
  std::vector<uint8_t> image(64 * 32 * 3, 9);
  for (int robot : {0, 1}) {
    bioforage_msg_SensorFrame f{};
    f.robot_id = robot;
    f.tick = 3;
    f.width = 64;
    f.height = 32;
    Borrow(&f.image, image);
    (robot == 0 ? w0 : w1).Write(f);
  }
  int frames = 0;
  TakeUntil(r1, 1, [&](const bioforage_msg_SensorFrame& f) {
    EXPECT_EQ(f.robot_id, 1);
    EXPECT_EQ(f.image._length, image.size());
    EXPECT_EQ(f.image._buffer[100], 9);
    ++frames;
  });
  EXPECT_EQ(frames, 1);
  // Nothing of robot 0 arrives later either.
  r1.Wait(milliseconds(300));
  r1.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds::SampleInfo&) {
    if (f != nullptr) ADD_FAILURE() << "agent 1 received robot " << f->robot_id << "'s frame";
  });
}

TEST(DdsTest, LateJoinerGetsTheLatestLockstepSample) {
  const int domain = testing::UniqueDomain();
  Participant sup(domain);
  Topic<bioforage_msg_TargetState> ts(sup, &bioforage_msg_TargetState_desc, topics::kTargetState);
  Writer<bioforage_msg_TargetState> w(sup, ts, topics::LockstepQos());
  for (int tick = 0; tick < 5; ++tick) {
    bioforage_msg_TargetState t{};
    t.tick = tick;
    t.active_target = tick % 4;
    w.Write(t);
  }
  // A reader that appears afterwards still gets the last one (transient-local, depth 1).
  Participant world(domain);
  Topic<bioforage_msg_TargetState> tw(world, &bioforage_msg_TargetState_desc, topics::kTargetState);
  Reader<bioforage_msg_TargetState> r(world, tw, topics::LockstepQos());
  long long last = -1;
  int n = 0;
  TakeUntil(r, 1, [&](const bioforage_msg_TargetState& t) {
    last = t.tick;
    ++n;
  });
  EXPECT_EQ(n, 1);
  EXPECT_EQ(last, 4);
}

TEST(DdsTest, DeletedWriterIsReportedGone) {
  const int domain = testing::UniqueDomain();
  Participant world(domain);
  Topic<bioforage_msg_MotorCommand> tw(world, &bioforage_msg_MotorCommand_desc,
                                       topics::kMotorCommand);
  Reader<bioforage_msg_MotorCommand> r(world, tw, topics::LockstepQos());
  {
    Participant agent(domain);
    Topic<bioforage_msg_MotorCommand> ta(agent, &bioforage_msg_MotorCommand_desc,
                                         topics::kMotorCommand);
    Writer<bioforage_msg_MotorCommand> w(agent, ta, topics::LockstepQos());
    bioforage_msg_MotorCommand c{};
    c.robot_id = 2;
    c.tick = -1;
    w.Write(c);
    EXPECT_EQ(TakeUntil(r, 1, [](const bioforage_msg_MotorCommand&) {}), 1);
  }  // the agent's participant goes
  bool gone = false;
  const double start = NowSeconds();
  while (!gone && NowSeconds() - start < 5.0) {
    r.Wait(milliseconds(50));
    r.TakeAll([&](const bioforage_msg_MotorCommand* c, const dds::SampleInfo& info) {
      if (c == nullptr && info.instance != SampleInfo::Instance::kAlive) gone = true;
    });
  }
  EXPECT_TRUE(gone);
}

}  // namespace
}  // namespace bioforage::dds
