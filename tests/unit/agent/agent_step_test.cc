// The agent node's rules without DDS: which frames it acts on, Rw learned before the step
// (the determinism contract), a naive agent's start, the telemetry split, the state file.
#include "agent/agent_step.h"
#include "agent/brain.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "agent/state_file.h"
#include "core/config.h"
#include "tests/util/test_util.h"

namespace bioforage::agent {
namespace {

// Robot 0's frame of `tick` announcing `cycle` Rw, its centre on a target of `colour`.
SensorFrameMsg Frame(int64_t tick, int cycle, int colour = 0, bool finished = false) {
  SensorFrameMsg m;
  m.robot = 0;
  m.cycle = cycle;
  m.finished = finished;
  m.data.tick = tick;
  m.data.width = 64;
  m.data.height = 32;
  m.data.rgb.assign(64 * 32 * 3, 96);
  m.data.range_m = {0.6f, 0.6f, 0.6f};
  m.data.ground_colour = colour;
  return m;
}

RewardMsg Rw(int cycle, int64_t tick) { return RewardMsg{cycle, tick, tick * 0.05, 1.0}; }

TEST(AgentStepTest, ActsOnlyOnItsOwnNewerFramesAndOnTheFinalRepeat) {
  AgentStep a(DefaultExperiment(), 0);
  SensorFrameMsg other = Frame(0, 0);
  other.robot = 1;
  EXPECT_FALSE(a.Accepts(other));
  ASSERT_TRUE(a.Accepts(Frame(0, 0)));
  a.OnFrame(Frame(0, 0));
  EXPECT_EQ(a.Act().tick, 0);
  EXPECT_FALSE(a.Accepts(Frame(0, 0)));  // answered already
  EXPECT_TRUE(a.Accepts(Frame(0, 0, 0, /*finished=*/true)));
  EXPECT_TRUE(a.Accepts(Frame(1, 0)));
}

TEST(AgentStepTest, EveryAnnouncedRwIsLearnedInOrderBeforeTheStep) {
  AgentStep a(DefaultExperiment(), 0);
  a.OnFrame(Frame(0, 0));
  a.Act();
  a.OnFrame(Frame(1, 0, config::BLUE));
  a.Act();
  // The frame of tick 2 announces two Rw (both given in tick 1); only Rw 2 has arrived so far.
  a.OnReward(Rw(2, 1));
  a.OnFrame(Frame(2, 2));
  EXPECT_FALSE(a.CaughtUp());
  EXPECT_FALSE(a.LearnNext().has_value());  // Rw 1 must come first
  a.OnReward(Rw(1, 1));
  const std::optional<TelemetryMsg> t1 = a.LearnNext();
  ASSERT_TRUE(t1.has_value());
  EXPECT_EQ(t1->cycle, 1);
  EXPECT_EQ(t1->tick, 1);
  EXPECT_EQ(t1->retrieved, (std::vector<int>{config::BLUE}));
  EXPECT_FALSE(a.CaughtUp());
  const std::optional<TelemetryMsg> t2 = a.LearnNext();
  ASSERT_TRUE(t2.has_value());
  EXPECT_EQ(t2->cycle, 2);
  EXPECT_TRUE(t2->retrieved.empty());  // the STM was emptied by Rw 1
  EXPECT_TRUE(a.CaughtUp());
  EXPECT_FALSE(a.LearnNext().has_value());
  a.OnReward(Rw(2, 1));  // a repeat of a learned Rw is ignored
  EXPECT_EQ(a.learned_cycle(), 2);
  EXPECT_EQ(a.Act().tick, 2);
}

TEST(AgentStepTest, TelemetryHoldsTheCycleBeforeLearningAndTheThresholdsAfter) {
  const config::Experiment cfg = DefaultExperiment();
  AgentStep a(cfg, 0);
  Brain reference(cfg, 0);
  for (int64_t tick = 0; tick < 3; ++tick) {
    const SensorFrameMsg f = Frame(tick, 0, tick == 1 ? config::RED : 0);
    a.OnFrame(f);
    a.Act();
    reference.Step(f.data);
  }
  const Telemetry before = reference.telemetry();
  reference.OnReward(1);
  a.OnReward(Rw(1, 2));
  a.OnFrame(Frame(3, 1));
  const std::optional<TelemetryMsg> t = a.LearnNext();
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->robot, 0);
  EXPECT_EQ(t->retrieved, before.retrieved);
  EXPECT_EQ(t->spikes, before.spikes);
  EXPECT_EQ(t->thresholds, reference.thresholds());
  EXPECT_NE(t->thresholds, before.thresholds);  // red was learned
  EXPECT_EQ(t->colours, before.colours);
}

TEST(AgentStepTest, ANaiveAgentDoesNotLearnFromRwItDidNotLiveThrough) {
  AgentStep a(DefaultExperiment(), 0);
  a.OnReward(Rw(1, 10));
  a.OnReward(Rw(2, 20));
  a.OnFrame(Frame(25, 2));  // joined after two Rw
  EXPECT_TRUE(a.CaughtUp());
  EXPECT_FALSE(a.LearnNext().has_value());
  EXPECT_EQ(a.learned_cycle(), 2);
  EXPECT_EQ(a.controller().thresholds(), (std::vector<float>{20, 20, 20, 20}));
  a.Act();
  a.OnReward(Rw(3, 25));
  a.OnFrame(Frame(26, 3));
  const std::optional<TelemetryMsg> t = a.LearnNext();
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->cycle, 3);
}

TEST(AgentStepTest, TheStateRoundTripsAsTextAndThroughItsFile) {
  testing::ScratchDir dir("agent_step");
  const std::string path = dir.path() + "/a.state";
  const config::Experiment cfg = DefaultExperiment();
  AgentStep a(cfg, 0);
  a.OnFrame(Frame(0, 0, config::YELLOW));
  a.Act();
  a.OnReward(Rw(1, 0));
  a.OnFrame(Frame(1, 1));
  ASSERT_TRUE(a.LearnNext().has_value());
  AgentStep b(cfg, 0);
  b.LoadState(a.SaveState(), "a's state");
  EXPECT_EQ(b.controller().thresholds(), a.controller().thresholds());
  // The file (agent/state_file.h): written whole through a temporary, read back if it exists.
  ASSERT_TRUE(SaveStateFile(a, path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  AgentStep c(cfg, 0);
  EXPECT_FALSE(LoadStateFile(c, dir.path() + "/none.state"));
  ASSERT_TRUE(LoadStateFile(c, path));
  EXPECT_EQ(c.controller().thresholds(), a.controller().thresholds());
}

TEST(AgentStepTest, ItNotesItsFirstFrameAndWritesNoLog) {
  AgentStep a(DefaultExperiment(), 0);
  EXPECT_TRUE(a.notes().empty());
  a.OnFrame(Frame(7, 2));
  const std::vector<Note> notes = a.notes().Take();
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].text, "first frame at tick 7 (cycle 2)");
  EXPECT_TRUE(a.notes().empty());
}

TEST(AgentStepTest, AfterAGapItResynchronisesKeepsItsThresholdsAndLearnsFromTheNextRw) {
  AgentStep a(DefaultExperiment(), 0);
  a.OnFrame(Frame(0, 0));
  a.Act();
  a.OnReward(Rw(1, 0));
  a.OnFrame(Frame(1, 1, config::RED));
  ASSERT_TRUE(a.LearnNext().has_value());
  a.Act();
  const std::vector<float> learned = a.controller().thresholds();
  // Cut off: the frame of tick 2 announces Rw 2, which never arrives; the world drops the agent.
  a.OnFrame(Frame(2, 2));
  EXPECT_FALSE(a.rejoined());
  EXPECT_FALSE(a.CaughtUp());
  // Back: the world is at tick 500 after Rw 2..4; the agent does not wait for them.
  ASSERT_TRUE(a.Accepts(Frame(500, 4)));
  a.OnFrame(Frame(500, 4));
  ASSERT_TRUE(a.rejoined());
  EXPECT_EQ(a.rejoin().gap_ticks, 498);  // ticks 2 .. 499 went on without it
  EXPECT_EQ(a.rejoin().last_answered, 1);
  EXPECT_EQ(a.rejoin().skipped_from, 2);
  EXPECT_EQ(a.rejoin().skipped_to, 4);
  EXPECT_TRUE(a.CaughtUp());
  EXPECT_EQ(a.learned_cycle(), 4);
  EXPECT_EQ(a.controller().thresholds(), learned);  // kept
  EXPECT_EQ(a.Act().tick, 500);
  // A late sample of a skipped Rw is ignored; the next one is learned.
  a.OnReward(Rw(3, 300));
  a.OnFrame(Frame(501, 4));
  EXPECT_FALSE(a.rejoined());
  EXPECT_TRUE(a.CaughtUp());
  a.Act();
  a.OnReward(Rw(5, 510));
  a.OnFrame(Frame(511, 5));
  EXPECT_TRUE(a.rejoined());  // ticks 502 .. 510 unanswered: Rw 5 came while it was away
  EXPECT_EQ(a.rejoin().skipped_from, 5);
  EXPECT_EQ(a.rejoin().skipped_to, 5);
}

TEST(AgentStepTest, WithoutAGapNothingIsSkipped) {
  AgentStep a(DefaultExperiment(), 0);
  a.OnFrame(Frame(0, 0));
  a.Act();
  a.OnReward(Rw(1, 0));
  a.OnFrame(Frame(1, 1));
  EXPECT_FALSE(a.rejoined());
  EXPECT_FALSE(a.CaughtUp());  // Rw 1 is learned, not skipped
  ASSERT_TRUE(a.LearnNext().has_value());
  a.Act();
  a.OnFrame(Frame(1, 1, 0, /*finished=*/true));  // the final repeat is no gap either
  EXPECT_FALSE(a.rejoined());
}

}  // namespace
}  // namespace bioforage::agent
