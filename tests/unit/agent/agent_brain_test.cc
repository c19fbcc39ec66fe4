// The Brain's interface: SaveState / LoadState round trip and errors, telemetry, reward
// handling and determinism.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "agent/adaptation.h"
#include "agent/brain.h"
#include "core/colours.h"
#include "core/config.h"

namespace bioforage::agent {
namespace {

// A frame with the robot's centre on a target of this colour (0: none), nothing in view.
SensorData OnTarget(int colour) {
  SensorData f;
  f.width = 64;
  f.height = 32;
  f.rgb.assign(64 * 32 * 3, 96);
  f.range_m = {0.6f, 0.6f, 0.6f};
  f.ground_colour = colour;
  return f;
}

// Cycles in which the robot retrieves the given colours (config order B, Y, R, V).
void Cycle(Brain* brain, int cycle, const std::vector<int>& colours) {
  for (int c : colours) brain->Step(OnTarget(c));
  brain->Step(OnTarget(0));
  brain->OnReward(cycle);
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(BrainTest, StartsNaive) {
  Brain brain(DefaultExperiment(), 0);
  EXPECT_EQ(brain.thresholds(), (std::vector<float>{20, 20, 20, 20}));
  EXPECT_EQ(brain.SaveState(), "bioforage-agent-state 1\nB 20 .\nY 20 .\nR 20 .\nV 20 .\n");
}

TEST(BrainTest, TelemetryReportsTheCycleInProgress) {
  Brain brain(DefaultExperiment(), 0);
  Telemetry t = brain.telemetry();
  EXPECT_EQ(t.colours,
            (std::vector<int>{config::BLUE, config::YELLOW, config::RED, config::VIOLET}));
  ASSERT_EQ(t.spikes.size(), 6u);  // 4 colours' vision neurons, O_L, O_R
  EXPECT_TRUE(t.retrieved.empty());
  brain.Step(OnTarget(config::RED));
  for (int i = 0; i < 40; ++i) brain.Step(OnTarget(0));
  // Just before the reward: the cycle's STM and spikes, the old thresholds.
  t = brain.telemetry();
  EXPECT_EQ(t.retrieved, (std::vector<int>{config::RED}));
  EXPECT_EQ(t.thresholds, (std::vector<float>{20, 20, 20, 20}));
  EXPECT_EQ(t.spikes[0] + t.spikes[1] + t.spikes[2] + t.spikes[3], 0u);  // nothing was seen
  EXPECT_GT(t.spikes[4], 41u * 5);  // output neurons fire at their ~200 Hz baseline
  EXPECT_GT(t.spikes[5], 41u * 5);
  // Just after: the new thresholds, and a new cycle with an empty STM and no spikes yet.
  brain.OnReward(1);
  t = brain.telemetry();
  EXPECT_FLOAT_EQ(t.thresholds[2], 21.8f);
  EXPECT_FLOAT_EQ(t.thresholds[0], 19.4f);
  EXPECT_TRUE(t.retrieved.empty());
  EXPECT_EQ(t.spikes, (std::vector<uint32_t>(6, 0u)));
}

TEST(BrainTest, VisionSpikesAreCounted) {
  Brain brain(DefaultExperiment(), 0);
  SensorData f = OnTarget(0);
  const auto& violet = Info(config::VIOLET).rgb;
  for (int y = 14; y < 18; ++y) {
    for (int x = 28; x < 36; ++x) {
      for (int k = 0; k < 3; ++k) f.rgb[3 * (y * 64 + x) + k] = violet[k];
    }
  }
  for (int i = 0; i < 20; ++i) brain.Step(f);
  const Telemetry t = brain.telemetry();
  EXPECT_GT(t.spikes[3], 0u);
  EXPECT_EQ(t.spikes[0], 0u);
}

TEST(BrainTest, RepeatedRewardNumberIsIgnored) {
  Brain brain(DefaultExperiment(), 0);
  Cycle(&brain, 1, {config::BLUE});
  brain.OnReward(1);  // the same Rw delivered twice
  EXPECT_FLOAT_EQ(brain.thresholds()[0], 21.8f);
  brain.OnReward(2);
  EXPECT_FLOAT_EQ(brain.thresholds()[0], 21.2f);
}

TEST(BrainTest, StateRoundTrip) {
  config::Experiment cfg = DefaultExperiment();
  cfg.mutable_brain()->set_alpha(0.5);
  Brain brain(cfg, 0);
  Cycle(&brain, 1, {config::BLUE, config::YELLOW});
  Cycle(&brain, 2, {config::BLUE});
  Cycle(&brain, 3, {});
  const std::string text = brain.SaveState();
  // B: +0.9, +0.9, then -0.3 (window ++- has more wins); Y: +0.9, then -0.3 - 0.5 twice.
  EXPECT_NE(text.find("B 21.5 ++-\nY 19.8 +--\n"), std::string::npos) << text;

  Brain restored(cfg, 1);
  restored.LoadState(text);
  EXPECT_EQ(restored.thresholds(), brain.thresholds());
  EXPECT_EQ(restored.SaveState(), text);
  // And it goes on learning the same way: the LTM window came back too.
  Cycle(&brain, 4, {config::RED});
  Cycle(&restored, 4, {config::RED});
  EXPECT_EQ(restored.SaveState(), brain.SaveState());
  EXPECT_EQ(restored.adaptation().ltm(0).size(), 4u);
}

TEST(BrainTest, LoadStateAcceptsAnyLineOrderAndLowerCase) {
  Brain brain(DefaultExperiment(), 0);
  brain.LoadState("bioforage-agent-state 1\nv 13.5 --\nR 17 .\n\nY 22 +\nB 0 -----\n");
  EXPECT_EQ(brain.thresholds(), (std::vector<float>{0, 22, 17, 13.5}));
  EXPECT_EQ(brain.adaptation().ltm(3).size(), 2u);
}

TEST(BrainTest, LoadStateRejectsMalformedText) {
  Brain brain(DefaultExperiment(), 0);
  const std::string good = brain.SaveState();
  auto message = [&](const std::string& text) -> std::string {
    try {
      brain.LoadState(text);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(message("").find("first line"), std::string::npos);
  EXPECT_NE(message(Replace(good, "state 1", "state 2")).find("first line"), std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .", "B twenty .")).find("not a number"), std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .", "B 20")).find("expected"), std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .", "B 20 . x")).find("expected"), std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .", "B 20 +x-")).find("LTM window"), std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .", "B 25 .")).find("outside"), std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .", "B nan .")).find("not a number"), std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .", "Q 20 .")).find("not a colour letter"),
            std::string::npos);
  // Colour sets that do not match the config.
  EXPECT_NE(message(Replace(good, "B 20 .", "G 20 .")).find("not a target of this config"),
            std::string::npos);
  EXPECT_NE(message(Replace(good, "B 20 .\n", "")).find("no line for colour(s) B"),
            std::string::npos);
  EXPECT_NE(message(Replace(good, "Y 20 .", "B 20 .")).find("given twice"), std::string::npos);
  // A failed load leaves the state as it was.
  EXPECT_EQ(brain.SaveState(), good);
}

TEST(BrainTest, NoiseIsSeededByRobot) {
  config::Experiment cfg = DefaultExperiment();
  cfg.mutable_brain()->set_input_noise(4.0);
  Brain a(cfg, 0), b(cfg, 0), c(cfg, 1);
  bool differs = false;
  SensorData f = OnTarget(0);
  f.range_m = {0.2f, 0.6f, 0.6f};
  for (int i = 0; i < 100; ++i) {
    const WheelSpeeds wa = a.Step(f), wb = b.Step(f), wc = c.Step(f);
    ASSERT_EQ(wa.left, wb.left);
    ASSERT_EQ(wa.right, wb.right);
    differs = differs || wa.left != wc.left || wa.right != wc.right;
  }
  EXPECT_TRUE(differs);
}

TEST(BrainTest, BadFrameIsAnError) {
  Brain brain(DefaultExperiment(), 0);
  SensorData f = OnTarget(0);
  f.width = 63;
  EXPECT_THROW(brain.Step(f), std::invalid_argument);
}

}  // namespace
}  // namespace bioforage::agent
