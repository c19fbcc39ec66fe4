// The one exit-status decoder (process/child.h), on wait statuses built by hand: no fork.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>

#include "core/exit_codes.h"
#include "process/child.h"

namespace bioforage {
namespace {

TEST(ChildStatusTest, NormalExitGivesTheCode) {
  EXPECT_EQ(ExitCodeFromStatus(W_EXITCODE(0, 0)), kExitOk);
  EXPECT_EQ(ExitCodeFromStatus(W_EXITCODE(1, 0)), kExitFailure);
  EXPECT_EQ(ExitCodeFromStatus(W_EXITCODE(3, 0)), kExitMaxSimTime);
  EXPECT_EQ(ExitCodeFromStatus(W_EXITCODE(255, 0)), 255);
  EXPECT_EQ(DescribeStatus(W_EXITCODE(0, 0)), "exit 0");
  EXPECT_EQ(DescribeStatus(W_EXITCODE(1, 0)), "exit 1");
}

TEST(ChildStatusTest, SignalGives128PlusTheSignal) {
  EXPECT_EQ(ExitCodeFromStatus(W_EXITCODE(0, SIGINT)), kExitSigint);
  EXPECT_EQ(ExitCodeFromStatus(W_EXITCODE(0, SIGTERM)), kExitSigterm);
  EXPECT_EQ(ExitCodeFromStatus(W_EXITCODE(0, SIGKILL)), 137);
  EXPECT_EQ(DescribeStatus(W_EXITCODE(0, SIGKILL)), "killed by signal 9");
  EXPECT_EQ(DescribeStatus(W_EXITCODE(0, SIGSEGV) | WCOREFLAG),
            "killed by signal 11 (core dumped)");
}

TEST(ChildStatusTest, AStoppedStatusIsAFailure) {
  const int stopped = W_STOPCODE(SIGSTOP);
  EXPECT_EQ(ExitCodeFromStatus(stopped), kExitFailure);
  EXPECT_NE(DescribeStatus(stopped).find("wait status"), std::string::npos);
}

}  // namespace
}  // namespace bioforage
