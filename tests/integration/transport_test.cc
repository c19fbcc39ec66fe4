// The transport layer over real Cyclone DDS on loopback: the domain's lifetime, the topic
// traits with the conversions, and Cyclone's repeated warnings summarised.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "core/util/clock.h"
#include "tests/util/test_util.h"
#include "transport/convert.h"
#include "transport/cyclone_log.h"

namespace bioforage {
namespace {

using testing::UniqueDomain;

TEST(IntegrationTransportTest, TheLastParticipantOfADomainDeletesIt) {
  const int d = UniqueDomain();
  {
    dds::Participant a(d);
    { dds::Participant b(d); }
    // a still holds the domain: it cannot be created again.
    EXPECT_EQ(dds_create_domain(d, dds::LoopbackConfigXml().c_str()),
              DDS_RETCODE_PRECONDITION_NOT_MET);
  }
  // Both gone: the domain went with them.
  const dds_entity_t again = dds_create_domain(d, dds::LoopbackConfigXml().c_str());
  EXPECT_GT(again, 0);
  if (again > 0) dds_delete(again);
}

// Takes one sample of `reader` within a few seconds.
template <typename Tr, typename Msg>
bool TakeOne(topics::Subscription<Tr>& reader, Msg* out) {
  const double start = NowSeconds();
  bool got = false;
  while (!got && NowSeconds() - start < 10) {
    reader.Wait(std::chrono::milliseconds(100));
    reader.TakeAll([&](const typename Tr::Sample* s, const dds::SampleInfo&) {
      if (s != nullptr && !got) {
        *out = convert::FromSample(*s);
        got = true;
      }
    });
  }
  return got;
}

TEST(IntegrationTransportTest, WorldStateAndFramesRoundTripThroughTheirTopics) {
  const int d = UniqueDomain();
  dds::Participant world(d), agent(d);
  topics::Publication<topics::WorldStateTopic> states(world);
  topics::Subscription<topics::WorldStateTopic> states_in(agent);
  WorldStateMsg ws;
  ws.tick = 42;
  ws.sim_time = 2.1;
  ws.active_target = 3;
  ws.robots = {RobotStateMsg{0, {1.0, -0.5, 0.25}, 3.5, true}, RobotStateMsg{1, {}, 0.0, false}};
  ws.on_target = {0};
  convert::Write(states, ws);
  WorldStateMsg back;
  ASSERT_TRUE(TakeOne(states_in, &back));
  EXPECT_EQ(back.tick, 42);
  EXPECT_EQ(back.active_target, 3);
  ASSERT_EQ(back.robots.size(), 2u);
  EXPECT_DOUBLE_EQ(back.robots[0].pose.y, -0.5);
  EXPECT_FALSE(back.robots[1].alive);
  EXPECT_EQ(back.on_target, (std::vector<int>{0}));

  // A frame for robot 1 reaches robot 1's partition only.
  topics::Publication<topics::SensorFrameTopic> frame1(world, 1);
  topics::Subscription<topics::SensorFrameTopic> agent0(agent, 0), agent1(agent, 1);
  SensorData s;
  s.tick = 7;
  s.width = 2;
  s.height = 1;
  s.rgb = {1, 2, 3, 4, 5, 6};
  s.range_m = {0.1f, 0.2f, 0.3f};
  s.ground_colour = 2;
  convert::Write(frame1, 1, 5, false, s);
  SensorFrameMsg f;
  ASSERT_TRUE(TakeOne(agent1, &f));
  EXPECT_EQ(f.robot, 1);
  EXPECT_EQ(f.cycle, 5);
  EXPECT_EQ(f.data.rgb, s.rgb);
  EXPECT_FLOAT_EQ(f.data.range_m[2], 0.3f);
  EXPECT_EQ(f.data.ground_colour, 2);
  int other = 0;
  agent0.TakeAll(
      [&](const bioforage_msg_SensorFrame* p, const dds::SampleInfo&) { other += p != nullptr; });
  EXPECT_EQ(other, 0);
}

TEST(IntegrationTransportTest, CyclonesRepeatedWarningsAreSummarised) {
  auto ring = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000);
  const std::shared_ptr<spdlog::logger> before = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", ring));
  dds::InstallCycloneLogSummary();
  for (int i = 0; i < 300; ++i) {
    dds_log(DDS_LC_WARNING, __FILE__, __LINE__, "test",
            "ddsi_udp_conn_write to udp/127.0.0.1:%d failed with retcode -1\n", 7400 + i % 4);
  }
  dds::FlushCycloneLogSummary();
  const std::vector<std::string> lines = ring->last_formatted();
  ASSERT_GE(lines.size(), 2u);
  EXPECT_LE(lines.size(), 4u);  // the first, a summary per second passed, the rest at the flush
  EXPECT_NE(lines.front().find("cyclone: ddsi_udp_conn_write"), std::string::npos) << lines.front();
  EXPECT_NE(lines.back().find("times in"), std::string::npos) << lines.back();
  spdlog::set_default_logger(before);
}

}  // namespace
}  // namespace bioforage
