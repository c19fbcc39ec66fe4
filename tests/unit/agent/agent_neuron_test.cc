// The paper's neuron (eqs. 1 and 2, class I: a = 0.02, b = -0.1, c = -55, d = 6): rheobase,
// firing rate against input, reset and the half-step integration, checked against values
// derived here from the equations, not taken from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agent/izhikevich.h"
#include "agent/network.h"

namespace bioforage::agent {
namespace {

// Fixed points of eq. (1) with constant I: du/dt = 0 gives u = b v, and dv/dt = 0 then reads
// 0.04 v^2 + (5 - b) v + 140 + I = 0. They exist while the discriminant
// (5 - b)^2 - 4 * 0.04 * (140 + I) >= 0; with b = -0.1: 26.01 - 0.16 (140 + I) >= 0, i.e.
// I <= 26.01 / 0.16 - 140 = 162.5625 - 140 = 22.5625. Above it (saddle-node on the invariant
// circle) the neuron fires repetitively; below it, started at rest, it stays at rest.
constexpr double kRheobase = 22.5625;
// At I = 0: 0.04 v^2 + 5.1 v + 140 = 0, v = (-5.1 -+ sqrt(26.01 - 22.4)) / 0.08
// = (-5.1 -+ 1.9) / 0.08: the stable node at -87.5 mV (u = b v = 8.75), the saddle at -40 mV.
constexpr double kRest = -87.5;

int Spikes(double current, double ms, double skip_ms = 0.0) {
  IzhikevichNeuron n;
  int count = 0;
  for (int t = 0; t < static_cast<int>(ms); ++t) {
    if (n.Step(current, 1.0) && t >= skip_ms) ++count;
  }
  return count;
}

TEST(NeuronTest, ParametersAreThePapersClassI) {
  const IzhikevichParams p;
  EXPECT_EQ(p.a, 0.02);
  EXPECT_EQ(p.b, -0.1);
  EXPECT_EQ(p.c, -55.0);
  EXPECT_EQ(p.d, 6.0);
  EXPECT_EQ(p.v_peak, 30.0);  // the printed 0.03 read as 30 mV
}

TEST(NeuronTest, AnalyticRheobaseAndRestMatchTheDerivation) {
  EXPECT_NEAR(SaddleNodeCurrent({}), kRheobase, 1e-12);
  EXPECT_NEAR(RestingPotential({}), kRest, 1e-12);
  IzhikevichNeuron n;
  EXPECT_NEAR(n.v(), kRest, 1e-12);
  EXPECT_NEAR(n.u(), -0.1 * kRest, 1e-12);
  // Rest is a fixed point of the discrete update too.
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(n.Step(0.0, 1.0));
  EXPECT_NEAR(n.v(), kRest, 1e-9);
}

TEST(NeuronTest, SilentBelowTheRheobaseFiresAbove) {
  for (double below : {0.0, 10.0, 20.0, 22.0, kRheobase - 0.05}) {
    EXPECT_EQ(Spikes(below, 20000), 0) << "I = " << below;
  }
  for (double above : {kRheobase + 0.05, kRheobase + 0.5, 25.0}) {
    EXPECT_GT(Spikes(above, 20000), 0) << "I = " << above;
  }
}

TEST(NeuronTest, SimulatedRheobaseIsTheSaddleNodeCurrent) {
  // The smallest constant current that makes a neuron started at rest fire within 20 s, found
  // by bisection on the simulation (not on the formula): it sits at the derived saddle-node
  // current, within what 20 s of class I slow-down near the bifurcation can resolve.
  double silent = 0.0, fires = 40.0;
  ASSERT_EQ(Spikes(silent, 20000), 0);
  ASSERT_GT(Spikes(fires, 20000), 0);
  while (fires - silent > 1e-4) {
    const double mid = 0.5 * (silent + fires);
    (Spikes(mid, 20000) > 0 ? fires : silent) = mid;
  }
  EXPECT_NEAR(fires, kRheobase, 0.01);
  EXPECT_LE(silent, kRheobase);
}

TEST(NeuronTest, MaximalVisionBiasAloneStaysSilentAndAStimulusMakesItFire) {
  // The paper's maximal bias g_a V_th = 22 (brain.vth_max) alone is just below the rheobase:
  // a vision neuron never fires without its stimulus; 22.6, just above, fires.
  SpikingNetwork net;
  const int at_max_bias = net.AddNeuron("V_max", 22.0);
  const int above = net.AddNeuron("V_above", 22.6);
  net.Run(20000, 1.0);
  EXPECT_EQ(net.count(at_max_bias), 0u);
  EXPECT_GT(net.count(above), 0u);
}

TEST(NeuronTest, RateGrowsWithInput) {
  // Class I: the rate rises from zero at the rheobase. Steady rate over 5 s after 1 s.
  std::vector<int> counts;
  for (double i : {kRheobase + 0.2, 24.0, 26.0, 30.0, 40.0, 60.0, 100.0}) {
    counts.push_back(Spikes(i, 6000, 1000));
  }
  for (size_t k = 1; k < counts.size(); ++k) {
    EXPECT_GT(counts[k], counts[k - 1]) << "step " << k;
  }
  // Near the saddle-node the rate is low (a few Hz): the class I signature.
  EXPECT_LT(counts[0], 5 * 10);
  EXPECT_GT(counts[0], 0);
  // Well above it, a hundred Hz or more.
  EXPECT_GT(counts.back(), 5 * 100);
}

TEST(NeuronTest, HalfStepIntegration) {
  // One step of dt = 1 ms: v <- v + 0.5 F(v, u), twice, then u <- u + a (b v - u), with
  // F(v, u) = 0.04 v^2 + 5 v + 140 - u + I.
  const double v0 = -70.0, u0 = 5.0, input = 10.0;
  auto f = [&](double v) { return 0.04 * v * v + 5.0 * v + 140.0 - u0 + input; };
  const double v1 = v0 + 0.5 * f(v0);
  const double v2 = v1 + 0.5 * f(v1);
  const double u1 = u0 + 0.02 * (-0.1 * v2 - u0);
  IzhikevichNeuron n;
  n.set_state(v0, u0);
  EXPECT_FALSE(n.Step(input, 1.0));
  EXPECT_DOUBLE_EQ(n.v(), v2);
  EXPECT_DOUBLE_EQ(n.u(), u1);
  // Not a single full Euler step.
  EXPECT_GT(std::abs(n.v() - (v0 + f(v0))), 0.1);

  // dt = 0.5 ms: two quarter steps.
  const double w1 = v0 + 0.25 * f(v0);
  const double w2 = w1 + 0.25 * f(w1);
  n.set_state(v0, u0);
  n.Step(input, 0.5);
  EXPECT_DOUBLE_EQ(n.v(), w2);
  EXPECT_DOUBLE_EQ(n.u(), u0 + 0.5 * 0.02 * (-0.1 * w2 - u0));
}

TEST(NeuronTest, SpikeResetsVToCAndAddsDToU) {
  const double v0 = 25.0, u0 = 2.0;
  auto f = [&](double v) { return 0.04 * v * v + 5.0 * v + 140.0 - u0; };
  const double v1 = v0 + 0.5 * f(v0);
  const double v2 = v1 + 0.5 * f(v1);
  ASSERT_GE(v2, 30.0);
  const double u_after = u0 + 0.02 * (-0.1 * v2 - u0) + 6.0;
  IzhikevichNeuron n;
  n.set_state(v0, u0);
  EXPECT_TRUE(n.Step(0.0, 1.0));
  EXPECT_EQ(n.v(), -55.0);
  EXPECT_DOUBLE_EQ(n.u(), u_after);
  // Just below the peak after the step: no spike, no reset.
  n.set_state(-60.0, 0.0);
  EXPECT_FALSE(n.Step(0.0, 1.0));
  EXPECT_LT(n.v(), 30.0);
  EXPECT_NE(n.v(), -55.0);
}

TEST(NeuronTest, CountSpikesHelperAgreesWithStepping) {
  EXPECT_EQ(CountSpikes({}, 40.0, 1.0, 3000.0, 1000.0), Spikes(40.0, 3000, 1000));
  EXPECT_EQ(CountSpikes({}, 20.0, 1.0, 3000.0), 0);
}

TEST(NeuronTest, StopsFiringWhenAStrongDriveEnds) {
  // A strong drive makes the neuron fire at nearly every step and u grow large (about 280 in
  // the leave move's forward neuron F, input 400). Without the guard v >= v_min, the half steps
  // then threw v from the reset c = -55 to about -225 and on past v_peak in one step, so the
  // neuron "fired" at every step forever at the floor input -40 (a robot pushed into a wall for
  // good, with the leave move).
  IzhikevichNeuron n;
  n.set_state(-55.0, 286.7);
  int late = 0;
  for (int i = 0; i < 1000; ++i) {
    if (n.Step(-40.0, 1.0) && i >= 500) ++late;
  }
  EXPECT_EQ(late, 0);
  EXPECT_NEAR(n.v(), -103.3, 0.1);  // at rest at the floor input
  // The guard holds v at v_min, and never acts on a neuron at rest at the floor.
  n.set_state(-55.0, 286.7);
  n.Step(-40.0, 1.0);
  EXPECT_EQ(n.v(), IzhikevichParams{}.v_min);
  IzhikevichNeuron rest;
  rest.set_state(-103.3, 10.3);
  rest.Step(-40.0, 1.0);
  EXPECT_GT(rest.v(), -104.0);
  // From a strong drive to the floor: F's history.
  IzhikevichNeuron f;
  for (int i = 0; i < 300; ++i) f.Step(400.0, 1.0);
  int after = 0;
  for (int i = 0; i < 1000; ++i) {
    if (f.Step(-40.0, 1.0) && i >= 200) ++after;
  }
  EXPECT_EQ(after, 0);
}

}  // namespace
}  // namespace bioforage::agent
