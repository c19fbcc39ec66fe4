// The report's statistics (app/report/stats.h): the bootstrap intervals are deterministic and
// cover what they should; a series settles where its running median enters the band for good.
#include <gtest/gtest.h>

#include <cmath>

#include "app/report/stats.h"

namespace bioforage::report {
namespace {

TEST(Bootstrap, TheSameDataGiveTheSameInterval) {
  const std::vector<double> v = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3};
  const Interval a = Bootstrap(v, MeanOf), b = Bootstrap(v, MeanOf);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_DOUBLE_EQ(a.estimate, 3.9);
  EXPECT_LT(a.lo, a.estimate);
  EXPECT_GT(a.hi, a.estimate);
  EXPECT_GE(a.lo, 1.0);
  EXPECT_LE(a.hi, 9.0);
}

TEST(Bootstrap, AConstantHasNoSpread) {
  const Interval i = Bootstrap({2, 2, 2}, MedianOf);
  EXPECT_EQ(i.lo, 2);
  EXPECT_EQ(i.hi, 2);
  EXPECT_EQ(WithInterval(i, 1), "2.0");
  EXPECT_EQ(WithInterval(Bootstrap({}, MeanOf), 1), "n/a");
}

TEST(Bootstrap, SharesAndDifferences) {
  const Interval share = ShareInterval(58, 60);
  EXPECT_NEAR(share.estimate, 58.0 / 60, 1e-12);
  EXPECT_GT(share.lo, 0.85);
  EXPECT_EQ(share.hi, 1.0);
  EXPECT_EQ(WithInterval(ShareInterval(1, 2), 1), "0.5 [0.0, 1.0]");
  // b - a: two groups 10 apart with a spread of 1 each.
  const Interval d = DifferenceInterval({0, 1, 2, 1, 0, 2}, {10, 11, 12, 11, 10, 12}, MeanOf);
  EXPECT_DOUBLE_EQ(d.estimate, 10.0);
  EXPECT_TRUE(d.Above(8.0));
  EXPECT_TRUE(d.Below(12.0));
  const Interval r = RatioInterval({40, 40}, {30, 30}, MedianOf);
  EXPECT_DOUBLE_EQ(r.estimate, 4.0 / 3);
  EXPECT_TRUE(r.Contains(4.0 / 3));
  EXPECT_TRUE(std::isnan(RatioInterval({1}, {}, MeanOf).estimate));
}

TEST(Bootstrap, ClusterResamplesWholeGroups) {
  const std::vector<double> group_mean = {1, 2, 3, 4};
  const Interval i = ClusterBootstrap(4, [&](const std::vector<size_t>& pick) {
    double s = 0;
    for (size_t g : pick) s += group_mean[g];
    return s / pick.size();
  });
  EXPECT_DOUBLE_EQ(i.estimate, 2.5);
  EXPECT_GE(i.lo, 1.0);
  EXPECT_LE(i.hi, 4.0);
  EXPECT_LT(i.lo, i.hi);
}

TEST(SettledAt, WhereTheRunningMedianStaysInTheBand) {
  std::vector<double> s(100, 60.0);
  for (size_t k = 50; k < 100; ++k) s[k] = 20.0;  // Rw 51 on: 20 s
  // The median of 10 is 20 once six of them are: the window ending at Rw 56.
  EXPECT_EQ(SettledAt(s, 10, 0.2), 56);
  // A spike later that moves no running median out of the band changes nothing.
  s[80] = 100.0;
  EXPECT_EQ(SettledAt(s, 10, 0.2), 56);
  // Leaving the band for six Rw late on (Rw 71-76) moves the settling after it: the first
  // window after them with at most four values off 20 s (Rw 74-76 and the spike at Rw 81)
  // ends at Rw 83.
  for (size_t k = 70; k < 76; ++k) s[k] = 60.0;
  EXPECT_EQ(SettledAt(s, 10, 0.2), 83);
  EXPECT_EQ(SettledAt(std::vector<double>(100, 5.0), 10, 0.2), 10);
  EXPECT_EQ(SettledAt({1, 2}, 10, 0.2), -1);
  // The late level is the late mean (metrics::EarlyLateOf), not a median: one Rw of 200 s among
  // the last ten lifts it to 38 s, out of the band of every running median (20 s).
  std::vector<double> spiked(100, 20.0);
  spiked[95] = 200.0;
  EXPECT_EQ(SettledAt(spiked, 10, 0.2), 101);
}

}  // namespace
}  // namespace bioforage::report
