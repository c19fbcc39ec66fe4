// Threshold adaptation (eqs. 3 to 5): exact numbers over scripted reward series for alpha = 1
// and alpha = 0.5, the bounds, the LTM window, and the I_ina = 14 line in the network.
#include <gtest/gtest.h>

#include <deque>
#include <string>
#include <vector>

#include "agent/adaptation.h"
#include "agent/network.h"
#include "core/types.h"

namespace bioforage::agent {
namespace {

constexpr double kTol = 1e-9;
enum { B = 0, Y = 1, R = 2, V = 3 };

AdaptationParams Params(double alpha,
                        config::Brain::LtmMode mode = config::Brain::LTM_LOSS_HISTORY) {
  AdaptationParams p;  // the paper's: dV_D 1.8, dV_H -0.6, start 20, [0, 22], N 5, m 0.2
  p.alpha = alpha;
  p.ltm_mode = mode;
  return p;
}

void Reward(ThresholdAdaptation* a, const std::vector<int>& retrieved) {
  for (int c : retrieved) a->Retrieved(c);
  a->OnReward();
}

void ExpectThresholds(const ThresholdAdaptation& a, const std::vector<double>& want,
                      const std::string& when) {
  ASSERT_EQ(a.size(), static_cast<int>(want.size()));
  for (int i = 0; i < a.size(); ++i) EXPECT_NEAR(a.threshold(i), want[i], kTol) << when << " " << i;
}

TEST(AdaptationTest, ParamsFromConfigDefaultsAreThePapers) {
  const AdaptationParams p = AdaptationParams::FromConfig(config::Brain());
  EXPECT_EQ(p.alpha, 1.0);
  EXPECT_EQ(p.dv_depolarise, 1.8);
  EXPECT_EQ(p.dv_hyperpolarise, -0.6);
  EXPECT_EQ(p.vth_initial, 20.0);
  EXPECT_EQ(p.vth_min, 0.0);
  EXPECT_EQ(p.vth_max, 22.0);
  EXPECT_EQ(p.i_ina, 14.0);
  EXPECT_EQ(p.ltm_window, 5);
  EXPECT_EQ(p.ltm_gain, 0.2);
  EXPECT_EQ(p.ltm_mode, config::Brain::LTM_LOSS_HISTORY);
}

TEST(AdaptationTest, StmOnlyAlphaOneExactSeries) {
  ThresholdAdaptation a(4, Params(1.0));
  ExpectThresholds(a, {20, 20, 20, 20}, "start");
  Reward(&a, {B, Y});
  ExpectThresholds(a, {21.8, 21.8, 19.4, 19.4}, "Rw1");
  Reward(&a, {B});
  ExpectThresholds(a, {22.0, 21.2, 18.8, 18.8}, "Rw2");  // B: 23.6 clamped to 22
  Reward(&a, {});
  ExpectThresholds(a, {21.4, 20.6, 18.2, 18.2}, "Rw3");
  Reward(&a, {R, V, V});  // retrieving twice counts once
  ExpectThresholds(a, {20.8, 20.0, 20.0, 20.0}, "Rw4");
  Reward(&a, {Y});
  ExpectThresholds(a, {20.2, 21.8, 19.4, 19.4}, "Rw5");
  EXPECT_NEAR(a.last_dv_stm()[Y], 1.8, kTol);
  EXPECT_NEAR(a.last_dv_stm()[B], -0.6, kTol);
  // B's window [++---] holds more losses: dV_LTM = -1 is computed, but with alpha = 1 it has
  // no weight (B moved by exactly dV_H above).
  EXPECT_EQ(a.last_dv_ltm()[B], -1.0);
}

TEST(AdaptationTest, StmIsEmptiedByTheReward) {
  ThresholdAdaptation a(4, Params(1.0));
  a.Retrieved(R);
  EXPECT_TRUE(a.stm()[R]);
  EXPECT_FALSE(a.stm()[B]);
  a.OnReward();
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(a.stm()[i]);
  a.OnReward();  // nothing retrieved since: R is hyperpolarised now
  EXPECT_NEAR(a.threshold(R), 21.8 - 0.6, kTol);
  EXPECT_THROW(a.Retrieved(4), std::out_of_range);
}

TEST(AdaptationTest, ClampedToZeroAndTwentyTwo) {
  ThresholdAdaptation a(2, Params(1.0));
  for (int k = 1; k <= 40; ++k) {
    Reward(&a, {0});
    // Colour 0 always retrieved: 21.8, then 22 for ever.
    EXPECT_NEAR(a.threshold(0), k == 1 ? 21.8 : 22.0, kTol) << k;
    // Colour 1 never: 20 - 0.6 k down to 0.2 at k = 33, then 0 (not -0.4).
    const double want = k <= 33 ? 20.0 - 0.6 * k : 0.0;
    EXPECT_NEAR(a.threshold(1), want, kTol) << k;
  }
  EXPECT_EQ(a.threshold(1), 0.0);
  EXPECT_EQ(a.threshold(0), 22.0);
}

TEST(AdaptationTest, CrossingBelowIinaMakesTheColourUnattractive) {
  ThresholdAdaptation a(1, Params(1.0));
  for (int k = 1; k <= 10; ++k) {
    Reward(&a, {});
    EXPECT_TRUE(a.attractive(0)) << k;
  }
  EXPECT_EQ(a.threshold(0), 14.0);  // exactly: no floating-point drift
  Reward(&a, {});
  EXPECT_NEAR(a.threshold(0), 13.4, kTol);
  EXPECT_FALSE(a.attractive(0));
}

TEST(AdaptationTest, LtmTermReadings) {
  const std::deque<int> lost3{-1, -1, +1, -1, +1};  // sum -1: more lost than won
  const std::deque<int> won3{+1, -1, +1, +1, -1};   // sum +1
  const std::deque<int> all_lost{-1, -1, -1, -1, -1};
  const std::deque<int> tie{-1, +1};
  ThresholdAdaptation heaviside(1, Params(0.5, config::Brain::LTM_LOSS_HISTORY));
  EXPECT_EQ(heaviside.LtmTerm(lost3), -1.0);
  EXPECT_EQ(heaviside.LtmTerm(all_lost), -1.0);  // the gain m cannot matter inside H
  EXPECT_EQ(heaviside.LtmTerm(won3), 0.0);
  EXPECT_EQ(heaviside.LtmTerm(tie), 0.0);  // H(0) = 0
  EXPECT_EQ(heaviside.LtmTerm({}), 0.0);
  ThresholdAdaptation ramp(1, Params(0.5, config::Brain::LTM_RAMP));
  EXPECT_NEAR(ramp.LtmTerm(lost3), -0.04, kTol);    // (m / N) * 1
  EXPECT_NEAR(ramp.LtmTerm(all_lost), -0.2, kTol);  // (m / N) * 5 = m
  EXPECT_EQ(ramp.LtmTerm(won3), 0.0);
  ThresholdAdaptation off(1, Params(0.5, config::Brain::LTM_OFF));
  EXPECT_EQ(off.LtmTerm(all_lost), 0.0);
  // The loss count: -(losses in the window) / N, whatever the wins.
  ThresholdAdaptation count(1, Params(0.5, config::Brain::LTM_LOSS_COUNT));
  EXPECT_NEAR(count.LtmTerm(lost3), -0.6, kTol);  // 3 losses of N = 5
  EXPECT_NEAR(count.LtmTerm(won3), -0.4, kTol);   // 2 losses: a colour mostly won still pays
  EXPECT_EQ(count.LtmTerm(all_lost), -1.0);       // the loss-history reading's step, at most
  EXPECT_NEAR(count.LtmTerm(tie), -0.2, kTol);    // a young window: 1 loss of N
  EXPECT_EQ(count.LtmTerm({+1, +1, +1, +1, +1}), 0.0);
  EXPECT_EQ(count.LtmTerm({}), 0.0);
}

TEST(AdaptationTest, StmPlusLtmAlphaHalfExactSeries) {
  // alpha = 0.5, LTM_LOSS_HISTORY: dV = 0.5 dV_STM + 0.5 dV_LTM, dV_LTM = -1 when the window
  // (this reward included) holds more losses than wins.
  ThresholdAdaptation a(1, Params(0.5));
  const std::string script = "LWWLLLWWWWW";
  const std::vector<double> want = {
      19.2,  // L  [-]          sum -1: -0.3 - 0.5
      20.1,  // W  [-+]         sum  0: +0.9
      21.0,  // W  [-++]        sum +1: +0.9
      20.7,  // L  [-++-]       sum  0: -0.3
      19.9,  // L  [-++--]      sum -1: -0.8
      19.1,  // L  [++---]      sum -1: -0.8 (the first L has left the window)
      19.5,  // W  [+---+]      sum -1: +0.9 - 0.5
      19.9,  // W  [---++]      sum -1: +0.4
      20.8,  // W  [--+++]      sum +1: +0.9 (with every past reward, the sum would be -1)
      21.7,  // W  [-++++]
      22.0,  // W  22.6 clamped
  };
  for (size_t k = 0; k < script.size(); ++k) {
    Reward(&a, script[k] == 'W' ? std::vector<int>{0} : std::vector<int>{});
    EXPECT_NEAR(a.threshold(0), want[k], kTol) << "Rw " << k + 1;
  }
  EXPECT_EQ(a.ltm(0).size(), 5u);
}

TEST(AdaptationTest, OnlyTheLastNRewardsCount) {
  // Five losses, then wins: once five wins are in, the losses have left the window and
  // no longer hyperpolarise.
  ThresholdAdaptation a(1, Params(0.5));
  for (int k = 0; k < 5; ++k) Reward(&a, {});
  for (int k = 0; k < 2; ++k) Reward(&a, {0});
  EXPECT_EQ(a.last_dv_ltm()[0], -1.0);  // window [---++]
  Reward(&a, {0});
  EXPECT_EQ(a.last_dv_ltm()[0], 0.0);  // window [--+++]
  EXPECT_EQ(a.ltm(0), (std::deque<int>{-1, -1, 1, 1, 1}));
  // A window of 3: only the last three count.
  AdaptationParams p = Params(0.5);
  p.ltm_window = 3;
  ThresholdAdaptation b(1, p);
  for (int k = 0; k < 4; ++k) Reward(&b, {});
  Reward(&b, {0});
  Reward(&b, {0});
  EXPECT_EQ(b.last_dv_ltm()[0], 0.0);  // [-++]
  EXPECT_EQ(b.ltm(0).size(), 3u);
}

TEST(AdaptationTest, RampReadingExactSeries) {
  ThresholdAdaptation a(1, Params(0.5, config::Brain::LTM_RAMP));
  const std::string script = "LWWLL";
  const std::vector<double> want = {19.68, 20.58, 21.48, 21.18, 20.86};
  for (size_t k = 0; k < script.size(); ++k) {
    Reward(&a, script[k] == 'W' ? std::vector<int>{0} : std::vector<int>{});
    EXPECT_NEAR(a.threshold(0), want[k], kTol) << "Rw " << k + 1;
  }
}

TEST(AdaptationTest, LossCountReadingExactSeries) {
  // alpha = 0.5, LTM_LOSS_COUNT: dV = 0.5 dV_STM - 0.5 (losses in the window) / 5.
  ThresholdAdaptation a(1, Params(0.5, config::Brain::LTM_LOSS_COUNT));
  const std::string script = "LWWLLLWWWWW";
  const std::vector<double> want = {
      19.6,  // L  [-]      1 loss: -0.3 - 0.1
      20.4,  // W  [-+]     +0.9 - 0.1
      21.2,  // W  [-++]
      20.7,  // L  [-++-]   2 losses: -0.3 - 0.2
      20.1,  // L  [-++--]  3: -0.3 - 0.3
      19.5,  // L  [++---]  3 (the first L has left the window)
      20.1,  // W  [+---+]  3: +0.9 - 0.3
      20.7,  // W  [---++]
      21.4,  // W  [--+++]  2
      22.0,  // W  [-++++]  1: 22.2 clamped
      22.0,  // W  [+++++]  0
  };
  for (size_t k = 0; k < script.size(); ++k) {
    Reward(&a, script[k] == 'W' ? std::vector<int>{0} : std::vector<int>{});
    EXPECT_NEAR(a.threshold(0), want[k], kTol) << "Rw " << k + 1;
  }
  EXPECT_EQ(a.last_dv_ltm()[0], 0.0);
}

// Rewards until the threshold is below I_ina, with the colour won in the cycles marked W of
// the repeating pattern; -1 if it never drops below within `limit` rewards.
int RewardsToDrop(const AdaptationParams& p, const std::string& pattern, int limit = 200) {
  ThresholdAdaptation a(1, p);
  for (int k = 0; k < limit; ++k) {
    Reward(&a, pattern[k % pattern.size()] == 'W' ? std::vector<int>{0} : std::vector<int>{});
    if (!a.attractive(0)) return k + 1;
  }
  return -1;
}

TEST(AdaptationTest, LtmHyperpolarisesByLossHistoryAndSpeedsSpecialisation) {
  // A colour this robot always loses: STM alone takes 11 rewards to drop below 14
  // (20 - 0.6 k < 14), STM + LTM only 8 (20 - 0.8 k < 14).
  EXPECT_EQ(RewardsToDrop(Params(1.0), "L"), 11);
  EXPECT_EQ(RewardsToDrop(Params(0.5), "L"), 8);
  // A contended colour this robot wins one cycle in three: with STM alone, +1.8 - 2 x 0.6 > 0
  // per three cycles keeps it attractive for ever (the shared targets the paper sees with
  // alpha = 1); with the LTM its history of losses hyperpolarises it.
  EXPECT_EQ(RewardsToDrop(Params(1.0), "LLW"), -1);
  EXPECT_EQ(RewardsToDrop(Params(0.5), "LLW"), 14);
  // Its rival, winning two cycles in three, stays attractive under both.
  EXPECT_EQ(RewardsToDrop(Params(1.0), "WWL"), -1);
  EXPECT_EQ(RewardsToDrop(Params(0.5), "WWL"), -1);
  // Without the LTM term, alpha = 0.5 only halves the STM steps: slower, not faster.
  EXPECT_EQ(RewardsToDrop(Params(0.5, config::Brain::LTM_OFF), "L"), 21);
  EXPECT_EQ(RewardsToDrop(Params(0.5, config::Brain::LTM_OFF), "LLW"), -1);
  // The ramp reading is weaker than STM alone for a lost colour (16 > 11): it does not speed
  // specialisation up, one reason it is not the default.
  EXPECT_EQ(RewardsToDrop(Params(0.5, config::Brain::LTM_RAMP), "L"), 16);
  // The loss count speeds specialisation up (9 < 11) and, more slowly than the loss history,
  // takes the contended colour from the robot that wins it one cycle in three (26 rewards),
  // not from its rival.
  const AdaptationParams count = Params(0.5, config::Brain::LTM_LOSS_COUNT);
  EXPECT_EQ(RewardsToDrop(count, "L"), 9);
  EXPECT_EQ(RewardsToDrop(count, "LLW"), 26);
  EXPECT_EQ(RewardsToDrop(count, "WWL"), -1);
  EXPECT_EQ(RewardsToDrop(count, "LW"), -1);  // won one in two: kept
}

TEST(AdaptationTest, SetStateValidatesAndTrimsTheWindow) {
  ThresholdAdaptation a(2, Params(0.5));
  a.SetState({15.5, 21.0}, {{-1, -1, -1, -1, -1, 1, 1}, {}});
  EXPECT_EQ(a.threshold(0), 15.5);
  EXPECT_EQ(a.ltm(0), (std::deque<int>{-1, -1, -1, 1, 1}));
  EXPECT_THROW(a.SetState({15.5}, {{}}), std::invalid_argument);
  EXPECT_THROW(a.SetState({15.5, 23.0}, {{}, {}}), std::invalid_argument);
  EXPECT_THROW(a.SetState({-1.0, 20.0}, {{}, {}}), std::invalid_argument);
  EXPECT_THROW(a.SetState({15.5, 20.0}, {{2}, {}}), std::invalid_argument);
}

// The vision neurons of an S&SM whose bias has been adapted across I_ina, with the colour in
// full view for 3 s: spikes of V_C.
int VisionSpikes(double vth) {
  ForagingParams p;  // uncalibrated weights are fine: only the input layer matters here
  ForagingNetwork net({'B'}, p);
  net.SetThresholds({vth});
  NetworkInputs in;
  in.vision = {{0.0, 1.0, 0.0}};
  in.target = {0.0};
  int spikes = 0;
  for (int i = 0; i < 60; ++i) {
    net.Step(in);
    spikes += net.last_tick_spikes(net.v(0, bioforage::kCentre));
  }
  return spikes;
}

TEST(AdaptationTest, BelowIinaTheVisionNeuronIsSilent) {
  ThresholdAdaptation a(1, Params(1.0));
  for (int k = 0; k < 10; ++k) Reward(&a, {});
  ASSERT_EQ(a.threshold(0), 14.0);
  EXPECT_GT(VisionSpikes(a.threshold(0)), 0);
  Reward(&a, {});  // 13.4
  EXPECT_EQ(VisionSpikes(a.threshold(0)), 0);
  EXPECT_GT(VisionSpikes(20.0), VisionSpikes(14.6));
}

TEST(AdaptationTest, HungerIsOffByDefault) {
  ThresholdAdaptation a(4, Params(1.0));
  for (int i = 0; i < 40; ++i) Reward(&a, {B});  // B 22, the others 0
  for (int t = 0; t < 100000; ++t) EXPECT_FALSE(a.Tick(0.05));
  ExpectThresholds(a, {22, 0, 0, 0}, "no hunger");
}

TEST(AdaptationTest, HungerRaisesLostColoursToIinaAfterTheStarvationTimeUntilTheNextRw) {
  AdaptationParams p = Params(1.0);
  p.hunger_after_s = 10.0;
  p.hunger_rate_per_s = 0.5;
  ThresholdAdaptation a(4, p);
  for (int i = 0; i < 40; ++i) Reward(&a, {B});
  a.SetState({22, 0, 5.2, 14}, {{}, {}, {}, {}});
  for (int t = 0; t < 200; ++t) EXPECT_FALSE(a.Tick(0.05)) << t;  // 10 s: not yet starving
  EXPECT_TRUE(a.Tick(0.05));
  ExpectThresholds(a, {22, 0.025, 5.225, 14}, "first hungry tick");  // 14 = I_ina: untouched
  for (int t = 0; t < 399; ++t) a.Tick(0.05);                        // 20 s more: +10
  ExpectThresholds(a, {22, 10.0, 14.0, 14}, "capped at I_ina");
  a.Retrieved(Y);
  a.OnReward();  // the usual rule takes over, and the clock starts again
  ExpectThresholds(a, {21.4, 11.8, 13.4, 13.4}, "Rw");
  EXPECT_FALSE(a.Tick(0.05));
}

}  // namespace
}  // namespace bioforage::agent
