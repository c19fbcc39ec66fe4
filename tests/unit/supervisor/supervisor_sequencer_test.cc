// The activation sequence: one target active at a time, retrieval by the first robot on it, the
// Rw at the end of the sequence with per-robot distances and the normalised space.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/config.h"
#include "supervisor/sequencer.h"

namespace bioforage::supervisor {
namespace {

config::Experiment ThreeTargets(int cycles) {
  return ParseExperiment(
      "robots: 2\n"
      "cycles: " +
          std::to_string(cycles) +
          "\n"
          "target { colour: BLUE position { x: 0 y: 0 } }\n"
          "target { colour: RED position { x: 1 y: 0 } }\n"
          "target { colour: YELLOW position { x: 1 y: 0.5 } }\n"
          "sequence: \"R-Y-B\"\n",
      "test");
}

TEST(SequencerTest, StartsWithTheFirstTargetOfTheSequence) {
  Sequencer s(ThreeTargets(2));
  EXPECT_EQ(s.active_target(), 1);  // red is target 1 in the config
  EXPECT_EQ(s.active_colour(), config::RED);
  EXPECT_EQ(s.sequence_pos(), 0);
  // Closed tour R -> Y -> B -> R: 0.5 + hypot(1, 0.5) + 1.
  EXPECT_NEAR(s.tour_length_m(), 0.5 + std::hypot(1.0, 0.5) + 1.0, 1e-12);
}

TEST(SequencerTest, NobodyOnTheTargetChangesNothing) {
  Sequencer s(ThreeTargets(2));
  const auto r = s.Step(0, 0.0, {}, {0, 0});
  EXPECT_FALSE(r.retrieval);
  EXPECT_FALSE(r.rw);
  EXPECT_EQ(s.active_target(), 1);
}

TEST(SequencerTest, FullCycleGivesRwWithDistancesAndSpace) {
  Sequencer s(ThreeTargets(2));
  auto r = s.Step(10, 0.5, {1, 0}, {0.4, 0.6});
  ASSERT_TRUE(r.retrieval);
  EXPECT_EQ(r.retrieval->robot, 1);  // the first listed (nearest) robot takes it
  EXPECT_EQ(r.retrieval->colour, config::RED);
  EXPECT_EQ(r.retrieval->cycle, 1);
  EXPECT_EQ(r.retrieval->sequence_pos, 0);
  EXPECT_EQ(s.active_colour(), config::YELLOW);
  r = s.Step(20, 1.0, {0}, {1.0, 0.8});
  ASSERT_TRUE(r.retrieval);
  EXPECT_FALSE(r.rw);
  EXPECT_EQ(s.active_colour(), config::BLUE);
  r = s.Step(30, 1.5, {0}, {2.0, 1.0});
  ASSERT_TRUE(r.rw);
  EXPECT_EQ(r.rw->cycle, 1);
  EXPECT_EQ(r.rw->tick, 30);
  EXPECT_DOUBLE_EQ(r.rw->rw_time_s, 1.5);
  ASSERT_EQ(r.rw->distance_m.size(), 2u);
  EXPECT_DOUBLE_EQ(r.rw->distance_m[0], 2.0);
  EXPECT_DOUBLE_EQ(r.rw->distance_m[1], 1.0);
  EXPECT_NEAR(r.rw->space, 3.0 / s.tour_length_m(), 1e-12);
  EXPECT_EQ(r.rw->retrievers, (std::vector<int>{1, 0, 0}));
  EXPECT_EQ(r.rw->colours, (std::vector<int>{config::RED, config::YELLOW, config::BLUE}));
  EXPECT_EQ(s.cycles_completed(), 1);
  EXPECT_FALSE(s.finished());
  EXPECT_EQ(s.active_colour(), config::RED);  // the sequence starts again

  // The second cycle's distances and Rw time count from the first Rw.
  s.Step(40, 2.0, {1}, {2.5, 1.5});
  s.Step(50, 2.5, {1}, {3.0, 2.5});
  r = s.Step(60, 4.0, {1}, {3.0, 3.5});
  ASSERT_TRUE(r.rw);
  EXPECT_EQ(r.rw->cycle, 2);
  EXPECT_DOUBLE_EQ(r.rw->rw_time_s, 2.5);
  EXPECT_DOUBLE_EQ(r.rw->distance_m[0], 1.0);
  EXPECT_DOUBLE_EQ(r.rw->distance_m[1], 2.5);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.end_reason(), "cycles done");
  EXPECT_EQ(s.active_target(), -1);
  // Nothing more happens once finished.
  EXPECT_FALSE(s.Step(70, 4.5, {0}, {3, 3}).retrieval);
}

TEST(SequencerTest, MaxSimTimeEndsTheRun) {
  config::Experiment e = ThreeTargets(5);
  e.set_max_sim_time_s(10.0);
  Sequencer s(e);
  s.Step(0, 9.9, {}, {0, 0});
  EXPECT_FALSE(s.finished());
  s.Step(1, 10.0, {}, {0, 0});
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.end_reason(), "max sim time");
}

// Robot `robot` retrieves the three targets of one cycle, at ticks tick.. tick + 2.
Sequencer::Result Cycle(Sequencer& s, int64_t& tick, int robot) {
  Sequencer::Result last;
  for (int i = 0; i < 3; ++i, ++tick) last = s.Step(tick, tick * 0.1, {robot}, {0, 0});
  return last;
}

TEST(SequencerTest, UntilStableEndsOnceTheSolutionHeldForWCycles) {
  config::Experiment e = ThreeTargets(100);
  e.set_until_stable_cycles(2);
  Sequencer s(e);
  int64_t tick = 0;
  Cycle(s, tick, 1);  // S_1: robot 1 takes all
  Cycle(s, tick, 0);  // S_2: both take all (cycles 1-2)
  EXPECT_FALSE(s.finished());
  EXPECT_EQ(s.stability().since(), 2);
  Cycle(s, tick, 0);  // S_3 (cycles 2-3): robot 0 alone, a new stretch
  EXPECT_FALSE(s.finished());
  EXPECT_EQ(s.stability().since(), 3);
  ASSERT_TRUE(Cycle(s, tick, 0).rw.has_value());  // S_4 = S_3: stable for 2 Rw
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.end_reason(), "stable");
  EXPECT_EQ(s.cycles_completed(), 4);
  EXPECT_EQ(s.stability().since(), 3);
}

TEST(SequencerTest, WithoutUntilStableTheSameSolutionDoesNotEndTheRun) {
  Sequencer s(ThreeTargets(4));
  int64_t tick = 0;
  for (int k = 0; k < 3; ++k) Cycle(s, tick, 0);
  EXPECT_FALSE(s.finished());
  Cycle(s, tick, 0);
  EXPECT_EQ(s.end_reason(), "cycles done");
}

TEST(SequencerTest, TheCapStillHoldsWithUntilStable) {
  config::Experiment e = ThreeTargets(3);
  e.set_until_stable_cycles(10);
  Sequencer s(e);
  int64_t tick = 0;
  for (int k = 0; k < 3; ++k) Cycle(s, tick, k % 2);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.end_reason(), "cycles done");
}

// A world restarted from an older checkpoint reports smaller travelled distances: the cycle's
// distance still counts what was travelled before the restart, and never goes negative.
TEST(SequencerTest, TravelledGoingBackAfterAWorldRestartStillCounts) {
  Sequencer s(ThreeTargets(2));
  s.Step(0, 0.0, {}, {0.0, 0.0});
  s.Step(1, 0.05, {}, {2.0, 1.0});  // 2 m and 1 m, then the world dies
  s.Step(2, 0.10, {}, {0.5, 0.5});  // restarted from the checkpoint at 0.5 m each
  s.Step(3, 0.15, {0}, {1.0, 0.5});
  s.Step(4, 0.20, {0}, {1.5, 0.5});
  const auto r = s.Step(5, 0.25, {0}, {2.0, 0.5});
  ASSERT_TRUE(r.rw);
  EXPECT_DOUBLE_EQ(r.rw->distance_m[0], 3.5);  // 2 before, 1.5 after
  EXPECT_DOUBLE_EQ(r.rw->distance_m[1], 1.0);
}

// Resume: the sequencer of a restarted supervisor is where the recorded Rw and retrievals left it.
TEST(SequencerTest, ResumeTakesUpTheRecordedCyclesAndRetrievals) {
  Sequencer first(ThreeTargets(3));
  std::vector<RwEvent> cycles;
  std::vector<RetrievalEvent> retrievals;
  for (int64_t t = 0; t < 5; ++t) {
    const auto r = first.Step(t, t * 0.05, {static_cast<int>(t % 2)}, {t * 1.0, t * 0.5});
    if (r.retrieval) retrievals.push_back(*r.retrieval);
    if (r.rw) cycles.push_back(*r.rw);
  }
  Sequencer again(ThreeTargets(3));
  again.Resume(cycles, retrievals);
  EXPECT_EQ(again.cycles_completed(), first.cycles_completed());
  EXPECT_EQ(again.sequence_pos(), first.sequence_pos());
  EXPECT_EQ(again.active_target(), first.active_target());
  const auto a = first.Step(5, 0.25, {1}, {6.0, 3.0});
  const auto b = again.Step(5, 0.25, {1}, {6.0, 3.0});
  ASSERT_TRUE(a.rw && b.rw);
  EXPECT_EQ(a.rw->cycle, b.rw->cycle);
  EXPECT_EQ(a.rw->distance_m, b.rw->distance_m);
  EXPECT_EQ(a.rw->retrievers, b.rw->retrievers);
  EXPECT_DOUBLE_EQ(a.rw->rw_time_s, b.rw->rw_time_s);
}

}  // namespace
}  // namespace bioforage::supervisor
