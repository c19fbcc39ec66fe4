// Domain locks (process/domain_lock.h) within one process: flock(2) on files opened twice
// conflicts as between processes, so no fork is needed. Lock files go to a scratch prefix.
#include "process/domain_lock.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

class DomainLockTest : public ::testing::Test {
 protected:
  DomainLockTest() : dir_("domain-lock") { options_.prefix = dir_.path() + "/domain-"; }
  testing::ScratchDir dir_;
  DomainLockOptions options_;
};

TEST_F(DomainLockTest, TakeFreeNeverGivesAHeldDomain) {
  std::vector<DomainLock> held;
  std::set<int> domains;
  for (int i = 0; i < 5; ++i) {
    held.push_back(DomainLock::TakeFree(10, 14, options_));
    EXPECT_EQ(held.back().count(), 1);
    domains.insert(held.back().first());
  }
  EXPECT_EQ(domains, (std::set<int>{10, 11, 12, 13, 14}));
  EXPECT_THROW(DomainLock::TakeFree(10, 14, options_), std::runtime_error);
  const int freed = held[2].first();
  held.erase(held.begin() + 2);  // releasing one frees exactly that one
  EXPECT_EQ(DomainLock::TakeFree(10, 14, options_).first(), freed);
}

TEST_F(DomainLockTest, TakeConsecutiveSkipsAHeldDomain) {
  const auto middle = DomainLock::TryTake(22, 1, options_);
  ASSERT_TRUE(middle.has_value());
  // In 20..25 with 22 held, three consecutive can only be 23..25.
  const DomainLock three = DomainLock::TakeConsecutive(3, 20, 25, options_);
  EXPECT_EQ(three.first(), 23);
  EXPECT_EQ(three.count(), 3);
  // Then only 20..21 is left for two; after that, nothing.
  const DomainLock two = DomainLock::TakeConsecutive(2, 20, 25, options_);
  EXPECT_EQ(two.first(), 20);
  EXPECT_THROW(DomainLock::TakeFree(20, 25, options_), std::runtime_error);
  EXPECT_THROW(DomainLock::TakeConsecutive(7, 20, 25, options_), std::invalid_argument);
}

TEST_F(DomainLockTest, TryTakeSaysWhichDomainIsTakenAndHonoursStop) {
  const auto held = DomainLock::TryTake(31, 1, options_);
  ASSERT_TRUE(held.has_value());
  int taken = -1;
  int asked = 0;
  options_.wait_s = 60.0;
  options_.stop = [&] { return ++asked >= 2; };  // gives up on the second check, not in 60 s
  EXPECT_FALSE(DomainLock::TryTake(30, 3, options_, &taken).has_value());
  EXPECT_EQ(taken, 31);
  EXPECT_EQ(asked, 2);
  // The failed attempt released what it had taken: 30 is free.
  options_.stop = nullptr;
  options_.wait_s = 0;
  EXPECT_TRUE(DomainLock::TryTake(30, 1, options_).has_value());
}

TEST_F(DomainLockTest, TheLockGoesWithTheObject) {
  {
    auto a = DomainLock::TryTake(40, 2, options_);
    ASSERT_TRUE(a.has_value());
    EXPECT_FALSE(DomainLock::TryTake(41, 1, options_).has_value());
    DomainLock moved = std::move(*a);
    EXPECT_EQ(moved.first(), 40);
    EXPECT_FALSE(DomainLock::TryTake(41, 1, options_).has_value());
  }
  EXPECT_TRUE(DomainLock::TryTake(40, 2, options_).has_value());
  EXPECT_EQ(DomainLock::LockPath("/tmp/x-", 7), "/tmp/x-7.lock");
}

}  // namespace
}  // namespace bioforage
