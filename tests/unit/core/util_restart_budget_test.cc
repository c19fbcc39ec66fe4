// RestartBudget: the launcher's rule for restarting a process that died unasked (a limit per
// sliding window, a back-off that doubles).
#include <gtest/gtest.h>

#include "core/util/restart_budget.h"

namespace bioforage {
namespace {

TEST(RestartBudgetTest, BackOffDoublesFromTheFirstDelayUpToTheCap) {
  RestartBudget b({.limit = 10, .window_s = 100, .first_delay_s = 0.2, .max_delay_s = 1.0});
  EXPECT_DOUBLE_EQ(*b.OnCrash(0), 0.2);
  EXPECT_DOUBLE_EQ(*b.OnCrash(1), 0.4);
  EXPECT_DOUBLE_EQ(*b.OnCrash(2), 0.8);
  EXPECT_DOUBLE_EQ(*b.OnCrash(3), 1.0);
  EXPECT_DOUBLE_EQ(*b.OnCrash(4), 1.0);
  EXPECT_EQ(b.crashes_in_window(), 5);
}

TEST(RestartBudgetTest, TheCrashPastTheLimitWithinTheWindowSpendsTheBudget) {
  RestartBudget b({.limit = 3, .window_s = 10});
  EXPECT_TRUE(b.OnCrash(0));
  EXPECT_TRUE(b.OnCrash(1));
  EXPECT_TRUE(b.OnCrash(2));
  EXPECT_FALSE(b.OnCrash(3));
  EXPECT_EQ(b.crashes_in_window(), 4);
}

TEST(RestartBudgetTest, CrashesOlderThanTheWindowNoLongerCountNorDelay) {
  RestartBudget b({.limit = 2, .window_s = 10, .first_delay_s = 0.2});
  EXPECT_TRUE(b.OnCrash(0));
  EXPECT_TRUE(b.OnCrash(5));
  // The crash at 0 is out of the window at 10.5: two in it, within the limit, and the back-off
  // counts only those.
  const std::optional<double> d = b.OnCrash(10.5);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(*d, 0.4);
  EXPECT_EQ(b.crashes_in_window(), 2);
  // Long after, a crash is a first one again.
  EXPECT_DOUBLE_EQ(*b.OnCrash(100), 0.2);
}

}  // namespace
}  // namespace bioforage
