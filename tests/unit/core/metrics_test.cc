// The paper's measures on hand-made event series whose answers were worked out by hand.
#include "core/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bioforage::metrics {
namespace {

constexpr int B = 1;  // config::BLUE
constexpr int Y = 2;  // config::YELLOW
constexpr int R = 3;  // config::RED
constexpr int V = 4;  // config::VIOLET

const std::vector<int> kBYRV = {B, Y, R, V};

// A cycle of sequence B-Y-R-V whose positions were retrieved by `retrievers`.
CycleRecord Cycle(int number, std::vector<int> retrievers, double rw_time = 60.0) {
  CycleRecord c;
  c.cycle = number;
  c.rw_time_s = rw_time;
  c.colours = kBYRV;
  c.retrievers = std::move(retrievers);
  return c;
}

TEST(SolutionString, PaperNotation) {
  // Robot 0 takes blue and violet, robot 1 yellow, robot 2 red.
  EXPECT_EQ(SolutionString({{B, V}, {Y}, {R}}, kBYRV), "R_{B,V} - R_Y - R_R");
  // Robots are ordered by the earliest position of their colours, not by id.
  EXPECT_EQ(SolutionString({{R}, {Y}, {V, B}}, kBYRV), "R_{B,V} - R_Y - R_R");
  EXPECT_EQ(SolutionString({{V}, {R}, {Y}, {B}}, kBYRV), "R_B - R_Y - R_R - R_V");
}

TEST(SolutionString, ColoursInSequenceOrderAndEmptyRobotsLeftOut) {
  // Sequence B-V-Y-R: robot 0 {B, Y} -> R_{B,Y} (B first), then V, then R.
  EXPECT_EQ(SolutionString({{Y, B}, {R}, {V}}, {B, V, Y, R}), "R_{B,Y} - R_V - R_R");
  EXPECT_EQ(SolutionString({{B}, {}, {V, R, Y}}, kBYRV), "R_B - R_{Y,R,V}");
  EXPECT_EQ(SolutionString({{}, {}}, kBYRV), "");
  // Shared colours (a competitive arena): ties on the first colour go by the next one.
  EXPECT_EQ(SolutionString({{Y, R}, {B, Y}, {V}}, kBYRV), "R_{B,Y} - R_{Y,R} - R_V");
}

TEST(SolutionOverWindow, MinShareOfTheWindow) {
  std::vector<CycleRecord> cycles;
  // Five cycles: robot 0 always takes B and Y, robot 1 R, robot 2 V, except cycle 3 where
  // robot 1 takes V (1 of 5 = 20 %: kept at min_share 0.2, dropped at 0.3).
  cycles.push_back(Cycle(1, {0, 0, 1, 2}));
  cycles.push_back(Cycle(2, {0, 0, 1, 2}));
  cycles.push_back(Cycle(3, {0, 0, 1, 1}));
  cycles.push_back(Cycle(4, {0, 0, 1, 2}));
  cycles.push_back(Cycle(5, {0, 0, 1, 2}));
  const Solution s = SolutionOverWindow(cycles, 3, 5, 5);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], (std::set<int>{B, Y}));
  EXPECT_EQ(s[1], (std::set<int>{R, V}));
  EXPECT_EQ(s[2], (std::set<int>{V}));
  const Solution strict = SolutionOverWindow(cycles, 3, 5, 5, 0.3);
  EXPECT_EQ(strict[1], (std::set<int>{R}));
  EXPECT_EQ(SolutionString(strict, kBYRV), "R_{B,Y} - R_R - R_V");
}

TEST(SolutionOverWindow, OnlyTheWindowCounts) {
  std::vector<CycleRecord> cycles;
  for (int k = 1; k <= 6; ++k) cycles.push_back(Cycle(k, {0, 1, 2, 3}));   // one target each
  for (int k = 7; k <= 10; ++k) cycles.push_back(Cycle(k, {3, 3, 3, 3}));  // robot 3 takes all
  // The last 4 cycles: only robot 3, with every colour.
  const Solution late = SolutionOverWindow(cycles, 4, 10, 4);
  EXPECT_TRUE(late[0].empty());
  EXPECT_EQ(late[3], (std::set<int>{B, Y, R, V}));
  // Cycles [2, 6): one each.
  const Solution early = SolutionOverWindow(cycles, 4, 6, 4);
  EXPECT_EQ(SolutionString(early, kBYRV), "R_B - R_Y - R_R - R_V");
  // A window longer than the series uses what there is; robots are sized by `robots`.
  const Solution all = SolutionOverWindow(cycles, 5, 10, 100);
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all[3], (std::set<int>{B, Y, R, V}));  // 10 of 10 cycles
  EXPECT_EQ(all[0], (std::set<int>{B}));           // 6 of 10
  EXPECT_TRUE(all[4].empty());
  // An empty window gives empty sets.
  EXPECT_TRUE(SolutionOverWindow(cycles, 2, 0, 4)[0].empty());
}

TEST(CycleMatches, EveryRetrievalMustFitTheSolution) {
  const Solution s = {{B, V}, {Y}, {R}};
  EXPECT_TRUE(CycleMatches(Cycle(1, {0, 1, 2, 0}), s));
  EXPECT_FALSE(CycleMatches(Cycle(1, {0, 1, 2, 2}), s));   // robot 2 took V
  EXPECT_FALSE(CycleMatches(Cycle(1, {0, 1, 7, 0}), s));   // no robot 7
  EXPECT_FALSE(CycleMatches(Cycle(1, {-1, 1, 2, 0}), s));  // unknown retriever
}

TEST(SpecialisationIndex, SlidingWindowAgainstTheFinalSolution) {
  const Solution s = {{B, V}, {Y}, {R}};
  const CycleRecord match = Cycle(0, {0, 1, 2, 0});
  const CycleRecord miss = Cycle(0, {1, 1, 2, 0});
  // Matches: 0 1 0 1 1 1. Windows of 4 end at cycles 4, 5, 6: 2/4, 3/4, 3/4.
  const std::vector<CycleRecord> cycles = {miss, match, miss, match, match, match};
  const std::vector<double> v = SpecialisationIndex(cycles, s, 4);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], 0.5);
  EXPECT_DOUBLE_EQ(v[1], 0.75);
  EXPECT_DOUBLE_EQ(v[2], 0.75);
  // w = 10 over 12 cycles: the first two miss, the rest match -> 8/10, 9/10, 10/10.
  std::vector<CycleRecord> twelve = {miss, miss};
  for (int i = 0; i < 10; ++i) twelve.push_back(match);
  const std::vector<double> w10 = SpecialisationIndex(twelve, s, 10);
  ASSERT_EQ(w10.size(), 3u);
  EXPECT_DOUBLE_EQ(w10[0], 0.8);
  EXPECT_DOUBLE_EQ(w10[1], 0.9);
  EXPECT_DOUBLE_EQ(w10[2], 1.0);
  // Fewer cycles than the window: no value.
  EXPECT_TRUE(SpecialisationIndex(cycles, s, 7).empty());
  EXPECT_TRUE(SpecialisationIndex(cycles, s, 0).empty());
}

TEST(RetrievalMatches, EachRetrievalAgainstTheSolutionsRobotForItsColour) {
  const Solution s = {{B, V}, {Y}, {R}};
  const RetrievalCount all = RetrievalMatches(Cycle(1, {0, 1, 2, 0}), s);
  EXPECT_EQ(all.fitting, 4);
  EXPECT_EQ(all.total, 4);
  const RetrievalCount one_off = RetrievalMatches(Cycle(1, {0, 1, 2, 2}), s);  // robot 2 took V
  EXPECT_EQ(one_off.fitting, 3);
  EXPECT_EQ(one_off.total, 4);
  const RetrievalCount unknown = RetrievalMatches(Cycle(1, {-1, 7, 2, 0}), s);
  EXPECT_EQ(unknown.fitting, 2);
  EXPECT_EQ(unknown.total, 4);
}

TEST(SpecialisationIndex, BothCountsOfEquationSix) {
  const Solution s = {{B, V}, {Y}, {R}};
  const CycleRecord match = Cycle(0, {0, 1, 2, 0});
  const CycleRecord one_off = Cycle(0, {1, 1, 2, 0});  // robot 1 took B: 3 of 4 fit
  const CycleRecord two_off = Cycle(0, {1, 0, 2, 0});  // 2 of 4 fit
  const std::vector<CycleRecord> cycles = {one_off, two_off, match, match};
  // Whole cycles, w = 2: 0/2, 1/2, 2/2. Single retrievals: (3 + 2) / 8, (2 + 4) / 8, 8 / 8.
  const std::vector<double> whole = SpecialisationIndex(cycles, s, 2);
  const std::vector<double> single =
      SpecialisationIndex(cycles, s, 2, SpecialisationCount::kRetrievals);
  ASSERT_EQ(whole.size(), 3u);
  ASSERT_EQ(single.size(), 3u);
  EXPECT_DOUBLE_EQ(whole[0], 0.0);
  EXPECT_DOUBLE_EQ(whole[1], 0.5);
  EXPECT_DOUBLE_EQ(whole[2], 1.0);
  EXPECT_DOUBLE_EQ(single[0], 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(single[1], 6.0 / 8.0);
  EXPECT_DOUBLE_EQ(single[2], 1.0);
  // A single retrieval never counts less than its whole cycle.
  for (size_t i = 0; i < whole.size(); ++i) EXPECT_GE(single[i], whole[i]);
}

TEST(HeldOutWindow, TheNominalWindowOrHalfTheRun) {
  EXPECT_EQ(HeldOutWindow(0), 0);
  EXPECT_EQ(HeldOutWindow(1), 0);
  EXPECT_EQ(HeldOutWindow(2), 1);
  EXPECT_EQ(HeldOutWindow(12), 6);
  EXPECT_EQ(HeldOutWindow(20), 10);
  EXPECT_EQ(HeldOutWindow(150), 10);
  EXPECT_EQ(HeldOutWindow(150, 30), 30);
}

TEST(SpecialisationOfRun, TheSolutionIsHeldOutOfTheMeasuredWindows) {
  // 30 cycles, w = 10. Cycles 1-20 are robot 0 B, 1 Y, 2 R and V; cycles 21-30 move V to
  // robot 0. The final solution comes from cycles 21-30 alone: R_{B,V} - R_Y - R_R.
  std::vector<CycleRecord> cycles;
  for (int k = 1; k <= 20; ++k) cycles.push_back(Cycle(k, {0, 1, 2, 2}));
  for (int k = 21; k <= 30; ++k) cycles.push_back(Cycle(k, {0, 1, 2, 0}));
  const RunSpecialisation run = SpecialisationOfRun(cycles, 3);
  EXPECT_EQ(run.window, 10);
  EXPECT_EQ(run.solution, (Solution{{B, V}, {Y}, {R}}));
  // Windows ending at Rw 10 .. 20 only (11 values): none of cycles 21-30 is measured, so every
  // measured cycle misses (robot 2 took V) although the last window itself would give 1.
  ASSERT_EQ(run.cycles.size(), 11u);
  ASSERT_EQ(run.retrievals.size(), 11u);
  for (double v : run.cycles) EXPECT_DOUBLE_EQ(v, 0.0);
  for (double v : run.retrievals) EXPECT_DOUBLE_EQ(v, 0.75);
  EXPECT_DOUBLE_EQ(*SpecialisationIndex(cycles, run.solution, 10).rbegin(), 1.0);
  // A run the same throughout measures 1 with both counts.
  std::vector<CycleRecord> steady(30, Cycle(0, {0, 1, 2, 0}));
  const RunSpecialisation same = SpecialisationOfRun(steady, 3);
  ASSERT_EQ(same.cycles.size(), 11u);
  EXPECT_DOUBLE_EQ(same.cycles.back(), 1.0);
  EXPECT_DOUBLE_EQ(same.retrievals.back(), 1.0);
  // Short runs: 12 cycles hold out the last 6 and measure one window (cycles 1-6); one cycle
  // has no solution and no S.
  EXPECT_EQ(
      SpecialisationOfRun(std::vector<CycleRecord>(12, Cycle(0, {0, 1, 2, 0})), 3).cycles.size(),
      1u);
  const RunSpecialisation one = SpecialisationOfRun({Cycle(1, {0, 1, 2, 0})}, 3);
  EXPECT_EQ(one.window, 0);
  EXPECT_TRUE(one.cycles.empty());
  EXPECT_EQ(one.solution.size(), 3u);
}

TEST(Diversity, EquationsSevenAndEightAsPrinted) {
  const double i_ina = 14.0;
  // Four robots, every neuron active: q_i = 1, D = 1 - 4 (1/4)^2 = 0.75.
  const std::vector<std::vector<float>> start(4, std::vector<float>(4, 20.0f));
  EXPECT_DOUBLE_EQ(Diversity(start, i_ina), 0.75);
  // One active neuron each: q_i = 1/4, D = 1 - 4 (1/16)^2 = 1 - 1/64.
  const std::vector<std::vector<float>> one_each = {
      {22, 0, 0, 0}, {0, 22, 13.9f, 0}, {0, 0, 21, 0}, {5, 5, 5, 18}};
  EXPECT_DOUBLE_EQ(Diversity(one_each, i_ina), 1.0 - 1.0 / 64.0);
  // Three robots with 2, 1 and 1 active of 4: 1 - ((1/2)/3)^2 - 2 ((1/4)/3)^2 = 23/24. A neuron
  // exactly at I_ina is still active (it goes silent only below it).
  const std::vector<std::vector<float>> three = {{20, 14, 0, 0}, {0, 0, 20, 0}, {0, 0, 0, 20}};
  EXPECT_NEAR(Diversity(three, i_ina), 23.0 / 24.0, 1e-12);
  // Every neuron silent: D = 1.
  EXPECT_DOUBLE_EQ(Diversity({{0, 0}, {0, 0}}, i_ina), 1.0);
}

TEST(CasteDiversity, SimpsonOverIdenticalActiveSets) {
  const double i_ina = 14.0;
  const std::vector<std::vector<float>> start(4, std::vector<float>(4, 20.0f));
  EXPECT_DOUBLE_EQ(CasteDiversity(start, i_ina), 0.0);
  const std::vector<std::vector<float>> distinct = {
      {20, 0, 0, 0}, {0, 20, 0, 0}, {0, 0, 20, 0}, {0, 0, 0, 20}};
  EXPECT_DOUBLE_EQ(CasteDiversity(distinct, i_ina), 0.75);
  // Three robots, two alike: 1 - (2/3)^2 - (1/3)^2 = 4/9.
  EXPECT_NEAR(CasteDiversity({{20, 0}, {20, 0}, {0, 20}}, i_ina), 4.0 / 9.0, 1e-12);
}

TEST(ActiveSets, ColoursAtOrAboveIIna) {
  const Solution s = ActiveSets({{B, Y, R, V}, {B, Y, R, V}}, {{20, 13, 14, 0}, {0, 0, 0, 0}}, 14);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0], (std::set<int>{B, R}));
  EXPECT_TRUE(s[1].empty());
}

TEST(Attracted, AtOrAboveIInaAndTheColoursNoActiveSetHolds) {
  EXPECT_TRUE(Attracted(14.0, 14.0));  // a neuron exactly at I_ina still fires
  EXPECT_FALSE(Attracted(13.99, 14.0));
  EXPECT_FALSE(Attracted(std::nan(""), 14.0));
  const Solution active = ActiveSets({{B, Y, R, V}, {}}, {{20, 13, 14, 0}, {}}, 14);
  EXPECT_EQ(UnattractedColours({B, Y, R, V}, active), (std::vector<int>{Y, V}));
  EXPECT_EQ(UnattractedColours({Y, B}, Solution(3)), (std::vector<int>{Y, B}));  // none live
  EXPECT_TRUE(UnattractedColours({B, R}, active).empty());
}

TEST(RiseTime, NinetyPercentOfTheRange) {
  // lo 0.75, hi 0.984: level 0.75 + 0.9 * 0.234 = 0.9606, first reached at index 4.
  const std::vector<double> d = {0.75, 0.75, 0.8, 0.9, 0.98, 0.984, 0.984};
  EXPECT_EQ(RiseTime(d), 4);
  EXPECT_EQ(RiseTime(d, 0.5), 3);  // level 0.867
  EXPECT_EQ(RiseTime(d, 1.0), 5);  // the maximum itself
  EXPECT_EQ(RiseTime(d, 0.0), 0);
  EXPECT_EQ(RiseTime({0.5, 0.5, 0.5}), -1);  // flat
  EXPECT_EQ(RiseTime({}), -1);
  // The minimum need not come first: lo 0, hi 1, level 0.9.
  EXPECT_EQ(RiseTime({0.5, 0.0, 0.95, 1.0}), 2);
}

TEST(SocialEntropy, BalchSimpleEntropy) {
  EXPECT_DOUBLE_EQ(SocialEntropy({{B}, {Y}, {R}, {V}}), 2.0);
  EXPECT_DOUBLE_EQ(SocialEntropy({{B, Y}, {B, Y}, {B, Y}}), 0.0);
  EXPECT_NEAR(SocialEntropy({{B, V}, {Y}, {R}}), std::log2(3.0), 1e-12);
  // Castes of 2, 1, 1 robots: -(1/2 log2 1/2 + 2 * 1/4 log2 1/4) = 1.5.
  EXPECT_DOUBLE_EQ(SocialEntropy({{B}, {B}, {Y}, {R}}), 1.5);
  // Robots with no colour are a caste too.
  EXPECT_DOUBLE_EQ(SocialEntropy({{}, {B}}), 1.0);
  EXPECT_DOUBLE_EQ(SocialEntropy({}), 0.0);
}

TEST(DiversityOverCycles, StartsAtTheInitialThresholdsAndCarriesTelemetryForward) {
  const double i_ina = 14.0;
  // Three robots of four neurons, initial threshold 20 (all active): D(0) = 1 - 1/3.
  // Rw 1: robot 0 silences two neurons; Rw 2: no telemetry at all; Rw 3: robot 1 keeps one,
  // robot 0 sends nothing (keeps its Rw 1 thresholds), robot 2 keeps one.
  const std::vector<Thresholds> received = {
      {{20, 20, 0, 0}, {}, {}},
      {{}, {}, {}},
      {{}, {0, 20, 0, 0}, {0, 0, 20, 0}},
  };
  const DiversitySeries d = DiversityOverCycles(received, {4, 4, 4}, 20.0, i_ina);
  ASSERT_EQ(d.diversity.size(), 4u) << "k = 0 .. 3";
  EXPECT_NEAR(d.diversity[0], 1.0 - 1.0 / 3.0, 1e-12);
  // Rw 1: q = 1/2, 1, 1: 1 - (1/6)^2 - 2 (1/3)^2.
  const double d1 = 1.0 - 1.0 / 36.0 - 2.0 / 9.0;
  EXPECT_NEAR(d.diversity[1], d1, 1e-12);
  EXPECT_DOUBLE_EQ(d.diversity[2], d.diversity[1]) << "a cycle without telemetry repeats D";
  EXPECT_NEAR(d.diversity[3], 23.0 / 24.0, 1e-12);  // q = 1/2, 1/4, 1/4
  EXPECT_EQ(d.rise, 3);
  EXPECT_EQ(d.rise, RiseTime(d.diversity));
  EXPECT_DOUBLE_EQ(d.caste_diversity[0], 0.0);
  EXPECT_NEAR(d.caste_diversity[3], 2.0 / 3.0, 1e-12);  // three castes of one
  EXPECT_EQ(d.last[0], (std::vector<float>{20, 20, 0, 0}));
  EXPECT_TRUE(d.has_telemetry);
  // No cycle: only the start; no telemetry: a flat series.
  EXPECT_EQ(DiversityOverCycles({}, {4, 4}, 20.0, i_ina).diversity.size(), 1u);
  const DiversitySeries none = DiversityOverCycles({{{}, {}}, {{}, {}}}, {4, 4}, 20.0, i_ina);
  EXPECT_FALSE(none.has_telemetry);
  EXPECT_EQ(none.rise, -1);
}

TEST(SolutionWindow, TheNominalWindowCutToTheRun) {
  EXPECT_EQ(SolutionWindow(150), kSolutionWindow);
  EXPECT_EQ(SolutionWindow(7), 7);
  EXPECT_EQ(SolutionWindow(0), 1);
  EXPECT_EQ(SolutionWindow(12, 5), 5);
}

TEST(RunStatus, OneNameAndOneReasonEach) {
  const RunStatus all[] = {RunStatus::kPending,    RunStatus::kRunning, RunStatus::kOk,
                           RunStatus::kMaxSimTime, RunStatus::kFailed,  RunStatus::kInterrupted,
                           RunStatus::kWorldGone,  RunStatus::kStable,  RunStatus::kStalled};
  std::set<std::string> names;
  for (RunStatus s : all) {
    EXPECT_EQ(ParseRunStatus(RunStatusName(s)), s);
    EXPECT_EQ(ParseRunStatus(RunStatusReason(s)), s);
    EXPECT_TRUE(names.insert(RunStatusName(s)).second);
  }
  // What runs.csv and the supervisor's record have always said.
  EXPECT_EQ(RunStatusName(RunStatus::kMaxSimTime), "max_sim_time");
  EXPECT_EQ(RunStatusReason(RunStatus::kMaxSimTime), "max sim time");
  EXPECT_EQ(RunStatusName(RunStatus::kOk), "ok");
  EXPECT_EQ(RunStatusReason(RunStatus::kOk), "cycles done");
  EXPECT_EQ(ParseRunStatus("max sim time"), ParseRunStatus("max_sim_time"));
  EXPECT_FALSE(ParseRunStatus("max-sim-time").has_value());
  EXPECT_TRUE(IsSuccess(RunStatus::kMaxSimTime));
  EXPECT_FALSE(IsSuccess(RunStatus::kInterrupted));
  EXPECT_TRUE(IsSuccess(RunStatus::kStalled));  // a measured outcome, e.g. of a fault run
  EXPECT_TRUE(IsSuccess(RunStatus::kStable));
  EXPECT_EQ(RunStatusName(RunStatus::kStable), "stable");
}

TEST(SolutionAt, TheSummarysSolutionHadTheRunEndedThere) {
  std::vector<CycleRecord> cycles;
  for (int k = 1; k <= 12; ++k)
    cycles.push_back(
        Cycle(k, k <= 2 ? std::vector<int>{0, 0, 0, 0} : std::vector<int>{0, 1, 2, 1}));
  EXPECT_EQ(SolutionAt(cycles, 3, 1), (Solution{{B, Y, R, V}, {}, {}}));
  // Over the last 10 of 12 cycles robot 0's {Y, R, V} of cycles 1-2 is below the 20 % share.
  EXPECT_EQ(SolutionAt(cycles, 3, 12), (Solution{{B}, {Y, V}, {R}}));
  EXPECT_EQ(SolutionAt(cycles, 3, 12), SolutionOverWindow(cycles, 3, 12, 10));
}

TEST(StableSolution, StableOnceTheSameSolutionHeldForTheWindow) {
  StableSolution s(3, 3);
  EXPECT_EQ(s.since(), 0);
  EXPECT_FALSE(s.stable());
  s.Add(Cycle(1, {0, 0, 0, 0}));  // S_1 = R_{B,Y,R,V}
  EXPECT_EQ(s.since(), 1);
  s.Add(Cycle(2, {0, 1, 2, 1}));  // S_2: both cycles count
  EXPECT_EQ(s.since(), 2);
  for (int k = 3; k <= 4; ++k) s.Add(Cycle(k, {0, 1, 2, 1}));
  // S_3 (cycles 1-3) still holds cycle 1's robot-0 colours; S_4 (cycles 2-4) is the division.
  EXPECT_EQ(s.since(), 4);
  EXPECT_EQ(s.length(), 1);
  EXPECT_FALSE(s.stable());
  s.Add(Cycle(5, {0, 1, 2, 1}));
  EXPECT_FALSE(s.stable());
  s.Add(Cycle(6, {0, 1, 2, 1}));
  EXPECT_TRUE(s.stable());
  EXPECT_EQ(s.since(), 4);
  EXPECT_EQ(s.length(), 3);
  EXPECT_EQ(SolutionString(s.solution(), kBYRV), "R_B - R_{Y,V} - R_R");
  // A different solution starts a new stretch.
  s.Add(Cycle(7, {2, 1, 2, 1}));
  EXPECT_EQ(s.since(), 7);
  EXPECT_FALSE(s.stable());
}

TEST(StableSolution, SharedColoursAreStableIfTheyRepeat) {
  // Robots 1 and 2 share yellow, taking it in turn: no cycle repeats the one before, but the
  // solution over any 2 cycles is R_B - R_{Y,R} - R_{Y,V}.
  StableSolution s(3, 2);
  for (int k = 1; k <= 6; ++k) {
    s.Add(Cycle(k, k % 2 ? std::vector<int>{0, 1, 1, 2} : std::vector<int>{0, 2, 1, 2}));
  }
  EXPECT_TRUE(s.stable());
  EXPECT_EQ(s.since(), 2);
  EXPECT_EQ(SolutionString(s.solution(), kBYRV), "R_B - R_{Y,R} - R_{Y,V}");
}

// The running figures give, one cycle at a time and keeping only the window, what the batch
// functions give over the whole series (a pseudo-random run that re-shuffles now and then).
TEST(CycleWindow, MatchesSolutionAtAndTheLastSpecialisationAfterEveryCycle) {
  std::vector<CycleRecord> cycles;
  CycleWindow window(3, kSolutionWindow);
  unsigned state = 7;
  for (int k = 1; k <= 60; ++k) {
    std::vector<int> who;
    for (int p = 0; p < 4; ++p) {
      state = state * 1103515245u + 12345u;
      who.push_back(static_cast<int>((state >> 16) % 7 == 0 ? (state >> 8) % 3 : p % 3));
    }
    cycles.push_back(Cycle(k, who));
    window.Add(cycles.back());
    const Solution expected = SolutionAt(cycles, 3, cycles.size());
    ASSERT_EQ(window.solution(), expected) << "after cycle " << k;
    const std::vector<double> s =
        SpecialisationIndex(cycles, expected, SolutionWindow(cycles.size()));
    ASSERT_FALSE(s.empty());
    ASSERT_EQ(window.Specialisation(expected), s.back()) << "after cycle " << k;
    const std::vector<double> single = SpecialisationIndex(
        cycles, expected, SolutionWindow(cycles.size()), SpecialisationCount::kRetrievals);
    ASSERT_EQ(window.Specialisation(expected, SpecialisationCount::kRetrievals), single.back())
        << "after cycle " << k;
    EXPECT_LE(window.cycles().size(), static_cast<size_t>(kSolutionWindow));
  }
}

TEST(RiseTracker, MatchesRiseTimeOfTheSeriesSoFar) {
  const std::vector<double> series = {0.2, 0.1, 0.5, 0.4, 0.9, 0.3, 1.0, 0.95, 0.2};
  RiseTracker tracker;
  std::vector<double> so_far;
  for (double v : series) {
    so_far.push_back(v);
    tracker.Add(v);
    EXPECT_EQ(tracker.rise(), RiseTime(so_far)) << "after " << so_far.size() << " values";
  }
  RiseTracker flat;
  flat.Add(0.5);
  flat.Add(0.5);
  EXPECT_EQ(flat.rise(), -1);
}

TEST(EarlyLate, TheFirstAndTheLastMinOfWAndHalfTheRun) {
  // n = 0: no window, no means.
  const EarlyLate none = EarlyLateOf({});
  EXPECT_EQ(none.window, 0);
  EXPECT_TRUE(std::isnan(none.early));
  EXPECT_TRUE(std::isnan(none.late));
  // n = 1: the one cycle is both.
  const EarlyLate one = EarlyLateOf({7.0});
  EXPECT_EQ(one.window, 1);
  EXPECT_DOUBLE_EQ(one.early, 7.0);
  EXPECT_DOUBLE_EQ(one.late, 7.0);
  // n < 2w, even: W = n / 2, the two halves.
  const EarlyLate even = EarlyLateOf({1, 2, 3, 4, 5, 6});
  EXPECT_EQ(even.window, 3);
  EXPECT_DOUBLE_EQ(even.early, 2.0);
  EXPECT_DOUBLE_EQ(even.late, 5.0);
  // n < 2w, odd: W = (n - 1) / 2, the middle value in neither.
  const EarlyLate odd = EarlyLateOf({1, 2, 100, 4, 5});
  EXPECT_EQ(odd.window, 2);
  EXPECT_DOUBLE_EQ(odd.early, 1.5);
  EXPECT_DOUBLE_EQ(odd.late, 4.5);
  // n >= 2w: W = w. Rw k takes k s, k = 1..150: the first ten 1..10, the last ten 141..150.
  std::vector<double> run;
  for (int k = 1; k <= 150; ++k) run.push_back(k);
  const EarlyLate long_run = EarlyLateOf(run);
  EXPECT_EQ(long_run.window, kSolutionWindow);
  EXPECT_DOUBLE_EQ(long_run.early, 5.5);
  EXPECT_DOUBLE_EQ(long_run.late, 145.5);
  // Another nominal w.
  EXPECT_EQ(EarlyLateOf(run, 30).window, 30);
  EXPECT_DOUBLE_EQ(EarlyLateOf(run, 30).late, 135.5);
  EXPECT_EQ(EarlyLateWindow(0), 0);
  EXPECT_EQ(EarlyLateWindow(1), 1);
  EXPECT_EQ(EarlyLateWindow(7), 3);
  EXPECT_EQ(EarlyLateWindow(20), 10);
  EXPECT_EQ(EarlyLateWindow(33), 10);
  EXPECT_EQ(EarlyLateWindow(33, 0), 1);  // w below 1 counts as 1
}

TEST(EarlyLate, TheTrackerAgreesWithTheBatchAtEveryLength) {
  EarlyLateTracker tracker;
  std::vector<double> so_far;
  for (int k = 1; k <= 45; ++k) {
    const double v = (k * 37) % 11 + 0.5 * k;
    so_far.push_back(v);
    tracker.Add(v);
    const EarlyLate a = tracker.Get();
    const EarlyLate b = EarlyLateOf(so_far);
    EXPECT_EQ(tracker.added(), so_far.size());
    EXPECT_EQ(a.window, b.window) << "after " << k;
    EXPECT_DOUBLE_EQ(a.early, b.early) << "after " << k;
    EXPECT_DOUBLE_EQ(a.late, b.late) << "after " << k;
    // The batch's definition, written out.
    const size_t w = std::min<size_t>(10, std::max<size_t>(1, so_far.size() / 2));
    double early = 0.0, late = 0.0;
    for (size_t i = 0; i < w; ++i) {
      early += so_far[i];
      late += so_far[so_far.size() - 1 - i];
    }
    EXPECT_NEAR(b.early, early / w, 1e-12) << "after " << k;
    EXPECT_NEAR(b.late, late / w, 1e-12) << "after " << k;
  }
}

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.25), 1.75);
}

}  // namespace
}  // namespace bioforage::metrics
