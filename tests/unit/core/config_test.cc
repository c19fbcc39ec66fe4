// Config loading and validation: every bad input names the file, the line and what is wrong.
#include "core/config.h"

#include <gtest/gtest.h>

#include <string>

#include "core/colours.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

// A small valid config (3 lines) with `extra` appended.
constexpr char kBase[] =
    "target { colour: BLUE position { x: -1 y: 0 } }\n"
    "target { colour: RED position { x: 1 y: 0 } }\n"
    "sequence: \"B-R\"\n";
std::string BasePlus(const std::string& extra) { return kBase + extra; }

void ExpectError(const std::string& text, int line, const std::string& fragment) {
  try {
    ParseExperiment(text, "my.textproto");
    FAIL() << "accepted a bad config; wanted an error with '" << fragment << "'";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "my.textproto");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("my.textproto:" + std::to_string(line) + ": ", 0), 0u)
        << e.what();
  }
}

TEST(ConfigTest, EmbeddedDefaultIsThePapersSetUp) {
  const config::Experiment e = DefaultExperiment();
  EXPECT_EQ(e.robots(), 4);
  EXPECT_EQ(e.sequence(), "B-Y-R-V");
  EXPECT_EQ(e.target_size(), 4);
  EXPECT_EQ(e.arena().shape(), config::Arena::RECTANGLE);
  EXPECT_DOUBLE_EQ(e.arena().width_m(), 3.0);
  EXPECT_DOUBLE_EQ(e.arena().height_m(), 2.0);
  EXPECT_DOUBLE_EQ(e.brain().alpha(), 1.0);
  EXPECT_DOUBLE_EQ(e.brain().dv_depolarise(), 1.8);
  EXPECT_DOUBLE_EQ(e.brain().dv_hyperpolarise(), -0.6);
  EXPECT_DOUBLE_EQ(e.brain().vth_initial(), 20.0);
  EXPECT_DOUBLE_EQ(e.brain().i_ina(), 14.0);
  EXPECT_EQ(e.brain().ltm_window(), 5);
}

TEST(ConfigTest, DefaultsAreFilledInExplicitly) {
  const config::Experiment e = ParseExperiment(DefaultExperimentText(), "x");
  EXPECT_TRUE(e.physics().has_control_period_s());
  EXPECT_TRUE(e.robot().has_length_m());
  const std::string text = ExperimentToText(e);
  EXPECT_NE(text.find("control_period_s: 0.05"), std::string::npos);
  // Printing and parsing again gives the same config.
  EXPECT_EQ(ParseExperiment(text, "y").SerializeAsString(), e.SerializeAsString());
}

TEST(ConfigTest, UnknownFieldNamesItsLine) {
  ExpectError(BasePlus("robots: 3\nwheels: 3\n"), 5, "wheels");
}

TEST(ConfigTest, SyntaxErrorNamesItsLine) {
  ExpectError("robots: 3\narena {\n  width_m: \n}\n", 4, "");
}

TEST(ConfigTest, NegativeRobotCount) {
  ExpectError(BasePlus("\nrobots: -2\n"), 5, "robots must be at least 1, got -2");
}

TEST(ConfigTest, TargetOutsideTheArena) {
  const std::string text =
      "arena { width_m: 3 height_m: 2 }\n"
      "target { colour: BLUE position { x: 0 y: 0 } }\n"
      "target {\n"
      "  colour: RED\n"
      "  position { x: 1.45 y: 0 }\n"
      "}\n"
      "sequence: \"B-R\"\n";
  ExpectError(text, 5, "red target at (1.45, 0) with radius 0.15 m lies outside the arena");
}

TEST(ConfigTest, SequenceColourWithoutTarget) {
  const std::string text =
      "target { colour: BLUE position { x: 0 y: 0 } }\n"
      "target { colour: RED position { x: 1 y: 0 } }\n"
      "\n"
      "sequence: \"B-Y-R\"\n";
  ExpectError(text, 4, "no target has that colour");
}

TEST(ConfigTest, SequenceWithABadLetter) {
  ExpectError("target { colour: BLUE position { x: 0 y: 0 } }\nsequence: \"B-Q\"\n", 2, "'Q'");
}

TEST(ConfigTest, DuplicateRobotIds) {
  const std::string text =
      "robots: 3\n"
      "target { colour: BLUE position { x: 0 y: 0 } }\n"
      "sequence: \"B\"\n"
      "start { id: 1 position { x: -1 y: 0.5 } }\n"
      "start { id: 1 position { x: 1 y: 0.5 } }\n";
  ExpectError(text, 5, "duplicate robot id 1");
}

TEST(ConfigTest, OverlappingTargets) {
  const std::string text =
      "target { colour: BLUE position { x: 0 y: 0 } }\n"
      "target { colour: RED position { x: 0.2 y: 0 } }\n"
      "sequence: \"B-R\"\n";
  ExpectError(text, 2, "overlaps");
}

TEST(ConfigTest, ZeroSizedArena) {
  ExpectError("arena {\n  width_m: 0\n}\ntarget { colour: BLUE position { x: 0 y: 0 } }\n", 2,
              "arena.width_m must be in (0, 20] m, got 0");
}

TEST(ConfigTest, RobotsThatCannotFit) {
  ExpectError(BasePlus("robots: 90\n"), 4, "90 robots of 0.3 m x 0.2 m cannot fit");
}

TEST(ConfigTest, AlphaOutOfRange) {
  ExpectError(BasePlus("brain {\n  alpha: 1.5\n}\n"), 5, "alpha must be in [0, 1], got 1.5");
}

TEST(ConfigTest, NegativeUntilStable) {
  ExpectError(BasePlus("until_stable_cycles: -1\n"), 4,
              "until_stable_cycles must be in [0, 10000000] Rw (0: off), got -1");
}

TEST(ConfigTest, HungerAndStallTime) {
  ExpectError(BasePlus("brain {\n  hunger_after_s: -1\n}\n"), 5,
              "brain.hunger_after_s must be in [0, 1000000] s (0: off), got -1");
  ExpectError(BasePlus("brain {\n  hunger_rate_per_s: 0\n}\n"), 5,
              "brain.hunger_rate_per_s must be in (0, 1000] per s, got 0");
  ExpectError(BasePlus("stall_time_s: -5\n"), 4,
              "stall_time_s must be in [0, 1000000000] s (0: off), got -5");
  const config::Experiment e = ParseExperiment(kBase, "my.textproto");
  EXPECT_EQ(e.brain().hunger_after_s(), 0);  // off
  EXPECT_EQ(e.stall_time_s(), 600);
}

// The robots' controllers (docs/controllers.md): ids in range and named once, a program only for
// CONTROLLER_PROGRAM and always for it, the response-threshold parameters in range.
TEST(ConfigTest, Controllers) {
  ExpectError(BasePlus("robot_controller { id: [7] }\n"), 4,
              "robot_controller id 7 is not a robot (0..3)");
  ExpectError(BasePlus("robot_controller { id: [1] }\nrobot_controller { id: [2, 1] }\n"), 5,
              "robot 1 is given a controller twice");
  ExpectError(BasePlus("robot_controller { }\n"), 4, "names no robot id");
  ExpectError(BasePlus("controller {\n  kind: CONTROLLER_PROGRAM\n}\n"), 4, "needs its program");
  ExpectError(BasePlus("robot_controller {\n  id: [0]\n  controller { program: \"x\" }\n}\n"), 6,
              "controller.program \"x\" is only for kind CONTROLLER_PROGRAM");
  ExpectError(BasePlus("controller {\n  response_threshold { theta_min: 0 }\n}\n"), 4,
              "0 < theta_min <= theta_initial <= theta_max");
  ExpectError(BasePlus("controller {\n  response_threshold { delta_per_s: 0 }\n}\n"), 4,
              "delta_per_s must be > 0");
  const config::Experiment e = ParseExperiment(
      BasePlus("robot_controller { id: [2, 3] controller { kind: CONTROLLER_RESPONSE_THRESHOLD } "
               "}\n"),
      "my.textproto");
  EXPECT_EQ(e.controller().kind(), config::Controller::CONTROLLER_SPIKING);  // the default
  EXPECT_EQ(e.robot_controller(0).controller().response_threshold().theta_initial(), 5.0);
}

// The noise fields: finite, >= 0, below a bound; off by default.
// A record's header keeps every default written out, so that it still says which model ran once a
// default changes (the noise was off by default before).
TEST(ConfigTest, DefaultsWrittenOutForARecord) {
  config::Experiment bare;  // as a program builds one (a parsed config has them written already)
  bare.set_robots(3);
  ASSERT_FALSE(bare.brain().has_search_turn_spread_deg());
  const config::Experiment full = WithDefaultsWritten(bare);
  EXPECT_TRUE(full.brain().has_search_turn_spread_deg());
  EXPECT_EQ(full.brain().search_turn_spread_deg(), 7.5);
  EXPECT_TRUE(full.robot().has_wheel_speed_noise());
  EXPECT_TRUE(full.retrieval().has_leave_m());
  EXPECT_TRUE(full.has_stall_time_s());
  EXPECT_EQ(ExperimentToText(bare), ExperimentToText(full));
}

TEST(ConfigTest, Noise) {
  struct Row {
    const char* text;  // after kBase, from line 4
    int line;
    const char* error;
  };
  const Row rows[] = {
      {"brain {\n  search_turn_spread_deg: -1\n}\n", 5,
       "brain.search_turn_spread_deg must be in [0, search_turn_deg / 3 = 15] deg, got -1"},
      {"brain {\n  search_turn_spread_deg: 16\n}\n", 5,
       "search_turn_spread_deg must be in [0, search_turn_deg / 3 = 15] deg, got 16"},
      {"brain {\n  search_turn_spread_deg: nan\n}\n", 5, "search_turn_spread_deg must be in"},
      {"brain {\n  search_turn_deg: 30\n  search_turn_spread_deg: 12\n}\n", 6,
       "search_turn_spread_deg must be in [0, search_turn_deg / 3 = 10] deg, got 12"},
      {"robot {\n  wheel_speed_noise: -0.1\n}\n", 5,
       "robot.wheel_speed_noise must be in [0, 0.5] (a relative standard deviation), got -0.1"},
      {"robot {\n  wheel_speed_noise: inf\n}\n", 5, "robot.wheel_speed_noise must be in [0, 0.5]"},
      {"robot {\n  wheel_speed_noise: 0.6\n}\n", 5, "robot.wheel_speed_noise must be in [0, 0.5]"},
      {"brain {\n  input_noise: -1\n}\n", 5,
       "brain.input_noise must be in [0, 100] (unit of I), got -1"},
      {"brain {\n  input_noise: inf\n}\n", 5, "brain.input_noise must be in"},
  };
  for (const Row& row : rows) ExpectError(BasePlus(row.text), row.line, row.error);
  const config::Experiment e = ParseExperiment(kBase, "my.textproto");
  // On by default (docs/model.md, "The defaults and why").
  EXPECT_EQ(e.brain().search_turn_spread_deg(), 7.5);
  EXPECT_EQ(e.robot().wheel_speed_noise(), 0.1);
  EXPECT_EQ(e.brain().input_noise(), 0);
  const config::Experiment on =
      ParseExperiment(BasePlus("brain { search_turn_spread_deg: 15 input_noise: 2 }\n"
                               "robot { wheel_speed_noise: 0.5 }\n"),
                      "my.textproto");
  EXPECT_EQ(on.brain().search_turn_spread_deg(), 15);
  EXPECT_EQ(on.robot().wheel_speed_noise(), 0.5);
}

TEST(ConfigTest, Retrieval) {
  ExpectError(BasePlus("retrieval {\n  search_forward_m: -0.1\n}\n"), 5,
              "retrieval.search_forward_m must be in [0, 10] m, got -0.1");
  ExpectError(BasePlus("retrieval {\n  leave_m: 11\n}\n"), 5,
              "retrieval.leave_m must be in [0, 10] m, got 11");
  const config::Experiment e = ParseExperiment(kBase, "my.textproto");
  EXPECT_EQ(e.retrieval().rule(), config::Retrieval::RETRIEVAL_ON_DISC);
  EXPECT_DOUBLE_EQ(e.retrieval().search_forward_m(), 0.0);
  EXPECT_DOUBLE_EQ(e.retrieval().leave_m(), 0.4);
  EXPECT_EQ(ParseExperiment(BasePlus("retrieval { rule: RETRIEVAL_ENTER }\n"), "my.textproto")
                .retrieval()
                .rule(),
            config::Retrieval::RETRIEVAL_ENTER);
}

TEST(ConfigTest, UntilStableIsOffByDefault) {
  EXPECT_EQ(ParseExperiment(kBase, "my.textproto").until_stable_cycles(), 0);
  EXPECT_EQ(
      ParseExperiment(BasePlus("until_stable_cycles: 10\n"), "my.textproto").until_stable_cycles(),
      10);
}

TEST(ConfigTest, CircleArena) {
  const config::Experiment e = ParseExperiment(
      "arena { shape: CIRCLE diameter_m: 3 }\n"
      "target { colour: BLUE position { x: 0.9 y: 0 } }\n"
      "target { colour: RED position { x: -0.9 y: 0 } }\n"
      "sequence: \"R-B\"\n",
      "c");
  EXPECT_EQ(e.arena().shape(), config::Arena::CIRCLE);
  ExpectError(
      "arena { shape: CIRCLE diameter_m: 3 }\n"
      "target { colour: BLUE position { x: 1.3 y: 0.5 } }\nsequence: \"B\"\n",
      2, "outside the arena");
}

TEST(ConfigTest, ValidateAfterOverridesSaysCommandLine) {
  config::Experiment e = DefaultExperiment();
  e.set_robots(0);
  try {
    ValidateExperiment(e, "command line");
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_EQ(err.line(), 0);
    EXPECT_EQ(std::string(err.what()), "command line: robots must be at least 1, got 0");
  }
}

TEST(ConfigTest, MissingFile) {
  try {
    LoadExperiment("/nonexistent/x.textproto");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.textproto");
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
  }
}

TEST(ColoursTest, SequenceParsing) {
  const auto seq = ParseSequence("B-Y-R-V");
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_EQ(seq[0], config::BLUE);
  EXPECT_EQ(seq[3], config::VIOLET);
  EXPECT_EQ(ParseSequence("b, y").size(), 2u);
  EXPECT_THROW(ParseSequence("B--Y"), std::invalid_argument);
  EXPECT_THROW(ParseSequence(""), std::invalid_argument);
  EXPECT_EQ(Letter(config::ORANGE), 'O');
  EXPECT_THROW(Info(0), std::invalid_argument);
}

}  // namespace
}  // namespace bioforage
