// PeerWatch (the one "peer gone" rule of every node) and RepeatSummary (Cyclone's repeated
// warnings summarised).
#include <gtest/gtest.h>

#include "core/util/peer_watch.h"
#include "core/util/repeat_summary.h"

namespace bioforage {
namespace {

TEST(PeerWatchTest, StartupTimeoutUntilHeardThenPeerTimeout) {
  PeerWatch w(/*startup_timeout_s=*/60, /*peer_timeout_s=*/15, /*now_s=*/100);
  EXPECT_FALSE(w.heard());
  EXPECT_FALSE(w.Gone(159));
  EXPECT_TRUE(w.Gone(161));
  w.Heard(120);
  EXPECT_TRUE(w.heard());
  EXPECT_DOUBLE_EQ(w.limit_s(), 15);
  EXPECT_FALSE(w.Gone(134));
  EXPECT_TRUE(w.Gone(136));
  EXPECT_DOUBLE_EQ(w.silent_s(136), 16);
}

TEST(PeerWatchTest, LostAfterPeerTimeoutGoneAfterTheLostWaitAndBackWhenHeard) {
  PeerWatch w(/*startup_timeout_s=*/60, /*peer_timeout_s=*/15, /*now_s=*/0, /*lost_wait_s=*/30);
  w.Heard(10);
  EXPECT_FALSE(w.TakeLost(24));
  EXPECT_TRUE(w.Lost(26));
  EXPECT_TRUE(w.TakeLost(26));
  EXPECT_FALSE(w.TakeLost(27));  // once
  EXPECT_FALSE(w.Gone(54));      // 15 + 30 s
  EXPECT_TRUE(w.Gone(56));
  EXPECT_TRUE(w.Heard(50));  // it was lost: back
  EXPECT_FALSE(w.Heard(51));
  EXPECT_FALSE(w.Lost(60));
}

TEST(PeerWatchTest, TheWatchersOwnSleepIsNotThePeersSilence) {
  SleepWatch clock(0);
  EXPECT_DOUBLE_EQ(clock.Look(0.1), 0.0);
  EXPECT_DOUBLE_EQ(clock.Look(1.9), 0.0);  // a slow wait, not a sleep
  EXPECT_DOUBLE_EQ(clock.Look(21.9), 20.0);
  PeerWatch w(60, 15, 0);
  w.Heard(1.9);
  w.Excuse(20.0);  // asleep from 1.9 to 21.9: silent only since 21.9
  EXPECT_NEAR(w.silent_s(22.0), 0.1, 1e-9);
  EXPECT_FALSE(w.Lost(30));
  EXPECT_TRUE(w.Lost(37));
}

TEST(RepeatSummaryTest, MessagesOfAKindAreCountedAndSummarisedOncePerWindow) {
  RepeatSummary s(1.0);
  const std::string a = "ddsi_udp_conn_write to udp/127.0.0.1:7413 failed with retcode -1";
  const std::string b = "ddsi_udp_conn_write to udp/127.0.0.1:7415 failed with retcode -1";
  EXPECT_EQ(RepeatSummary::Kind(a), RepeatSummary::Kind(b));
  EXPECT_EQ(s.Add(a, 10.0), (std::vector<std::string>{a}));
  for (int i = 0; i < 300; ++i) EXPECT_TRUE(s.Add(i % 2 ? a : b, 10.0 + i * 0.003).empty());
  // A different kind passes at once.
  EXPECT_EQ(s.Add("lease expired\n", 10.95), (std::vector<std::string>{"lease expired"}));
  // The window has ended: one line with the count, and this message is counted in the next.
  const std::vector<std::string> lines = s.Add(a, 11.0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], a + " (repeated 300 times in 1.0 s)");
  EXPECT_EQ(s.Flush(11.5), (std::vector<std::string>{a + " (repeated 1 times in 0.5 s)"}));
  EXPECT_TRUE(s.Flush(12.0).empty());
  // After a quiet window the next one is passed on again.
  EXPECT_EQ(s.Add(b, 20.0), (std::vector<std::string>{b}));
}

}  // namespace
}  // namespace bioforage
