// The response-threshold controller (agent/response_threshold.h, docs/model.md "The
// response-threshold controller"): the engagement probability, the stimulus from the robot's own
// frames and the Rw, threshold reinforcement and its clamps, the motor biases, the telemetry
// scale, determinism and the saved state; and the controller factory.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "agent/agent_step.h"
#include "agent/brain.h"
#include "agent/calibration.h"
#include "agent/controller.h"
#include "agent/response_threshold.h"
#include "core/colours.h"
#include "core/config.h"

namespace bioforage::agent {
namespace {

// A frame showing `colour` (0: none) in the centre of the image; `under`: the colour under the
// robot (its own retrieval), 0 none.
SensorData Frame(int colour, int under = 0) {
  SensorData f;
  f.width = 64;
  f.height = 32;
  f.rgb.assign(64 * 32 * 3, 96);
  f.range_m = {0.6f, 0.6f, 0.6f};
  f.ground_colour = under;
  if (colour != 0) {
    const auto rgb = Info(colour).rgb;
    for (int y = 14; y < 18; ++y) {
      for (int x = 28; x < 36; ++x) {
        for (int k = 0; k < 3; ++k) f.rgb[3 * (y * 64 + x) + k] = rgb[k];
      }
    }
  }
  return f;
}

config::Experiment RtConfig(bool reinforced = true) {
  config::Experiment cfg = DefaultExperiment();
  config::Controller* c = cfg.mutable_controller();
  c->set_kind(config::Controller::CONTROLLER_RESPONSE_THRESHOLD);
  c->mutable_response_threshold()->set_reinforced(reinforced);
  return cfg;
}

class ResponseThresholdTest : public testing::Test {
 protected:
  ResponseThresholdTest()
      : cfg_(RtConfig()),
        params_(CalibratedParamsOf(cfg_)),
        rt_(cfg_, 0, params_, cfg_.controller().response_threshold()) {}
  config::Experiment cfg_;
  ForagingParams params_;
  ResponseThresholdController rt_;
};

TEST(ResponseThresholdModelTest, EngageProbabilityIsTheClassicSigmoid) {
  EXPECT_DOUBLE_EQ(ResponseThresholdController::EngageProbability(5, 5), 0.5);
  EXPECT_DOUBLE_EQ(ResponseThresholdController::EngageProbability(0, 5), 0.0);
  EXPECT_DOUBLE_EQ(ResponseThresholdController::EngageProbability(10, 5), 100.0 / 125.0);
  EXPECT_DOUBLE_EQ(ResponseThresholdController::EngageProbability(0, 0), 0.0);
}

TEST_F(ResponseThresholdTest, StartsAtTheInitialThresholdReadAsVthInitial) {
  for (int c = 0; c < 4; ++c) {
    EXPECT_DOUBLE_EQ(rt_.theta(c), 5.0);
    EXPECT_DOUBLE_EQ(rt_.stimulus(c), 0.0);
  }
  EXPECT_EQ(rt_.engaged(), -1);
  EXPECT_EQ(rt_.thresholds(), (std::vector<float>{20, 20, 20, 20}));
  EXPECT_DOUBLE_EQ(rt_.TelemetryThreshold(1.0), 22.0);
  EXPECT_DOUBLE_EQ(rt_.TelemetryThreshold(45.0), 0.0);
  EXPECT_DOUBLE_EQ(rt_.TelemetryThreshold(17.0), 14.0);  // the I_ina line
}

TEST_F(ResponseThresholdTest, StimulusGrowsUntilTheTaskIsKnownDone) {
  for (int i = 0; i < 20; ++i) rt_.Step(Frame(0));  // 1 s, nothing seen
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(rt_.stimulus(c), 1.0, 1e-9);
  rt_.Step(Frame(config::BLUE));    // blue is active
  rt_.Step(Frame(config::YELLOW));  // now yellow: blue was done by someone
  EXPECT_DOUBLE_EQ(rt_.stimulus(0), 0.0);
  EXPECT_GT(rt_.stimulus(1), 1.0);
  rt_.Step(Frame(0, config::YELLOW));  // its own retrieval of yellow
  EXPECT_DOUBLE_EQ(rt_.stimulus(1), 0.0);
  EXPECT_GT(rt_.stimulus(2), 1.0);  // red and violet still undone
  const Telemetry t = rt_.telemetry();
  EXPECT_EQ(t.retrieved, (std::vector<int>{config::YELLOW}));
  rt_.OnReward(1);  // everything undone again
  for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(rt_.stimulus(c), 0.0);
  EXPECT_TRUE(rt_.telemetry().retrieved.empty());
}

TEST_F(ResponseThresholdTest, EngagesWithAGrowingStimulusAndLearnsWhilePerforming) {
  for (int i = 0; i < 400; ++i) rt_.Step(Frame(0));  // 20 s undone: P = 400 / 425 per draw
  int ticks = 0;
  while (rt_.engaged() < 0 && ticks < 200) {
    rt_.Step(Frame(config::RED));
    ++ticks;
  }
  ASSERT_EQ(rt_.engaged(), 2);
  // Thresholds were rising by phi while nothing was performed (clamped at theta_max later).
  EXPECT_GT(rt_.theta(0), 5.0);
  const double before = rt_.theta(2);
  for (int i = 0; i < 40; ++i) rt_.Step(Frame(config::RED));  // 2 s performing red
  EXPECT_NEAR(rt_.theta(2), before - 2.0, 1e-9);
  EXPECT_GT(rt_.theta(0), before);  // the others forget
  // The motor: red's vision bias is attractive, every other colour's ignored.
  rt_.Step(Frame(0, config::RED));  // retrieved: done, disengaged
  EXPECT_EQ(rt_.engaged(), -1);
}

TEST_F(ResponseThresholdTest, ThresholdsStayWithinTheirClamps) {
  for (int i = 0; i < 20 * 600; ++i) rt_.Step(Frame(0));  // 10 min, nothing performed
  for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(rt_.theta(c), 45.0);
  EXPECT_EQ(rt_.thresholds(), (std::vector<float>{0, 0, 0, 0}));
}

TEST(ResponseThresholdFixedTest, TheFixedModelNeverLearns) {
  const config::Experiment cfg = RtConfig(/*reinforced=*/false);
  ResponseThresholdController rt(cfg, 1, CalibratedParamsOf(cfg),
                                 cfg.controller().response_threshold());
  for (int i = 0; i < 2000; ++i) rt.Step(Frame(i % 3 ? config::BLUE : 0));
  for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(rt.theta(c), 5.0);
}

TEST(ResponseThresholdDeterminismTest, SameSeedSameWheelsAndDecisions) {
  const config::Experiment cfg = RtConfig();
  const ForagingParams p = CalibratedParamsOf(cfg);
  ResponseThresholdController a(cfg, 2, p, cfg.controller().response_threshold());
  ResponseThresholdController b(cfg, 2, p, cfg.controller().response_threshold());
  for (int i = 0; i < 600; ++i) {
    const SensorData f = Frame(i / 100 % 2 ? config::VIOLET : 0);
    const WheelSpeeds wa = a.Step(f), wb = b.Step(f);
    ASSERT_EQ(wa.left, wb.left);
    ASSERT_EQ(wa.right, wb.right);
    ASSERT_EQ(a.engaged(), b.engaged());
  }
  EXPECT_EQ(a.SaveState(), b.SaveState());
}

TEST_F(ResponseThresholdTest, StateRoundTripAndErrors) {
  for (int i = 0; i < 200; ++i) rt_.Step(Frame(0));
  rt_.OnReward(1);
  const std::string text = rt_.SaveState();
  ResponseThresholdController other(cfg_, 0, params_, cfg_.controller().response_threshold());
  other.LoadState(text, "agent-0.state");
  for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(other.theta(c), rt_.theta(c));
  EXPECT_EQ(other.SaveState(), text);
  // A spiking brain's state is not this controller's.
  Brain brain(DefaultExperiment(), 0);
  EXPECT_THROW(other.LoadState(brain.SaveState(), "agent-0.state"), ConfigError);
  ResponseThresholdController robot1(cfg_, 1, params_, cfg_.controller().response_threshold());
  EXPECT_THROW(robot1.LoadState(text, "agent-0.state"), ConfigError);
}

TEST(ControllerFactoryTest, EachRobotGetsItsConfiguredController) {
  config::Experiment cfg = DefaultExperiment();
  config::RobotController* rc = cfg.add_robot_controller();
  rc->add_id(2);
  rc->mutable_controller()->set_kind(config::Controller::CONTROLLER_RESPONSE_THRESHOLD);
  const ForagingParams p = CalibratedParamsOf(cfg);
  EXPECT_NE(dynamic_cast<Brain*>(MakeBuiltInController(cfg, 0, p).get()), nullptr);
  EXPECT_NE(dynamic_cast<ResponseThresholdController*>(MakeBuiltInController(cfg, 2, p).get()),
            nullptr);
  config::RobotController* prog = cfg.add_robot_controller();
  prog->add_id(3);
  prog->mutable_controller()->set_kind(config::Controller::CONTROLLER_PROGRAM);
  prog->mutable_controller()->set_program("random_forager");
  EXPECT_THROW(MakeBuiltInController(cfg, 3, p), ConfigError);
  // AgentStep drives whichever it is given.
  AgentStep step(cfg, 2, p);
  EXPECT_EQ(step.controller().thresholds(), (std::vector<float>{20, 20, 20, 20}));
}

}  // namespace
}  // namespace bioforage::agent
