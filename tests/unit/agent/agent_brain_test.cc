// The Brain's interface: SaveState / LoadState round trip and errors, telemetry, reward
// handling and determinism.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "agent/adaptation.h"
#include "agent/brain.h"
#include "core/colours.h"
#include "core/config.h"
#include "core/proto/agent_state.pb.h"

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
  EXPECT_EQ(brain.SaveState(),
            "# bioforage agent state: bioforage.agent.AgentState "
            "(core/proto/agent_state.proto)\n"
            "robot_id: 0\n"
            "colour {\n  colour: BLUE\n  threshold: 20\n}\n"
            "colour {\n  colour: YELLOW\n  threshold: 20\n}\n"
            "colour {\n  colour: RED\n  threshold: 20\n}\n"
            "colour {\n  colour: VIOLET\n  threshold: 20\n}\n");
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
  Brain brain(cfg, 2);
  Cycle(&brain, 1, {config::BLUE, config::YELLOW});
  Cycle(&brain, 2, {config::BLUE});
  Cycle(&brain, 3, {});
  const std::string text = brain.SaveState();
  AgentState state;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &state)) << text;
  EXPECT_EQ(state.robot_id(), 2);
  EXPECT_EQ(state.cycle(), 3);
  ASSERT_EQ(state.colour_size(), 4);
  // B: +0.9, +0.9, then -0.3 (window ++- has more wins); Y: +0.9, then -0.3 - 0.5 twice.
  EXPECT_EQ(state.colour(0).colour(), config::BLUE);
  EXPECT_EQ(state.colour(0).threshold(), 21.5);
  EXPECT_EQ(std::vector<int>(state.colour(0).ltm().begin(), state.colour(0).ltm().end()),
            (std::vector<int>{1, 1, -1}));
  EXPECT_EQ(state.colour(1).colour(), config::YELLOW);
  EXPECT_EQ(state.colour(1).threshold(), 19.8);
  EXPECT_EQ(std::vector<int>(state.colour(1).ltm().begin(), state.colour(1).ltm().end()),
            (std::vector<int>{1, -1, -1}));

  Brain restored(cfg, 2);
  restored.LoadState(text, "agent-2.state");
  EXPECT_EQ(restored.thresholds(), brain.thresholds());
  EXPECT_EQ(restored.SaveState(), text);
  // And it goes on learning the same way: the LTM window came back too.
  Cycle(&brain, 4, {config::RED});
  Cycle(&restored, 4, {config::RED});
  EXPECT_EQ(restored.SaveState(), brain.SaveState());
  EXPECT_EQ(restored.adaptation().ltm(0).size(), 4u);
}

TEST(BrainTest, LoadStateAcceptsAnyColourOrder) {
  Brain brain(DefaultExperiment(), 0);
  brain.LoadState(
      "colour { colour: VIOLET threshold: 13.5 ltm: [-1, -1] }\n"
      "colour { colour: RED threshold: 17 }\n"
      "colour { colour: YELLOW threshold: 22 ltm: 1 }\n"
      "colour { colour: BLUE threshold: 0 ltm: [-1, -1, -1, -1, -1] }\n");
  EXPECT_EQ(brain.thresholds(), (std::vector<float>{0, 22, 17, 13.5}));
  EXPECT_EQ(brain.adaptation().ltm(3).size(), 2u);
  EXPECT_EQ(brain.adaptation().ltm(0).size(), 5u);
}

TEST(BrainTest, LoadStateRejectsBadStatesWithFileAndLine) {
  Brain brain(DefaultExperiment(), 1);
  const std::string good = brain.SaveState();
  // The error as "file:line: message" (ConfigError, which processes turn into exit code 2).
  auto error = [&](const std::string& text) -> std::string {
    try {
      brain.LoadState(text, "agent-1.state");
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "agent-1.state");
      return e.what();
    }
    return "(no error)";
  };
  auto has = [](const std::string& what, const std::string& part) {
    return what.find(part) != std::string::npos;
  };
  // Syntax and schema errors from the parser, at their line.
  EXPECT_PRED2(has, error("robot_id: 1\nbogus: 3\n"), "agent-1.state:2: ");
  EXPECT_PRED2(has, error("robot_id: 1\nbogus: 3\n"), "bogus");
  EXPECT_PRED2(has, error(Replace(good, "threshold: 20", "threshold: twenty")),
               "agent-1.state:5: ");
  EXPECT_PRED2(has, error(Replace(good, "colour: BLUE", "colour: PURPLE")), "PURPLE");
  // Values checked against this robot and config, at the line of their entry.
  EXPECT_PRED2(has, error(Replace(good, "robot_id: 1", "robot_id: 3")),
               "agent-1.state:2: the state of robot 3 given to robot 1");
  EXPECT_PRED2(has, error(Replace(good, "threshold: 20", "threshold: 25")),
               "agent-1.state:3: colour BLUE: threshold must be a number in [0");
  EXPECT_PRED2(has, error(Replace(good, "threshold: 20", "threshold: nan")), "threshold must be");
  EXPECT_PRED2(has, error(Replace(good, "threshold: 20\n", "threshold: 20\n  ltm: 2\n")),
               "agent-1.state:3: colour BLUE: ltm entries must be -1, 0 or 1");
  EXPECT_PRED2(has, error(Replace(good, "colour: BLUE", "colour: GREEN")),
               "agent-1.state:3: colour GREEN is not a target of this config");
  EXPECT_PRED2(has, error(Replace(good, "colour: YELLOW", "colour: BLUE")),
               "agent-1.state:7: colour BLUE given twice");
  EXPECT_PRED2(has, error(Replace(good, "colour: BLUE", "")),
               "agent-1.state:3: a colour entry without its colour");
  EXPECT_PRED2(has, error("robot_id: 1\n"), "agent-1.state: no entry for colour BLUE");
  EXPECT_PRED2(has, error(Replace(good, "robot_id: 1", "cycle: -4")), "cycle must be >= 0");
  // The old line format is refused, saying so.
  EXPECT_PRED2(has, error("bioforage-agent-state 1\nB 20 .\nY 20 .\nR 20 .\nV 20 .\n"),
               "agent-1.state:1: an agent state in the old line format");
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
