// The child-process helper (process/child.h) on real processes: fork/exec, the log, the own
// process group, waiting on pidfds, and the RAII reaping that leaves nothing behind.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <stdexcept>

#include "core/exit_codes.h"
#include "core/util/clock.h"
#include "process/child.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

bool Alive(pid_t pid) { return kill(pid, 0) == 0; }

TEST(ProcessChildTest, ExitCodesAndTheLog) {
  testing::ScratchDir dir("child");
  const std::string log = dir.path() + "/out.log";
  Child ok = Child::Spawn({"/bin/true"});
  ASSERT_TRUE(ok.Wait(seconds(30)));
  EXPECT_EQ(ok.exit_code(), kExitOk);
  ChildOptions truncate;
  truncate.log = log;
  truncate.truncate_log = true;
  Child fails = Child::Spawn({"sh", "-c", "echo to-stdout; echo to-stderr >&2; exit 3"}, truncate);
  ASSERT_TRUE(fails.Wait(seconds(30)));
  EXPECT_EQ(fails.exit_code(), 3);
  EXPECT_EQ(DescribeStatus(fails.status()), "exit 3");
  EXPECT_EQ(testing::ReadFile(log), "to-stdout\nto-stderr\n");
  // Append is the default.
  ChildOptions append;
  append.log = log;
  Child more = Child::Spawn({"sh", "-c", "echo again"}, append);
  ASSERT_TRUE(more.Wait(seconds(30)));
  EXPECT_EQ(testing::ReadFile(log), "to-stdout\nto-stderr\nagain\n");
}

TEST(ProcessChildTest, ExtraEnvironmentAndOwnGroup) {
  testing::ScratchDir dir("child");
  const std::string log = dir.path() + "/env.log";
  ChildOptions options;
  options.log = log;
  options.env = {{"BIOFORAGE_TEST_VALUE", "forty-two"}};
  Child c = Child::Spawn(
      {"sh", "-c", "echo \"$BIOFORAGE_TEST_VALUE $(cut -d' ' -f5 /proc/$$/stat)\""}, options);
  ASSERT_TRUE(c.Wait(seconds(30)));
  EXPECT_EQ(testing::ReadFile(log), "forty-two " + std::to_string(c.pid()) + "\n");
}

TEST(ProcessChildTest, AProgramThatCannotStartThrowsWithItsName) {
  try {
    Child::Spawn({"/no/such/program", "--x"});
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/program"), std::string::npos) << e.what();
  }
}

TEST(ProcessChildTest, WaitTimesOutThenSignalEndsIt) {
  Child c = Child::Spawn({"sleep", "300"});
  const double start = NowSeconds();
  EXPECT_FALSE(c.Wait(milliseconds(200)));
  EXPECT_GE(NowSeconds() - start, 0.19);
  EXPECT_TRUE(c.Running());
  c.Signal(SIGTERM);
  ASSERT_TRUE(c.Wait(seconds(30)));
  EXPECT_EQ(c.exit_code(), kExitSigterm);
  EXPECT_EQ(DescribeStatus(c.status()), "killed by signal 15");
  // Stop on one that ignores SIGTERM escalates to SIGKILL after the grace.
  testing::ScratchDir dir("child");
  const std::string log = dir.path() + "/stubborn.log";
  Child stubborn =
      testing::Start({"/bin/sh", "-c", "trap '' TERM; echo ready; exec sleep 300"}, log);
  ASSERT_TRUE(testing::WaitForText(log, "ready", 30, &stubborn));
  EXPECT_EQ(ExitCodeFromStatus(stubborn.Stop(milliseconds(300))), 137);
}

TEST(ProcessChildTest, TheDestructorKillsTheWholeGroup) {
  testing::ScratchDir dir("child");
  const std::string pids = dir.path() + "/pids";
  pid_t leader = 0;
  pid_t grandchild = 0;
  int grandchild_fd = -1;
  {
    Child c = Child::Spawn({"sh", "-c", "sleep 300 & echo $! > " + pids + "; wait"});
    leader = c.pid();
    const double start = NowSeconds();
    while (testing::ReadFile(pids).empty()) {  // a state: the file the shell writes
      ASSERT_LT(NowSeconds() - start, 30.0);
      ASSERT_FALSE(c.Wait(milliseconds(10)));
    }
    grandchild = std::stoi(testing::ReadFile(pids));
    grandchild_fd = static_cast<int>(syscall(SYS_pidfd_open, grandchild, 0));
    ASSERT_GE(grandchild_fd, 0);
  }
  EXPECT_FALSE(Alive(leader));
  // The grandchild went with its group: its pidfd turns readable when it has ended.
  pollfd p = {grandchild_fd, POLLIN, 0};
  EXPECT_EQ(poll(&p, 1, 30000), 1) << "pid " << grandchild << " survived its group";
  close(grandchild_fd);
}

TEST(ProcessChildTest, AGroupReportsEachChildOnceInTheOrderTheyEnd) {
  ChildGroup group;
  group.Add("slow", Child::Spawn({"sleep", "300"}));
  group.Add("fast", Child::Spawn({"sh", "-c", "exit 4"}));
  group.Add("second", Child::Spawn({"sh", "-c", "exit 5"}));
  std::vector<int> ended;
  for (int i = 0; i < 2; ++i) {
    const int k = group.WaitAny(seconds(30));
    ASSERT_GE(k, 0);
    ended.push_back(k);
  }
  std::sort(ended.begin(), ended.end());
  EXPECT_EQ(ended, (std::vector<int>{1, 2}));
  EXPECT_EQ(group.at(1).exit_code(), 4);
  EXPECT_EQ(group.at(2).exit_code(), 5);
  EXPECT_EQ(group.name(0), "slow");
  EXPECT_EQ(group.WaitAny(milliseconds(100)), -1);  // the slow one still runs
  EXPECT_FALSE(group.WaitAll(milliseconds(100)));
  group.StopAll(seconds(5));
  EXPECT_EQ(group.at(0).exit_code(), kExitSigterm);
  EXPECT_EQ(group.WaitAny(milliseconds(0)), -1);  // nothing left to end
}

}  // namespace
}  // namespace bioforage
