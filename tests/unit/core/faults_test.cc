// The fault schedule grammar (core/faults.h): what parses into what, and every bad schedule names
// the event, its position and what is wrong.
#include "core/faults.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/config.h"

namespace bioforage::faults {
namespace {

TEST(FaultsTest, ParsesTheIssueExample) {
  const auto events = ParseSchedule(
      "kill agent-2 @cycle 10; restart agent-2 @cycle 12; kill supervisor @tick 4000; restart "
      "supervisor @+2s; kill world @cycle 20; restart world @+1s; pause agent-1 @cycle 5 for 4s",
      "--faults");
  ASSERT_EQ(events.size(), 7u);
  EXPECT_EQ(events[0].action, Action::kKill);
  EXPECT_EQ(events[0].target.kind, Target::Kind::kAgent);
  EXPECT_EQ(events[0].target.agent, 2);
  EXPECT_EQ(events[0].trigger, Trigger::kCycle);
  EXPECT_EQ(events[0].at, 10);
  EXPECT_EQ(events[2].target.kind, Target::Kind::kSupervisor);
  EXPECT_EQ(events[2].trigger, Trigger::kTick);
  EXPECT_EQ(events[2].at, 4000);
  EXPECT_EQ(events[3].trigger, Trigger::kAfter);
  EXPECT_DOUBLE_EQ(events[3].after_s, 2.0);
  EXPECT_EQ(events[4].target.kind, Target::Kind::kWorld);
  EXPECT_EQ(events[6].action, Action::kPause);
  EXPECT_DOUBLE_EQ(events[6].for_s, 4.0);
  EXPECT_EQ(events[6].index, 7);
  EXPECT_EQ(events[6].text, "pause agent-1 @cycle 5 for 4s");
}

TEST(FaultsTest, ParsesFreshRandomSpecialistCommentsAndNewlines) {
  const auto events = ParseSchedule(
      "# a file\nkill agent-random @cycle 3   # the seed picks\n\nrestart agent-random fresh "
      "@+0.5s\nkill agent-specialist-blue @cycle 4\nKILL Agent-Specialist-R @tick 7\n",
      "f.faults");
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].target.kind, Target::Kind::kAgentRandom);
  EXPECT_TRUE(events[1].fresh);
  EXPECT_DOUBLE_EQ(events[1].after_s, 0.5);
  EXPECT_EQ(events[2].target.kind, Target::Kind::kAgentSpecialist);
  EXPECT_EQ(events[2].target.colour, config::BLUE);
  EXPECT_EQ(events[3].target.colour, config::RED);
  EXPECT_TRUE(ParseSchedule("  ; # nothing\n", "x").empty());
}

struct BadRow {
  const char* spec;
  const char* fragment;
};

TEST(FaultsTest, BadSchedulesNameTheEventAndColumn) {
  const BadRow rows[] = {
      {"kill world @cycle 1; explode world @cycle 2",
       "--faults: fault 2 ('explode world @cycle 2'), column 1: unknown action 'explode'"},
      {"kill agnt-2 @cycle 5",
       "fault 1 ('kill agnt-2 @cycle 5'), column 6: unknown target 'agnt-2'"},
      {"kill agent-2", "column 13: expected a trigger"},
      {"kill agent-2 @cycle", "column 20: expected a number after @cycle"},
      {"kill agent-2 @cycle -3", "column 21: expected a whole number >= 0, got '-3'"},
      {"kill agent-2 @minute 3", "column 14: expected a trigger (@cycle N, @tick N, @+Ns), got"},
      {"restart world @+1", "column 15: expected a duration such as @+2s"},
      {"restart world @+xs", "expected a duration"},
      {"pause agent-1 @cycle 5", "pause needs 'for DURATION'"},
      {"kill agent-1 @cycle 5 for 2s", "column 23: 'for' goes only with pause"},
      {"restart world fresh @+1s", "'fresh' goes only with the restart of an agent"},
      {"kill agent-1 @cycle 5 now", "column 23: unexpected 'now'"},
      {"kill agent-specialist-pink @cycle 1", "unknown colour 'pink'"},
      {"kill", "expected a target"},
  };
  for (const BadRow& row : rows) {
    try {
      ParseSchedule(row.spec, "--faults");
      ADD_FAILURE() << "accepted '" << row.spec << "'";
    } catch (const FaultSpecError& e) {
      EXPECT_NE(std::string(e.what()).find(row.fragment), std::string::npos)
          << row.spec << " -> " << e.what();
    }
  }
}

TEST(FaultsTest, ValidatesAgainstTheConfig) {
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(4);
  EXPECT_NO_THROW(ValidateSchedule(ParseSchedule("kill agent-3 @cycle 1", "s"), cfg, "s"));
  try {
    ValidateSchedule(ParseSchedule("kill agent-1 @cycle 1; kill agent-4 @cycle 2", "s"), cfg,
                     "--faults");
    ADD_FAILURE() << "accepted agent-4 of 4 robots";
  } catch (const FaultSpecError& e) {
    EXPECT_NE(std::string(e.what()).find("fault 2 ('kill agent-4 @cycle 2'): no robot 4"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      ValidateSchedule(ParseSchedule("kill agent-specialist-orange @cycle 1", "s"), cfg, "s"),
      FaultSpecError);
}

TEST(FaultsTest, ChaosParsesAndIsDrawnFromTheSeed) {
  EXPECT_EQ(ParseChaos("7").seed, 7u);
  EXPECT_DOUBLE_EQ(ParseChaos("7").mean_s, 30.0);
  EXPECT_DOUBLE_EQ(ParseChaos("7:2.5").mean_s, 2.5);
  for (const char* bad : {"", "x", "7:", "7:0", "7:-1", "-7", "7:abc"}) {
    EXPECT_THROW(ParseChaos(bad), FaultSpecError) << bad;
  }
  ChaosOptions o = ParseChaos("42:10");
  o.all = true;
  Chaos a(o, 4), b(o, 4);
  std::set<std::string> seen;
  double total = 0;
  for (int i = 0; i < 400; ++i) {
    const Chaos::Fault fa = a.Next(), fb = b.Next();
    EXPECT_EQ(fa.process, fb.process);
    EXPECT_DOUBLE_EQ(fa.wait_s, fb.wait_s);
    EXPECT_GT(fa.wait_s, 0.0);
    seen.insert(fa.process);
    total += fa.wait_s;
  }
  EXPECT_EQ(seen.size(), 6u);  // four agents, the world and the supervisor
  EXPECT_NEAR(total / 400, 10.0, 2.0);
  o.all = false;
  Chaos agents_only(o, 3);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(agents_only.Next().process.rfind("agent-", 0), 0u);
}

TEST(FaultsTest, ALongPauseOfTheWorldOrSupervisorRaisesTheLostWait) {
  config::Timing t;  // peer_timeout_s 15, lost_wait_s 120
  EXPECT_DOUBLE_EQ(LostWaitFor(ParseSchedule("pause world @cycle 1 for 20s", "t"), t), 120);
  EXPECT_DOUBLE_EQ(LostWaitFor(ParseSchedule("pause supervisor @cycle 1 for 300s", "t"), t),
                   300 - 15 + kLostWaitMarginS);
  EXPECT_DOUBLE_EQ(LostWaitFor(ParseSchedule("pause agent-1 @cycle 1 for 300s", "t"), t), 120);
}

}  // namespace
}  // namespace bioforage::faults
