// The closing summary of `bioforage run`, from a fixture summary.json: the solution and its
// emergence cycle, the threshold table against I_ina, early against late, the files.
#include "app/cli/closing_summary.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace bioforage::cli {
namespace {

using Json = nlohmann::json;

// Four cycles of a two-robot run, B-Y: Rw time 40, 20, 10, 10 s.
Json Fixture(bool stable) {
  Json s = {{"cycles_requested", 50},
            {"cycles_completed", 4},
            {"end_reason", stable ? "stable" : "cycles done"},
            {"sequence", "B-Y"},
            {"robot_count", 2},
            {"i_ina", 14.0},
            {"solution", "R_B - R_Y"},
            {"solution_window", 4},
            {"stable",
             {{"window", 2},
              {"stable", stable},
              {"since_cycle", 3},
              {"length_cycles", 2},
              {"solution", "R_B - R_Y"}}}};
  s["robots"] = Json::array({{{"id", 0}, {"thresholds", {{"B", 22.0}, {"Y", 2.6}}}},
                             {{"id", 1}, {"thresholds", {{"Y", 20.0}, {"B", 0.2}}}}});
  return s;
}

// Its cycles.jsonl lines: Rw time 40, 20, 10, 10 s.
CycleEnds Cycles() {
  CycleEnds ends;
  for (double t : {40.0, 20.0, 10.0, 10.0}) {
    ends.Add({{"rw_time_s", t}, {"space", t / 10}, {"distance_m", {t / 20, t / 5}}});
  }
  return ends;
}

TEST(ClosingSummary, NamesTheStableSolutionAndItsEmergenceCycle) {
  const std::string text =
      ClosingSummary(Fixture(true), Cycles(), "runs/x", {{"/r/thresholds.png"}, ""});
  EXPECT_NE(text.find("run ended: stable, after 4 of 50 Rw cycles"), std::string::npos) << text;
  EXPECT_NE(text.find("solution: R_B - R_Y, emerged at cycle 3"), std::string::npos) << text;
  EXPECT_NE(text.find("I_ina = 14.00"), std::string::npos) << text;
  // Columns in sequence order; >= I_ina attracted, below ignored.
  EXPECT_NE(text.find("    R0      22.00 attr    2.60 ign\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    R1       0.20 ign    20.00 attr\n"), std::string::npos) << text;
  // Early = cycles 1-2 (mean 30 s), late = cycles 3-4 (10 s).
  EXPECT_NE(text.find("early (cycles 1-2) -> late (cycles 3-4)"), std::string::npos) << text;
  EXPECT_NE(text.find("Rw time, s:        30.0 -> 10.0 (-67 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("R1 distance, m:    6.0 -> 2.0 (-67 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("files in runs/x"), std::string::npos) << text;
  EXPECT_NE(text.find("thresholds.png"), std::string::npos) << text;
  EXPECT_EQ(text, ClosingSummary(Fixture(true), Cycles(), "runs/x", {{"/r/thresholds.png"}, ""}));
}

TEST(ClosingSummary, SaysWhenNoSolutionWasStableAndWhyThereAreNoPictures) {
  const std::string text = ClosingSummary(Fixture(false), Cycles(), "runs/x", {{}, "no python3"});
  EXPECT_NE(text.find("no stable solution within 4 cycles"), std::string::npos) << text;
  EXPECT_NE(text.find("no pictures: no python3"), std::string::npos) << text;
  const std::string some = ClosingSummary(Fixture(false), Cycles(), "runs/x",
                                          {{"/r/topdown.png", "/r/report.html"}, "no numpy"});
  EXPECT_NE(some.find("pictures and report: topdown.png report.html\n"), std::string::npos) << some;
  EXPECT_NE(some.find("some pictures missing: no numpy"), std::string::npos) << some;
}

TEST(ClosingSummary, ACycleOrNoneIsTooFewToCompare) {
  CycleEnds one;
  one.Add({{"rw_time_s", 5.0}});
  EXPECT_NE(ClosingSummary(Fixture(false), one, "d", {}).find("too few cycles"), std::string::npos);
  EXPECT_NE(ClosingSummary(Fixture(false), {}, "d", {}).find("too few cycles"), std::string::npos);
  // The windows are metrics::EarlyLate's: min(10, K / 2) of K.
  EXPECT_EQ(one.rw_time().window, 1);
  EXPECT_EQ(Cycles().rw_time().window, 2);
}

TEST(ClosingSummary, KeepsOnlyTheEndsOfALongRun) {
  CycleEnds ends;
  for (int k = 1; k <= 5000; ++k) ends.Add({{"cycle", k}, {"rw_time_s", k <= 10 ? 30.0 : 3.0}});
  EXPECT_EQ(ends.count(), 5000);
  EXPECT_EQ(ends.rw_time().window, 10);
  const std::string text = ClosingSummary(Fixture(false), ends, "d", {});
  EXPECT_NE(text.find("early (cycles 1-10) -> late (cycles 4991-5000)"), std::string::npos) << text;
  EXPECT_NE(text.find("Rw time, s:        30.0 -> 3.0 (-90 %)"), std::string::npos) << text;
}

}  // namespace
}  // namespace bioforage::cli
