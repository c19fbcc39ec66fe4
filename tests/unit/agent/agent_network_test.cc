// The foraging network (Fig. 1): the vision neurons' I_ina = 14 gate, and the behaviour the
// network decides from its inputs: approach, search, obstacle avoidance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "agent/network.h"
#include "core/config_rules.h"
#include "core/types.h"

namespace bioforage::agent {
namespace {

constexpr double kWheelBase = 0.2;  // m
constexpr double kForward = 0.25;   // m/s, brain.forward_speed_mps
constexpr double kTurn = 0.15;      // m/s, brain.turn_speed_mps

const ForagingParams& Calibrated() {
  static const ForagingParams p =
      ForagingNetwork::Calibrate(ForagingParams{}, kForward, kTurn, 45.0, kWheelBase);
  return p;
}

NetworkInputs Nothing(int colours = 1) {
  NetworkInputs in;
  in.vision.assign(colours, {0.0, 0.0, 0.0});
  in.target.assign(colours, 0.0);
  return in;
}

struct Motion {
  double forward = 0;  // mean (l + r) / 2, m/s
  double yaw = 0;      // mean (r - l) / wheel base, rad/s, + counter-clockwise
};

Motion Drive(ForagingNetwork* net, const NetworkInputs& in, int ticks) {
  Motion m;
  for (int i = 0; i < ticks; ++i) {
    const std::array<double, 2> w = net->Step(in);
    m.forward += (w[0] + w[1]) / 2.0 / ticks;
    m.yaw += (w[1] - w[0]) / kWheelBase / ticks;
  }
  return m;
}

Motion Drive(const NetworkInputs& in, int ticks, double vth = 20.0) {
  ForagingNetwork net({'B'}, Calibrated());
  net.SetThresholds({vth});
  return Drive(&net, in, ticks);
}

// The config validator bounds the approach and turn speeds by the read-out's fastest wheel speed
// (core/config_rules.h); Calibrate refuses anything faster.
TEST(NetworkTest, TheValidatorsSpeedBoundIsTheReadOutsFastest) {
  const ForagingParams p;
  EXPECT_DOUBLE_EQ(p.wheel_gain * p.baseline_hz, config_rules::kReadOutTopSpeedMps);
}

TEST(NetworkTest, HasTheLayersOfFigureOne) {
  ForagingNetwork net({'B', 'Y'}, Calibrated());
  const SpikingNetwork& n = net.net();
  for (const char* name : {"C_L",  "C_C",  "C_R",  "D_L",  "D_C",  "D_R", "VB_L", "VB_C",
                           "VB_R", "TB",   "VY_L", "VY_C", "VY_R", "TY",  "IO_L", "IO_C",
                           "IO_R", "IV_L", "IV_C", "IV_R", "K",    "S",   "O_L",  "O_R"}) {
    EXPECT_GE(n.Find(name), 0) << name;
  }
  EXPECT_EQ(n.size(), 6 + 2 * 4 + 6 + 2 + 2);
  EXPECT_EQ(net.colours(), 2);
}

// Spikes of colour 0's vision neurons over 3 s with the stimulus s on the centre third.
int VisionSpikes(double vth, double s) {
  ForagingNetwork net({'B'}, Calibrated());
  net.SetThresholds({vth});
  NetworkInputs in = Nothing();
  in.vision[0] = {0.0, s, 0.0};
  int spikes = 0;
  for (int i = 0; i < 60; ++i) {
    net.Step(in);
    for (int x = 0; x < 3; ++x) spikes += net.last_tick_spikes(net.v(0, x));
  }
  return spikes;
}

TEST(NetworkTest, VisionNeuronGatedByTheAdaptationBias) {
  // Below I_ina = 14: silent even with the colour in full view.
  for (double vth : {0.0, 10.0, 13.4, 13.8}) EXPECT_EQ(VisionSpikes(vth, 1.0), 0) << vth;
  // From 14 on it fires when its colour is seen, faster the higher the bias.
  const int at14 = VisionSpikes(14.0, 1.0), at17 = VisionSpikes(17.0, 1.0),
            at20 = VisionSpikes(20.0, 1.0), at22 = VisionSpikes(22.0, 1.0);
  EXPECT_GT(at14, 0);
  EXPECT_GT(at17, at14);
  EXPECT_GT(at20, at17);
  EXPECT_GT(at22, at20);
  // Never without it, even at the top bias 22 (< the rheobase 22.5625).
  EXPECT_EQ(VisionSpikes(22.0, 0.0), 0);
  // The gain that places the gate: I* - I_ina + margin.
  ForagingNetwork net({'B'}, Calibrated());
  EXPECT_NEAR(net.vision_gain(), 22.5625 - 14.0 + 0.1, 1e-12);
}

TEST(NetworkTest, TargetAheadMovesForwardAtTheFixedSpeed) {
  NetworkInputs in = Nothing();
  in.vision[0] = {0.0, 1.0, 0.0};
  const Motion m = Drive(in, 100);
  EXPECT_NEAR(m.forward, kForward, 0.04);
  EXPECT_LT(std::abs(m.yaw), 0.1);
}

// The paper: "If a target is present in the environment the robots move toward it with a fixed
// speed". The threshold decides whether a target attracts, not how fast the robot goes to it:
// from just above the gate (14.6) to the top (22) the approach speed is forward_speed_mps, within
// the read-out's granularity (a spike of O_x more or less per tick is 0.04 m/s; O_x switches
// between two rates near the calibrated one). Before the leave move it was 0.12 m/s at 14.6 and
// 0.28 m/s at 22.
TEST(NetworkTest, ApproachSpeedDoesNotDependOnTheThreshold) {
  NetworkInputs in = Nothing();
  in.vision[0] = {0.0, 1.0, 0.0};
  std::vector<double> speeds;
  for (double vth : {14.6, 18.0, 22.0}) {
    const Motion m = Drive(in, 100, vth);
    EXPECT_NEAR(m.forward, kForward, 0.035) << "g_a V_th " << vth;
    EXPECT_LT(std::abs(m.yaw), 0.1) << "g_a V_th " << vth;
    speeds.push_back(m.forward);
  }
  const auto [lo, hi] = std::minmax_element(speeds.begin(), speeds.end());
  EXPECT_LT(*hi - *lo, 0.05) << "14.6: " << speeds[0] << ", 18: " << speeds[1]
                             << ", 22: " << speeds[2] << " m/s";
}

TEST(NetworkTest, TargetOnASideTurnsTowardIt) {
  NetworkInputs in = Nothing();
  in.vision[0] = {1.0, 0.0, 0.0};
  const Motion left = Drive(in, 40);
  EXPECT_GT(left.yaw, 0.5);  // counter-clockwise, toward the left
  in.vision[0] = {0.0, 0.0, 1.0};
  const Motion right = Drive(in, 40);
  EXPECT_LT(right.yaw, -0.5);
  // Left and centre: forward and left.
  in.vision[0] = {1.0, 1.0, 0.0};
  const Motion both = Drive(in, 40);
  EXPECT_GT(both.forward, 0.1);
  EXPECT_GT(both.yaw, 0.3);
}

TEST(NetworkTest, NothingInViewSearchesClockwiseOnTheSpot) {
  const Motion m = Drive(Nothing(), 400);
  EXPECT_LT(m.yaw, -0.5);                // clockwise
  EXPECT_LT(std::abs(m.forward), 0.02);  // on the spot
}

// retrieval.search_forward_m > 0: each 45 deg rotation on the spot is followed by a forward move
// of about that length (the network's search-forward neuron F), not by a pause standing still.
TEST(NetworkTest, SearchWithForwardMovesRotatesThenAdvances) {
  static const ForagingParams p =
      ForagingNetwork::Calibrate(ForagingParams{}, kForward, kTurn, 45.0, kWheelBase, 0.3);
  ForagingNetwork net({'B'}, p);
  net.SetThresholds({20.0});
  ASSERT_GE(net.f(), 0);
  const NetworkInputs in = Nothing();
  double turned = 0, path = 0;
  int beats = 0;
  const double dt = 0.05;
  for (int i = 0; i < 400; ++i) {  // 20 s
    const std::array<double, 2> w = net.Step(in);
    turned += (w[1] - w[0]) / kWheelBase * dt;
    path += std::max(0.0, (w[0] + w[1]) / 2.0) * dt;
    if (net.last_tick_spikes(net.k()) > 0) ++beats;
  }
  ASSERT_GE(beats, 5);
  // Clockwise about 45 deg per beat, and about 0.3 m forward per beat.
  EXPECT_NEAR(-turned * 180.0 / std::numbers::pi / beats, 45.0, 6.0);
  EXPECT_NEAR(path / beats, 0.3, 0.08);
  // Without a forward move there is no F neuron and the robot stays on the spot.
  ForagingNetwork still({'B'}, Calibrated());
  EXPECT_EQ(still.f(), -1);
}

// leave_m > 0 (retrieval.leave_m, the default): after a retrieval of its own the robot drives
// forward about leave_m, off the disc, and then searches on the spot; without a retrieval F is
// silent and the search has no forward move.
TEST(NetworkTest, AfterARetrievalTheRobotLeavesThenSearchesOnTheSpot) {
  ForagingParams base;
  base.leave_m = 0.4;
  static const ForagingParams p =
      ForagingNetwork::Calibrate(base, kForward, kTurn, 45.0, kWheelBase, 0.0);
  ForagingNetwork net({'B'}, p);
  net.SetThresholds({22.0});
  ASSERT_GE(net.f(), 0);
  NetworkInputs in = Nothing();
  in.vision[0] = {0.0, 1.0, 0.0};
  for (int i = 0; i < 40; ++i) net.Step(in);  // approaching
  in.target[0] = 1.0;                         // on the disc: retrieved
  net.Step(in);
  in = Nothing();  // the next target is elsewhere
  const double dt = 0.05;
  double path = 0, turned = 0;
  for (int i = 0; i < 50; ++i) {  // 2.5 s: the leave move
    const std::array<double, 2> w = net.Step(in);
    path += (w[0] + w[1]) / 2.0 * dt;
    turned += (w[1] - w[0]) / kWheelBase * dt;
  }
  EXPECT_NEAR(path, 0.5, 0.15);  // about leave_m, after the approach's own run-out
  EXPECT_LT(std::abs(turned), 0.2);
  path = turned = 0;
  for (int i = 0; i < 100; ++i) {  // then 5 s of search: on the spot, clockwise
    const std::array<double, 2> w = net.Step(in);
    path += (w[0] + w[1]) / 2.0 * dt;
    turned += (w[1] - w[0]) / kWheelBase * dt;
  }
  EXPECT_LT(std::abs(path), 0.05);
  EXPECT_LT(turned, -2.0);
}

// The escape (retrieval.escape_after_turns, beyond the paper, docs/model.md "The escape"): after
// a full turn of fruitless rotations the robot drives about escape_m forward, then searches on
// the spot again; an attractive target in view resets the count.
const ForagingParams& WithEscape() {
  static const ForagingParams p = [] {
    ForagingParams base;
    base.leave_m = 0.4;
    base.escape_m = 0.4;
    ForagingParams q = ForagingNetwork::Calibrate(base, kForward, kTurn, 45.0, kWheelBase, 0.0);
    q.escape_after_turns = 8;
    return q;
  }();
  return p;
}

TEST(NetworkTest, AfterAFruitlessFullTurnTheRobotEscapesForwardThenSearchesAgain) {
  ForagingNetwork net({'B'}, WithEscape());
  net.SetThresholds({20.0});
  ASSERT_GE(net.e(), 0);
  ASSERT_GE(net.f(), 0);
  const NetworkInputs in = Nothing();
  const double dt = 0.05;
  // Per escape: the rotations (K beats) before it and the path of its forward move.
  std::vector<int> beats_before;
  std::vector<double> paths;
  std::vector<double> turned_during;
  int beats = 0;
  bool moving = false;
  for (int i = 0; i < 800; ++i) {  // 40 s
    const std::array<double, 2> w = net.Step(in);
    const double forward = (w[0] + w[1]) / 2.0;
    if (net.last_tick_spikes(net.k()) > 0 && !moving) ++beats;
    const bool now = net.last_tick_spikes(net.f()) > 0;
    if (now && !moving) {
      beats_before.push_back(beats);
      paths.push_back(0);
      turned_during.push_back(0);
      beats = 0;
    }
    moving = now || (moving && forward > 0.05);
    if (moving) {
      paths.back() += forward * dt;
      turned_during.back() += (w[1] - w[0]) / kWheelBase * dt;
    }
  }
  ASSERT_GE(paths.size(), 3u);
  for (size_t k = 0; k < paths.size(); ++k) {
    EXPECT_EQ(beats_before[k], 8) << "escape " << k;  // a full turn of 45 deg rotations
    EXPECT_NEAR(paths[k], 0.4, 0.12) << "escape " << k;
    EXPECT_LT(std::abs(turned_during[k]), 0.25) << "escape " << k;  // straight ahead
  }
}

TEST(NetworkTest, AnAttractiveTargetInViewResetsTheEscapesCountAnUnattractiveOneDoesNot) {
  for (const double vth : {20.0, 10.0}) {
    ForagingNetwork net({'B'}, WithEscape());
    net.SetThresholds({vth});
    NetworkInputs in = Nothing();
    for (int i = 0; i < 60; ++i) net.Step(in);  // 3 s: a few fruitless rotations
    ASSERT_GE(net.fruitless_turns(), 2) << "vth " << vth;
    in.vision[0] = {0.0, 1.0, 0.0};
    for (int i = 0; i < 10; ++i) net.Step(in);
    if (vth > 14.0) {
      EXPECT_EQ(net.fruitless_turns(), 0);
    } else {
      EXPECT_GE(net.fruitless_turns(), 2);
    }
  }
}

TEST(NetworkTest, WithoutTheEscapeThereIsNoEscapeNeuron) {
  ForagingNetwork net({'B'}, Calibrated());
  EXPECT_EQ(net.e(), -1);
  EXPECT_EQ(net.f(), -1);
  ForagingParams uncalibrated = Calibrated();
  uncalibrated.escape_after_turns = 8;  // without escape_m calibrated: refused
  EXPECT_THROW(ForagingNetwork({'B'}, uncalibrated), std::invalid_argument);
}

TEST(NetworkTest, UnattractiveColourInViewIsIgnored) {
  NetworkInputs in = Nothing();
  in.vision[0] = {0.0, 1.0, 0.0};
  const Motion m = Drive(in, 400, 13.4);
  EXPECT_LT(m.yaw, -0.5);  // it keeps searching
  EXPECT_LT(std::abs(m.forward), 0.02);
}

TEST(NetworkTest, ObstacleOnTheLeftTurnsRightAndViceVersa) {
  NetworkInputs in = Nothing();
  in.proximity = {0.6, 0.0, 0.0};  // 0.1 m on the left
  const Motion left = Drive(in, 40);
  EXPECT_LT(left.yaw, -0.5);
  in.proximity = {0.0, 0.0, 0.6};
  const Motion right = Drive(in, 40);
  EXPECT_GT(right.yaw, 0.5);
  // A contact alone does the same.
  in = Nothing();
  in.contact = {0.0, 0.0, 1.0};
  EXPECT_GT(Drive(in, 40).yaw, 0.5);
  in.contact = {1.0, 0.0, 0.0};
  EXPECT_LT(Drive(in, 40).yaw, -0.5);
}

TEST(NetworkTest, ObstacleAheadBacksOffTurningRight) {
  NetworkInputs in = Nothing();
  in.proximity = {0.0, 0.6, 0.0};
  const Motion m = Drive(in, 40);
  EXPECT_LT(m.forward, -0.05);
  EXPECT_LT(m.yaw, -0.3);
}

TEST(NetworkTest, ObstaclesTakePrecedenceOverTargets) {
  // Another robot between this one and the target: avoid it rather than push on.
  NetworkInputs in = Nothing();
  in.vision[0] = {0.0, 1.0, 0.0};
  in.proximity = {0.0, 0.8, 0.0};
  const Motion m = Drive(in, 40);
  EXPECT_LT(m.forward, -0.05);
}

TEST(NetworkTest, FarObstacleIsIgnored) {
  NetworkInputs in = Nothing();
  in.vision[0] = {0.0, 1.0, 0.0};
  in.proximity = {0.0, 0.0, 0.0};
  EXPECT_GT(Drive(in, 40).forward, 0.15);
}

TEST(NetworkTest, TargetNeuronFiresOnTheTargetOnly) {
  ForagingNetwork net({'B', 'Y'}, Calibrated());
  NetworkInputs in = Nothing(2);
  net.Step(in);
  EXPECT_FALSE(net.target_spiked(0));
  EXPECT_FALSE(net.target_spiked(1));
  in.target = {0.0, 1.0};
  net.Step(in);  // one tick on the target is enough
  EXPECT_FALSE(net.target_spiked(0));
  EXPECT_TRUE(net.target_spiked(1));
}

TEST(NetworkTest, DeterministicBitForBit) {
  ForagingNetwork a({'B', 'Y'}, Calibrated()), b({'B', 'Y'}, Calibrated());
  a.SetThresholds({20.0, 17.0});
  b.SetThresholds({20.0, 17.0});
  NetworkInputs in = Nothing(2);
  for (int i = 0; i < 300; ++i) {
    in.vision[i / 100 % 2] = {i % 3 == 0 ? 1.0 : 0.0, 0.5, 0.0};
    in.proximity[kLeft] = (i % 50) / 50.0;
    const std::array<double, 2> wa = a.Step(in), wb = b.Step(in);
    ASSERT_EQ(wa[0], wb[0]) << i;
    ASSERT_EQ(wa[1], wb[1]) << i;
  }
}

TEST(NetworkTest, NoiseIsSeededAndReproducible) {
  ForagingNetwork a({'B'}, Calibrated()), b({'B'}, Calibrated()), c({'B'}, Calibrated());
  a.net().set_noise(3.0, 42);
  b.net().set_noise(3.0, 42);
  c.net().set_noise(3.0, 43);
  NetworkInputs in = Nothing();
  in.proximity = {0.3, 0.0, 0.0};
  bool differs = false;
  for (int i = 0; i < 200; ++i) {
    const std::array<double, 2> wa = a.Step(in), wb = b.Step(in), wc = c.Step(in);
    ASSERT_EQ(wa[0], wb[0]);
    ASSERT_EQ(wa[1], wb[1]);
    differs = differs || wa[0] != wc[0] || wa[1] != wc[1];
  }
  EXPECT_TRUE(differs);
}

TEST(NetworkTest, InputFloorKeepsTheSchemeStable) {
  // Strong inhibition: without the floor a half step of -800 would overshoot past the peak.
  SpikingNetwork net;
  const int n = net.AddNeuron("n", -800.0);
  net.Run(1000, 1.0);
  EXPECT_EQ(net.count(n), 0u);
  EXPECT_GT(net.v(n), -110.0);
  EXPECT_EQ(net.last_input(n), -40.0);
}

TEST(NetworkTest, SynapseGatingSaturates) {
  // pre fires fast; post receives weight * x with x in [0, 1].
  SpikingNetwork net;
  const int pre = net.AddNeuron("pre", 200.0);
  const int post = net.AddNeuron("post", 0.0);
  net.AddSynapse(pre, post, 10.0, 20.0);
  net.Run(500, 1.0);
  EXPECT_GT(net.count(pre), 100u);
  EXPECT_LE(net.last_input(post), 10.0 + 1e-12);
  EXPECT_GT(net.last_input(post), 5.0);
}

}  // namespace
}  // namespace bioforage::agent
