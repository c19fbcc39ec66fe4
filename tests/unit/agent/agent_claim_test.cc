// Two agents with one id: the claim text round-trips, the later claim yields, other ids and
// other participants' USER_DATA do not count.
#include "agent/agent_claim.h"

#include <gtest/gtest.h>

namespace bioforage::agent {
namespace {

AgentClaim Claim(int id, const std::string& host, long pid, double since) {
  AgentClaim c;
  c.id = id;
  c.host = host;
  c.pid = pid;
  c.since_s = since;
  return c;
}

TEST(AgentClaimTest, TheTextRoundTripsAndOthersAreNotClaims) {
  const AgentClaim c = Claim(2, "hostB", 4711, 1765929600.125);
  EXPECT_EQ(c.ToText(), "bioforage-agent id=2 host=hostB pid=4711 since=1765929600.125");
  const std::optional<AgentClaim> back = AgentClaim::Parse(c.ToText());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->id, 2);
  EXPECT_EQ(back->host, "hostB");
  EXPECT_EQ(back->pid, 4711);
  EXPECT_DOUBLE_EQ(back->since_s, 1765929600.125);
  EXPECT_EQ(c.Describe(), "host hostB, pid 4711");
  EXPECT_FALSE(AgentClaim::Parse("").has_value());
  EXPECT_FALSE(AgentClaim::Parse("bioforage-world").has_value());
  EXPECT_FALSE(AgentClaim::Parse("bioforage-agent id=x host=a pid=1 since=2").has_value());
  EXPECT_FALSE(AgentClaim::Parse("bioforage-agent id=1").has_value());
}

TEST(AgentClaimTest, TheLaterAgentYieldsAndTheFirstKeepsItsRobot) {
  const AgentClaim first = Claim(2, "hostB", 10, 100.0);
  const AgentClaim second = Claim(2, "hostC", 5, 101.5);
  EXPECT_TRUE(YieldsTo(second, first));
  EXPECT_FALSE(YieldsTo(first, second));
  EXPECT_FALSE(YieldsTo(Claim(3, "hostC", 5, 101.5), first));  // another robot
  // Same start: host, then pid decide, the same way on both sides.
  EXPECT_TRUE(YieldsTo(Claim(2, "b", 1, 5.0), Claim(2, "a", 9, 5.0)));
  EXPECT_FALSE(YieldsTo(Claim(2, "a", 9, 5.0), Claim(2, "b", 1, 5.0)));

  const std::vector<std::string> seen_by_second = {"bioforage-world", first.ToText(),
                                                   Claim(1, "hostB", 11, 50.0).ToText()};
  const std::optional<AgentClaim> holder = Holder(second, seen_by_second);
  ASSERT_TRUE(holder.has_value());
  EXPECT_EQ(holder->host, "hostB");
  EXPECT_TRUE(Refused(second, seen_by_second).empty());

  const std::vector<AgentClaim> refused = Refused(first, {second.ToText()});
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].host, "hostC");
  EXPECT_FALSE(Holder(first, {second.ToText()}).has_value());
}

TEST(AgentClaimTest, TheLaterAgentWaitsThenIsRefusedUnlessTheHolderGoesFirst) {
  const AgentClaim first = Claim(2, "hostB", 10, 100.0);
  ClaimWatch second(Claim(2, "hostC", 5, 101.5), 4.0);
  EXPECT_EQ(second.Check({}, 0.0), ClaimWatch::Verdict::kFree);
  EXPECT_EQ(second.Check({first.ToText()}, 1.0), ClaimWatch::Verdict::kWait);
  EXPECT_EQ(second.holder().host, "hostB");
  EXPECT_EQ(second.Check({first.ToText()}, 4.9), ClaimWatch::Verdict::kWait);
  EXPECT_EQ(second.Check({first.ToText()}, 5.1), ClaimWatch::Verdict::kRefused);
  // A killed agent's participant that goes at its lease: the restarted one is not refused.
  ClaimWatch restarted(Claim(2, "hostB", 11, 101.0), 4.0);
  EXPECT_EQ(restarted.Check({first.ToText()}, 0.0), ClaimWatch::Verdict::kWait);
  EXPECT_EQ(restarted.Check({}, 3.0), ClaimWatch::Verdict::kFree);
  // A holder known to have ended (no such process on this host) does not count.
  ClaimWatch quick(Claim(2, "hostB", 12, 101.0), 4.0);
  EXPECT_EQ(quick.Check({first.ToText()}, 0.0, [](const AgentClaim& c) { return c.pid == 10; }),
            ClaimWatch::Verdict::kFree);
  // The holder hears of the refused one once.
  ClaimWatch holder(first, 4.0);
  EXPECT_EQ(holder.Check({Claim(2, "hostC", 5, 101.5).ToText()}, 1.0), ClaimWatch::Verdict::kFree);
  ASSERT_EQ(holder.TakeNewlyRefused().size(), 1u);
  holder.Check({Claim(2, "hostC", 5, 101.5).ToText()}, 2.0);
  EXPECT_TRUE(holder.TakeNewlyRefused().empty());
}

}  // namespace
}  // namespace bioforage::agent
