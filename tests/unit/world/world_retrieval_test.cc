// RetrievalRule: which robots on the active disc may retrieve it (config.retrieval.rule), and
// which one does.
#include <gtest/gtest.h>

#include <vector>

#include "world/retrieval.h"

namespace bioforage::world {
namespace {

using Rule = config::Retrieval;

TEST(RetrievalRuleTest, NearestAllowedRobotFirstTiesByLowerId) {
  RetrievalRule rule(Rule::RETRIEVAL_ON_DISC, 4);
  rule.Activate({false, false, false, false});
  EXPECT_EQ(rule.Retrievers({{3, 0.10}, {1, 0.05}, {2, 0.10}}), (std::vector<int>{1, 2, 3}));
  // A robot that may not retrieve at all (its agent gone) is left out.
  EXPECT_EQ(rule.Retrievers({{3, 0.10}, {1, 0.05, false}}), (std::vector<int>{3}));
  EXPECT_TRUE(rule.Retrievers({}).empty());
}

TEST(RetrievalRuleTest, OnDiscRetrievesAtOnceEvenIfItStoodThere) {
  RetrievalRule rule(Rule::RETRIEVAL_ON_DISC, 2);
  rule.Activate({true, false});  // robot 0 stands on the disc as it becomes active
  EXPECT_EQ(rule.Retrievers({{0, 0.02}}), (std::vector<int>{0}));
  rule.Retrieved(0);
  EXPECT_TRUE(rule.armed(0));  // and again, if the same target is activated again
}

TEST(RetrievalRuleTest, EnterMakesARobotOnTheDiscLeaveAndComeBack) {
  RetrievalRule rule(Rule::RETRIEVAL_ENTER, 2);
  rule.Activate({true, false});
  EXPECT_FALSE(rule.armed(0));
  EXPECT_TRUE(rule.armed(1));
  // Robot 0 still on the disc: it cannot retrieve it; robot 1 entering can, though further out.
  EXPECT_EQ(rule.Retrievers({{0, 0.01}, {1, 0.08}}), (std::vector<int>{1}));
  rule.Update({true, false});
  EXPECT_TRUE(rule.Retrievers({{0, 0.01}}).empty());
  // Off the disc for one tick, back on it: it retrieves.
  rule.Update({false, false});
  EXPECT_TRUE(rule.armed(0));
  rule.Update({true, false});
  EXPECT_EQ(rule.Retrievers({{0, 0.01}}), (std::vector<int>{0}));
  // Having retrieved it, it must leave again (the same target activated again).
  rule.Retrieved(0);
  EXPECT_TRUE(rule.Retrievers({{0, 0.01}}).empty());
  // A new activation decides afresh from who is on the new disc.
  rule.Activate({false, true});
  EXPECT_TRUE(rule.armed(0));
  EXPECT_FALSE(rule.armed(1));
}

TEST(RetrievalRuleTest, OutOfRangeRobotsAreNeverArmed) {
  RetrievalRule rule(Rule::RETRIEVAL_ENTER, 1);
  EXPECT_FALSE(rule.armed(-1));
  EXPECT_FALSE(rule.armed(1));
  rule.Retrieved(5);  // ignored
  EXPECT_TRUE(rule.Retrievers({{4, 0.0}}).empty());
}

}  // namespace
}  // namespace bioforage::world
