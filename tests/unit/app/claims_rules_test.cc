// Each rule of the claims table (app/report/claims*.cc, docs/results.md "How each claim is
// judged") on synthetic runs built as measures, one case per verdict it can give: agrees,
// partly, no and not tested. The runs' numbers are chosen so that the verdict follows from the
// rule by hand.
#include "app/report/claims_rules.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "app/report/claims.h"
#include "core/proto/config.pb.h"
#include "tests/unit/app/claims_fixtures.h"

namespace bioforage::report {
namespace {

using testing_claims::Campaign;
using testing_claims::SynthRun;

TEST(LabourDivisionRule, EveryVerdict) {
  auto verdict = [](int one_each, int of) {
    Campaign c;
    for (int i = 0; i < of; ++i) {
      SynthRun r = SynthRun::Four("A1", "asymmetric", i + 1);
      if (i >= one_each) r.m.solution = {{1, 4}, {2}, {3}, {}};
      c.Add(r);
    }
    return c.Verdict("labour_division");
  };
  EXPECT_EQ(verdict(4, 5), "agrees");  // 80 %
  EXPECT_EQ(verdict(3, 5), "partly");  // 60 %
  EXPECT_EQ(verdict(1, 5), "no");      // 20 %
  EXPECT_EQ(verdict(0, 0), "not tested");
}

TEST(SolutionOfA1Rule, EveryVerdictAndNoTieWins) {
  // Expected R_{B,V} - R_Y - R_R; the other solution R_{B,Y} - R_R - R_V.
  auto verdict = [](int expected, int other) {
    Campaign c;
    for (int i = 0; i < expected + other; ++i) {
      SynthRun r = SynthRun::Three("A1", "asymmetric", i + 1);
      r.m.solution =
          i < expected ? metrics::Solution{{1, 4}, {2}, {3}} : metrics::Solution{{1, 2}, {3}, {4}};
      c.Add(r);
    }
    return c.Verdict("a1_three");
  };
  EXPECT_EQ(verdict(3, 2), "agrees");
  EXPECT_EQ(verdict(2, 2), "partly") << "a tie with another solution is not 'the' solution";
  EXPECT_EQ(verdict(1, 4), "partly");  // 20 %
  EXPECT_EQ(verdict(0, 5), "no");
  EXPECT_EQ(verdict(0, 0), "not tested");
}

TEST(CompetitiveSharedRule, EveryVerdict) {
  auto verdict = [](int shared_a3, int shared_a4) {
    Campaign c;
    for (const auto& [arena, shared] : {std::pair{"A3", shared_a3}, std::pair{"A4", shared_a4}}) {
      for (int i = 0; i < 4; ++i) {
        SynthRun r = SynthRun::Three(arena, "competitive", i + 1);
        if (i < shared) r.m.solution = {{1, 2}, {2, 3}, {4}};
        c.Add(r);
      }
    }
    return c.Verdict("competitive_shared");
  };
  EXPECT_EQ(verdict(2, 3), "agrees");
  EXPECT_EQ(verdict(3, 0), "partly");
  EXPECT_EQ(verdict(0, 0), "no");
  EXPECT_EQ(Campaign().Verdict("competitive_shared"), "not tested");
}

// A crossed arena: `starts` seeds each running both sequences; solution(start, sequence).
void Crossed(Campaign& c, const std::string& arena, const std::string& cls, int starts,
             const std::function<int(int, int)>& solution) {
  const metrics::Solution kinds[] = {{{1, 4}, {2}, {3}}, {{1, 2}, {3}, {4}}, {{1}, {2, 3}, {4}}};
  for (int s = 0; s < starts; ++s) {
    for (int q = 0; q < 2; ++q) {
      SynthRun r = SynthRun::Three(arena, cls, s + 1);
      r.m.sequence = q == 0 ? "B-Y-R-V" : "B-V-Y-R";
      r.m.solution = kinds[solution(s, q)];
      c.Add(r);
    }
  }
}

TEST(SequenceDependenceRule, OnACrossedSubsetOnly) {
  auto by_sequence = [](int, int q) { return q; };
  auto by_start = [](int s, int) { return s % 2; };
  auto one = [](int, int) { return 0; };
  {
    Campaign c;  // A3 follows the sequence, A1 ends the same whatever it is
    Crossed(c, "A1", "asymmetric", 4, one);
    Crossed(c, "A3", "competitive", 4, by_sequence);
    EXPECT_EQ(c.Verdict("competitive_sequence"), "agrees") << c.Figure("competitive_sequence");
  }
  {
    Campaign c;  // both follow the sequence: A1's half fails
    Crossed(c, "A1", "asymmetric", 4, by_sequence);
    Crossed(c, "A3", "competitive", 4, by_sequence);
    EXPECT_EQ(c.Verdict("competitive_sequence"), "partly");
  }
  {
    Campaign c;  // A3 follows the start, not the sequence; A1 the sequence
    Crossed(c, "A1", "asymmetric", 4, by_sequence);
    Crossed(c, "A3", "competitive", 4, by_start);
    EXPECT_EQ(c.Verdict("competitive_sequence"), "no") << c.Figure("competitive_sequence");
  }
  {
    Campaign c;  // paired: each start runs one sequence, so no start ran them all
    for (int s = 0; s < 6; ++s) {
      SynthRun r = SynthRun::Three("A3", "competitive", s + 1);
      r.m.sequence = s % 2 ? "B-Y-R-V" : "B-V-Y-R";
      c.Add(r);
    }
    EXPECT_EQ(c.Verdict("competitive_sequence"), "not tested");
    EXPECT_EQ(c.Figure("competitive_sequence"), "A3: no crossed subset (2 sequences)");
  }
  {
    Campaign c;  // crossed, but from two starts only: fewer than kMinRunsPerSequence
    Crossed(c, "A3", "competitive", 2, by_sequence);
    EXPECT_EQ(c.Verdict("competitive_sequence"), "not tested");
  }
}

// Three-robot STM runs of which `stm` of 10 share a colour, and LTM (alpha 0.5) runs of which
// `ltm` of 10 do, in reading `mode`.
void Sharing(Campaign& c, int stm, int ltm, int mode = config::Brain::LTM_LOSS_HISTORY,
             bool add_stm = true) {
  for (int i = 0; i < 10; ++i) {
    if (add_stm) {
      SynthRun s = SynthRun::Three("A3", "competitive", i + 1);
      if (i < stm) s.m.solution = {{1, 2}, {2, 3}, {4}};
      c.Add(s);
    }
    SynthRun l = SynthRun::Three("A3", "competitive", i + 1);
    l.m.alpha = 0.5;
    l.m.ltm_mode = mode;
    if (i < ltm) l.m.solution = {{1, 2}, {2, 3}, {4}};
    c.Add(l);
  }
}

TEST(LtmRemovesSharingRule, EveryVerdict) {
  auto verdict = [](int stm, int ltm) {
    Campaign c;
    Sharing(c, stm, ltm);
    return c.Verdict("ltm_removes_sharing/a0.5");
  };
  EXPECT_EQ(verdict(8, 1), "agrees");
  EXPECT_EQ(verdict(8, 6), "partly");  // lower, not half
  EXPECT_EQ(verdict(6, 7), "no");
  EXPECT_EQ(verdict(0, 0), "not tested");
}

// Four-robot STM runs of a class whose first S(w) is `start` (+- 0.05 over the runs).
void Starts(Campaign& c, const std::string& cls, double start) {
  for (int i = 0; i < 6; ++i) {
    SynthRun r = SynthRun::Four(cls == "asymmetric" ? "A1" : "A5", cls, i + 1);
    r.m.specialisation_retrievals.front() = start + (i % 3 - 1) * 0.05;
    c.Add(r);
  }
}

TEST(SStartRule, EveryVerdict) {
  auto verdict = [](double asym, double sym) {
    Campaign c;
    Starts(c, "asymmetric", asym);
    if (sym >= 0) Starts(c, "symmetric", sym);
    return c.Verdict("s_start/retrievals");
  };
  EXPECT_EQ(verdict(0.75, 0.55), "agrees");
  EXPECT_EQ(verdict(0.70, 0.10), "partly");  // asymmetric near
  EXPECT_EQ(verdict(0.40, 0.20), "partly");  // neither near, asymmetric above symmetric
  EXPECT_EQ(verdict(0.30, 0.30), "no");
  EXPECT_EQ(verdict(0.75, -1), "not tested");  // no symmetric runs
}

TEST(SEndRule, EveryVerdictAndUnspecialisedRunsLeftOut) {
  auto campaign = [](double end3, double end4, int unspecialised) {
    Campaign c;
    for (int i = 0; i < 4; ++i) {
      SynthRun three = SynthRun::Three("A1", "asymmetric", i + 1);
      three.m.specialisation.back() = end3;
      c.Add(three);
      SynthRun four = SynthRun::Four("A1", "asymmetric", i + 1);
      four.m.specialisation.back() = end4;
      c.Add(four);
    }
    for (int i = 0; i < unspecialised; ++i) {
      SynthRun u = SynthRun::Three("A1", "asymmetric", 20 + i);
      u.Unspecialise();
      u.m.specialisation.back() = 0.1;
      c.Add(u);
    }
    return c;
  };
  EXPECT_EQ(campaign(0.95, 1.0, 0).Verdict("s_end/cycles"), "agrees");
  EXPECT_EQ(campaign(0.5, 1.0, 0).Verdict("s_end/cycles"), "partly");
  EXPECT_EQ(campaign(0.5, 0.6, 0).Verdict("s_end/cycles"), "no");
  Campaign left = campaign(0.95, 1.0, 2);
  EXPECT_EQ(left.Verdict("s_end/cycles"), "agrees") << "two unspecialised runs would pull it down";
  EXPECT_NE(left.Figure("s_end/cycles").find("unspecialised runs left out: 2"), std::string::npos)
      << left.Figure("s_end/cycles");
  EXPECT_EQ(Campaign().Verdict("s_end/cycles"), "not tested");
}

// Four STM runs per class converging (S(w) >= 0.9) at about `at` Rw (+- 2).
void Converging(Campaign& c, int robots, const std::string& cls, int at) {
  for (int i = 0; i < 4; ++i) {
    SynthRun r = robots == 4 ? SynthRun::Four("X" + cls, cls, i + 1)
                             : SynthRun::Three("X" + cls, cls, i + 1);
    r.ConvergeAt(at + (i % 3 - 1) * 2);
    c.Add(r);
  }
}

TEST(ClassRankingRule, FourRobotsIsThePapersRowEveryVerdict) {
  auto campaign = [](int asym, int comp, int sym) {
    Campaign c;
    Converging(c, 4, "asymmetric", asym);
    Converging(c, 4, "competitive", comp);
    Converging(c, 4, "symmetric", sym);
    Converging(c, 3, "asymmetric", 90);  // three robots ranked otherwise: their own row
    Converging(c, 3, "symmetric", 20);
    return c;
  };
  Campaign ordered = campaign(20, 50, 90);
  EXPECT_EQ(ordered.Verdict("fast_asymmetric/4"), "agrees") << ordered.Figure("fast_asymmetric/4");
  EXPECT_EQ(ordered.Verdict("slow_symmetric/4"), "agrees");
  EXPECT_EQ(ordered.Verdict("fast_asymmetric/3"), "no");
  EXPECT_EQ(ordered.Verdict("slow_symmetric/3"), "no");
  // Asymmetric lowest by the medians, but within 1 Rw of competitive: the interval does not
  // support the ranking against it.
  EXPECT_EQ(campaign(49, 50, 90).Verdict("fast_asymmetric/4"), "partly");
  EXPECT_EQ(campaign(90, 50, 20).Verdict("fast_asymmetric/4"), "no");
  Campaign one_class;
  Converging(one_class, 4, "asymmetric", 20);
  EXPECT_EQ(one_class.Verdict("fast_asymmetric/4"), "not tested");
}

TEST(ClassRankingRule, UnspecialisedRunsDoNotCountAsConverged) {
  Campaign c;
  Converging(c, 4, "asymmetric", 20);
  Converging(c, 4, "symmetric", 90);
  for (int i = 0; i < 6; ++i) {  // symmetric runs that never specialise, S(w) 1 from the start
    SynthRun u = SynthRun::Four("Xsymmetric", "symmetric", 30 + i);
    u.Unspecialise();
    u.ConvergeAt(10);
    c.Add(u);
  }
  EXPECT_EQ(c.Verdict("slow_symmetric/4"), "agrees") << c.Figure("slow_symmetric/4");
  EXPECT_NE(c.Figure("slow_symmetric/4").find("(6 unspecialised left out)"), std::string::npos);
}

// Three-robot A5 STM runs of `cycles` Rw whose Rw time is 60 s, then 20 s from Rw settle[i].
Campaign A5(const std::vector<int>& settle, int cycles = 300) {
  Campaign c;
  for (size_t i = 0; i < settle.size(); ++i) {
    SynthRun r = SynthRun::Three("A5", "symmetric", i + 1, cycles);
    for (int k = 1; k <= cycles; ++k) r.m.rw_times[k - 1] = k < settle[i] ? 60.0 : 20.0;
    c.Add(r);
  }
  return c;
}

TEST(A5RwTimeConvergenceRule, EveryVerdict) {
  // The running median of 10 is within 20 % of 20 s once 6 of its 10 are 20 s: Rw settle + 5.
  Campaign late = A5({200, 210, 220, 230, 240});
  EXPECT_EQ(late.Verdict("a5_300"), "agrees") << late.Figure("a5_300");
  EXPECT_EQ(late.Figure("a5_300").substr(0, 10), "median 225");
  EXPECT_EQ(A5({40, 40, 60, 200, 220}).Verdict("a5_300"), "partly")
      << A5({40, 40, 60, 200, 220}).Figure("a5_300");
  EXPECT_EQ(A5({30, 31, 32, 33, 34}).Verdict("a5_300"), "no");
  EXPECT_EQ(A5({30, 31, 32}, 100).Verdict("a5_300"), "not tested") << "runs shorter than 300 Rw";
  Campaign with_flat = A5({200, 210, 220});
  SynthRun flat = SynthRun::Three("A5", "symmetric", 9, 300);
  flat.Unspecialise();  // its Rw time is flat from Rw 1: it would settle at Rw 10
  with_flat.Add(flat);
  with_flat.Add(flat);
  with_flat.Add(flat);
  EXPECT_EQ(with_flat.Verdict("a5_300"), "agrees") << with_flat.Figure("a5_300");
}

TEST(SpaceAndRwFallRule, EveryVerdict) {
  auto verdict = [](double fall3, double fall4) {
    Campaign c;
    for (int i = 0; i < 4; ++i) {
      for (const auto& [robots, fall] : {std::pair{3, fall3}, std::pair{4, fall4}}) {
        SynthRun r = robots == 3 ? SynthRun::Three("A1", "asymmetric", i + 1)
                                 : SynthRun::Four("A1", "asymmetric", i + 1);
        r.m.space_first = r.m.rw_time_first = 10.0;
        r.m.space_last = r.m.rw_time_last = 10.0 - fall + (i % 2 ? 1 : -1);
        c.Add(r);
      }
    }
    return c.Verdict("space_rw_fall");
  };
  EXPECT_EQ(verdict(5, 5), "agrees");
  EXPECT_EQ(verdict(5, -5), "partly");
  EXPECT_EQ(verdict(-5, -5), "no");
  EXPECT_EQ(Campaign().Verdict("space_rw_fall"), "not tested");
}

TEST(Fig3OrderRule, EveryVerdict) {
  auto verdict = [](double a, double k, double s) {
    Campaign c;
    for (const auto& [cls, improvement] :
         {std::pair{"asymmetric", a}, std::pair{"competitive", k}, std::pair{"symmetric", s}}) {
      for (int i = 0; i < 4; ++i) {
        SynthRun r = SynthRun::Four(cls, cls, i + 1);
        r.m.space_first = 100.0;
        r.m.space_last = 100.0 - improvement + (i % 2 ? 2 : -2);
        c.Add(r);
      }
    }
    return c.Verdict("fig3_order");
  };
  EXPECT_EQ(verdict(60, 40, 20), "agrees");
  EXPECT_EQ(verdict(60, 20, 40), "partly");  // asymmetric largest, the rest swapped
  EXPECT_EQ(verdict(20, 60, 40), "no");
  EXPECT_EQ(Campaign().Verdict("fig3_order"), "not tested");
}

// STM and LTM runs of `robots` with rise times about `rise` and final D `d`.
void Diversity(Campaign& c, double alpha, int rise, double d, int mode = 0) {
  for (int i = 0; i < 5; ++i) {
    SynthRun r = SynthRun::Four("A1", "asymmetric", i + 1);
    r.m.alpha = alpha;
    r.m.ltm_mode = mode;
    r.m.diversity_rise = rise + i % 3 - 1;
    r.m.diversity.back() = d + (i % 2 ? 0.0002 : -0.0002);
    c.Add(r);
  }
}

TEST(LtmDiversityRule, EveryVerdictAndTheTolerance) {
  auto verdict = [](int ltm_rise, double ltm_d) {
    Campaign c;
    Diversity(c, 1.0, 40, 0.984);
    Diversity(c, 0.5, ltm_rise, ltm_d);
    return c.Verdict("ltm_faster_d/a0.5");
  };
  EXPECT_EQ(verdict(10, 0.990), "agrees");
  EXPECT_EQ(verdict(10, 0.9837), "agrees") << "0.0003 lower is within the tolerance 0.01";
  EXPECT_EQ(verdict(60, 0.990), "partly");  // later, not lower
  EXPECT_EQ(verdict(10, 0.90), "partly");   // sooner, lower
  EXPECT_EQ(verdict(60, 0.90), "no");
  Campaign stm_only;
  Diversity(stm_only, 1.0, 40, 0.984);
  EXPECT_EQ(stm_only.Verdict("ltm_faster_d/a0.5"), "missing") << "no LTM alpha: no row";
}

// A1 STM runs: late Rw time about late3 with three robots and late4 with four.
Campaign Plateau(double late3, double late4) {
  Campaign c;
  for (int i = 0; i < 6; ++i) {
    SynthRun three = SynthRun::Three("A1", "asymmetric", i + 1);
    three.m.rw_time_last = late3 * (1.0 + (i % 3 - 1) * 0.05);
    c.Add(three);
    if (late4 <= 0) continue;
    SynthRun four = SynthRun::Four("A1", "asymmetric", i + 1);
    four.m.rw_time_last = late4 * (1.0 + (i % 3 - 1) * 0.05);
    c.Add(four);
  }
  return c;
}

TEST(PlateauRule, AgainstOneOverN) {
  EXPECT_EQ(Plateau(40, 30).Verdict("plateau_group_size"), "agrees")
      << Plateau(40, 30).Figure("plateau_group_size");                 // 4/3
  EXPECT_EQ(Plateau(40, 15).Verdict("plateau_group_size"), "partly");  // falls, 2.7 not 4/3
  EXPECT_EQ(Plateau(40, 50).Verdict("plateau_group_size"), "no");
  EXPECT_EQ(Plateau(40, 0).Verdict("plateau_group_size"), "not tested");
}

TEST(Readings, EachLtmReadingJudgedOnItsOwnRuns) {
  Campaign c;
  Sharing(c, 8, 1, config::Brain::LTM_LOSS_HISTORY);
  Sharing(c, 8, 8, config::Brain::LTM_RAMP, false);
  Sharing(c, 8, 6, 7, false);  // a reading the enum does not have yet
  const Claim& claim = c.Get("ltm_removes_sharing/a0.5");
  std::map<std::string, std::string> by;
  for (const ReadingVerdict& r : claim.readings)
    by[r.axis + "=" + r.value] = VerdictName(r.verdict);
  EXPECT_EQ(by, (std::map<std::string, std::string>{{"ltm_mode=loss_history", "agrees"},
                                                    {"ltm_mode=mode 7", "partly"},
                                                    {"ltm_mode=ramp", "no"}}));
  const std::string md = ClaimsMarkdown(c.claims(), c.input());
  EXPECT_NE(md.find("ltm_mode: loss_history **agrees**, ramp **no**, mode 7 **partly**; holds "
                    "under ltm_mode = loss_history only"),
            std::string::npos)
      << md;
  // An STM-only claim reads the same under each.
  EXPECT_NE(md.find("ltm_mode: the same under each (loss_history, ramp, mode 7)"),
            std::string::npos);
  const auto js = nlohmann::json::parse(ClaimsJson(c.claims(), c.input()));
  for (const auto& cl : js.at("claims")) {
    ASSERT_TRUE(cl.contains("readings")) << cl.dump();
    EXPECT_EQ(cl.at("readings").at("ltm_mode").size(), 3u) << cl.at("id");
  }
}

TEST(Readings, VariantsAreAnAxisToo) {
  Campaign c;
  for (int i = 0; i < 5; ++i) {
    SynthRun plain = SynthRun::Four("A1", "asymmetric", i + 1);
    c.Add(plain);
    SynthRun leave = SynthRun::Four("A1", "asymmetric", i + 1);
    leave.variant = "leave0.6";
    leave.m.solution = {{1, 4}, {2}, {3}, {}};
    c.Add(leave);
  }
  const Claim& claim = c.Get("labour_division");
  // The headline is the plain runs' (the default model); the variant is a reading beside it.
  EXPECT_EQ(VerdictName(claim.verdict), "agrees");
  ASSERT_EQ(claim.readings.size(), 2u);
  EXPECT_EQ(claim.readings[0].value, "");
  EXPECT_EQ(VerdictName(claim.readings[0].verdict), "agrees");
  EXPECT_EQ(claim.readings[1].value, "leave0.6");
  EXPECT_EQ(VerdictName(claim.readings[1].verdict), "no");
  EXPECT_NE(
      ClaimsMarkdown(c.claims(), c.input())
          .find("variant: plain **agrees**, leave0.6 **no**; holds under variant = plain only"),
      std::string::npos);
  const std::string md = ClaimsMarkdown(c.claims(), c.input());
  EXPECT_NE(md.find("Claims computed from 5 complete plain runs"), std::string::npos) << md;
  EXPECT_NE(md.find("variant leave0.6 5 runs (0 ended early)"), std::string::npos) << md;
  const auto js = nlohmann::json::parse(ClaimsJson(c.claims(), c.input()));
  EXPECT_EQ(js.at("runs"), 5);
  ASSERT_EQ(js.at("reading_runs").size(), 2u);
  EXPECT_EQ(js.at("reading_runs")[1].at("value"), "leave0.6");
  EXPECT_EQ(js.at("reading_runs")[1].at("runs"), 5);
}

// The first window's S(w) is explained from the runs' thresholds: how low any got by the end of
// the window, and when the first fell below I_ina.
TEST(SStartRule, SaysWhyTheFirstWindowSitsWhereItDoes) {
  Campaign c;
  for (const auto& [arena, cls] : {std::pair<std::string, std::string>{"A1", "asymmetric"},
                                   std::pair<std::string, std::string>{"A5", "symmetric"}}) {
    for (int i = 0; i < 4; ++i) {
      SynthRun r = SynthRun::Four(arena, cls, i + 1);
      r.m.lowest_threshold_first_window = 14.6;
      r.m.first_below_ina = i == 0 ? 8 : 12 + i;  // one run below I_ina within the window
      c.Add(r);
    }
  }
  const Claim& claim = c.Get("s_start/cycles");
  EXPECT_NE(claim.figure.find("lowest threshold of any robot is a median 14.6"), std::string::npos)
      << claim.figure;
  EXPECT_NE(claim.figure.find("in 6 of 8 runs no robot is refractory"), std::string::npos)
      << claim.figure;
  EXPECT_EQ(claim.values.at("why").at("runs_none_below_ina"), 6);
  EXPECT_EQ(claim.values.at("why").at("first_rw_below_ina").at("estimate"), 13.5);
}

TEST(Readings, NoAxisVaryingIsSaid) {
  Campaign c;
  c.Add(SynthRun::Four("A1", "asymmetric", 1));
  EXPECT_TRUE(c.Get("labour_division").readings.empty());
  EXPECT_NE(ClaimsMarkdown(c.claims(), c.input()).find("| no open axis varies |"),
            std::string::npos);
}

TEST(ClaimsJson, TheSameRunsGiveTheSameBytes) {
  auto json = [] {
    Campaign c;
    Sharing(c, 8, 1, config::Brain::LTM_LOSS_HISTORY);
    Sharing(c, 8, 6, config::Brain::LTM_RAMP, false);
    Crossed(c, "A1", "asymmetric", 4, [](int s, int q) { return (s + q) % 3; });
    return ClaimsJson(c.claims(), c.input());
  };
  EXPECT_EQ(json(), json());
}

}  // namespace
}  // namespace bioforage::report
