// Each search rotation's own angle (brain.search_turn_spread_deg): the seeded draws, and the
// network turning each rotation by the angle drawn for it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "agent/network.h"
#include "agent/search_turns.h"

namespace bioforage::agent {
namespace {

constexpr double kWheelBase = 0.2;  // m

std::vector<double> Draw(SearchTurnAngles turns, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(turns.Next());
  return out;
}

TEST(SearchTurnsTest, SameSeedSameAnglesOtherSeedsDiffer) {
  EXPECT_EQ(Draw(SearchTurnAngles(45, 7.5, 9), 100), Draw(SearchTurnAngles(45, 7.5, 9), 100));
  EXPECT_NE(Draw(SearchTurnAngles(45, 7.5, 9), 100), Draw(SearchTurnAngles(45, 7.5, 10), 100));
  // Each robot of a run, and each run's seed, has a stream of its own.
  EXPECT_NE(SearchTurnSeed(1, 0), SearchTurnSeed(1, 1));
  EXPECT_NE(SearchTurnSeed(1, 0), SearchTurnSeed(2, 0));
  EXPECT_EQ(SearchTurnSeed(3, 2), SearchTurnSeed(3, 2));
}

TEST(SearchTurnsTest, UniformWithTheConfiguredMeanAndSpread) {
  const std::vector<double> a = Draw(SearchTurnAngles(45, 7.5, 1), 20000);
  double sum = 0, sq = 0, lo = 1e9, hi = -1e9;
  for (double x : a) {
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double mean = sum / a.size();
  for (double x : a) sq += (x - mean) * (x - mean);
  const double sd = std::sqrt(sq / (a.size() - 1));
  EXPECT_NEAR(mean, 45.0, 0.1);                 // standard error 0.03 deg
  EXPECT_NEAR(sd, 7.5 / std::sqrt(3.0), 0.05);  // uniform on +-7.5: 4.33 deg
  EXPECT_GE(lo, 37.5);
  EXPECT_LT(hi, 52.5);
  EXPECT_LT(lo, 37.6);  // the whole range is used
  EXPECT_GT(hi, 52.4);
  // Spread 0: every rotation is the mean, exactly.
  for (double x : Draw(SearchTurnAngles(45, 0, 1), 100)) EXPECT_EQ(x, 45.0);
}

TEST(SearchTurnsTest, RefusesASpreadThatCouldReverseTheTurn) {
  EXPECT_THROW(SearchTurnAngles(45, 45, 1), std::invalid_argument);
  EXPECT_THROW(SearchTurnAngles(45, -1, 1), std::invalid_argument);
  EXPECT_THROW(SearchTurnAngles(0, 0, 1), std::invalid_argument);
}

const ForagingParams& Calibrated() {
  static const ForagingParams p =
      ForagingNetwork::Calibrate(ForagingParams{}, 0.25, 0.15, 45.0, kWheelBase);
  return p;
}

NetworkInputs Nothing() {
  NetworkInputs in;
  in.vision.assign(1, {0.0, 0.0, 0.0});
  in.target.assign(1, 0.0);
  return in;
}

TEST(SearchTurnsTest, SpreadZeroIsTheCalibratedSearchBitForBit) {
  ForagingNetwork plain({'B'}, Calibrated()), zero({'B'}, Calibrated());
  zero.SetSearchTurns(SearchTurnAngles(45, 0, 5));
  for (int i = 0; i < 400; ++i) {
    const std::array<double, 2> a = plain.Step(Nothing()), b = zero.Step(Nothing());
    ASSERT_EQ(a[0], b[0]) << i;
    ASSERT_EQ(a[1], b[1]) << i;
  }
}

struct Rotation {
  double drawn_deg;
  double turned_deg;
};

// The network left alone: per beat of K, the angle drawn for it and the clockwise rotation
// its wheels made until the next beat. Now and then (once in about 900 beats) K fires a doublet,
// two spikes 11 ms apart: the second reopens the K -> S synapse with the next angle drawn, and
// the two make one rotation of that angle.
std::vector<Rotation> Rotations(ForagingNetwork* net, int ticks) {
  std::vector<Rotation> out;
  const double tick_s = Calibrated().steps_per_tick * Calibrated().dt_ms / 1000.0;
  double angle = 0, drawn = -1;
  int last_beat = -100;
  for (int i = 0; i < ticks; ++i) {
    const double pending = net->next_search_turn_deg();
    const std::array<double, 2> w = net->Step(Nothing());
    if (net->last_tick_spikes(net->k()) > 0) {
      const bool doublet = i - last_beat <= 2;
      if (drawn >= 0 && !doublet) out.push_back({drawn, angle * 180.0 / std::numbers::pi});
      if (!doublet) angle = 0;
      drawn = pending;
      last_beat = i;
    }
    angle += (w[0] - w[1]) / kWheelBase * tick_s;
  }
  return out;
}

TEST(SearchTurnsTest, EachRotationTurnsTheAngleDrawnForIt) {
  ForagingNetwork net({'B'}, Calibrated());
  net.SetSearchTurns(SearchTurnAngles(45, 15, 3));
  const std::vector<Rotation> r = Rotations(&net, 16000);  // 800 s, about 890 rotations
  ASSERT_GT(r.size(), 800u);
  double sum = 0, error = 0, sq = 0, worst = 0;
  for (const Rotation& x : r) {
    sum += x.turned_deg;
    error += x.turned_deg - x.drawn_deg;
    worst = std::max(worst, std::abs(x.turned_deg - x.drawn_deg));
  }
  const double mean = sum / r.size();
  for (const Rotation& x : r) sq += (x.turned_deg - mean) * (x.turned_deg - mean);
  const double sd = std::sqrt(sq / (r.size() - 1));
  // The configured mean and spread (uniform on +-15 deg: sd 8.66), within a few standard
  // errors of the sample (0.3 deg for the mean) and the read-out's jitter (about 1.5 deg).
  EXPECT_NEAR(mean, 45.0, 1.0);
  EXPECT_NEAR(sd, 15.0 / std::sqrt(3.0), 0.8);
  EXPECT_NEAR(error / r.size(), 0.0, 0.5);  // no bias, short rotations and long alike
  EXPECT_LT(worst, 5.0);                    // one rotation: a spike more or less at the baseline
}

}  // namespace
}  // namespace bioforage::agent
