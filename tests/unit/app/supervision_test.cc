// The supervising launcher's rules (app/cli/supervision.h), without processes: what counts as a
// crash, the back-off and the budget per process with their rows, the summary of a run the
// launcher ended, and which folders --resume takes up.
#include "app/cli/supervision.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <string>

#include "core/config.h"
#include "core/exit_codes.h"
#include "core/util/atomic_file.h"
#include "process/flags.h"
#include "tests/util/test_util.h"

namespace bioforage::cli {
namespace {

using testing::CountLines;
using testing::ReadFile;
using testing::ScratchDir;

TEST(SupervisionTest, ASignalOrAFailureIsACrashButDoneBadInputStalledAndWriteFailedAreNot) {
  EXPECT_TRUE(CrashRestarts::IsCrash(W_EXITCODE(0, SIGKILL)));
  EXPECT_TRUE(CrashRestarts::IsCrash(W_EXITCODE(0, SIGSEGV) | WCOREFLAG));
  EXPECT_TRUE(CrashRestarts::IsCrash(W_EXITCODE(kExitFailure, 0)));
  EXPECT_TRUE(CrashRestarts::IsCrash(W_EXITCODE(127, 0)));
  EXPECT_FALSE(CrashRestarts::IsCrash(W_EXITCODE(kExitOk, 0)));
  EXPECT_FALSE(CrashRestarts::IsCrash(W_EXITCODE(kExitBadInput, 0)));
  EXPECT_FALSE(CrashRestarts::IsCrash(W_EXITCODE(kExitStalled, 0)));
  EXPECT_FALSE(CrashRestarts::IsCrash(W_EXITCODE(kExitWriteFailed, 0)));
}

TEST(SupervisionTest, EachProcessHasItsOwnBudgetAndEachCrashItsRow) {
  ScratchDir dir("supervision");
  const config::Experiment cfg = DefaultExperiment();
  std::unique_ptr<FaultExecutor> faults =
      FaultExecutor::FromFlags(FaultFlags{}, cfg, dir.path(), 0, /*restarts=*/true);
  ASSERT_NE(faults, nullptr);
  RestartFlags flags;
  flags.limit = 2;
  flags.window_s = 100;
  CrashRestarts crashes(flags);
  EXPECT_TRUE(crashes.OnCrash(*faults, "world", "killed by signal 9", 3, 700, 10.0, dir.path()));
  EXPECT_DOUBLE_EQ(crashes.delay_s("world"), 0.2);
  EXPECT_TRUE(crashes.TakeDue(10.1).empty());
  EXPECT_EQ(crashes.TakeDue(10.2), std::vector<std::string>{"world"});
  EXPECT_TRUE(crashes.TakeDue(50).empty());  // taken once
  EXPECT_TRUE(crashes.OnCrash(*faults, "agent-1", "exit 1", 3, 720, 11.0, dir.path()));
  EXPECT_TRUE(crashes.OnCrash(*faults, "world", "killed by signal 9", 4, 900, 12.0, dir.path()));
  EXPECT_DOUBLE_EQ(crashes.delay_s("world"), 0.4);
  EXPECT_FALSE(crashes.OnCrash(*faults, "world", "killed by signal 11", 4, 950, 13.0, dir.path()));
  EXPECT_EQ(crashes.Exhausted("world", "killed by signal 11"),
            "world crashed 3 times within 100 s (last: killed by signal 11); the restart budget "
            "is 2");
  const std::string events = ReadFile(dir.path() + "/events.csv");
  EXPECT_EQ(CountLines(events, "crash:world,"), 3) << events;
  EXPECT_EQ(CountLines(events, "crash:agent-1,3,720,"), 1) << events;
}

TEST(SupervisionTest, ARunTheLauncherEndedSaysHowInItsSummary) {
  ScratchDir dir("supervision");
  WriteFileAtomically(dir.path() + "/summary.json",
                      R"({"cycles_completed": 2, "finished": false, "end_reason": "running"})");
  MarkRunEnded(dir.path(), metrics::RunStatus::kCrashed, "world crashed 6 times");
  const nlohmann::json s = testing::ReadJson(dir.path() + "/summary.json");
  EXPECT_TRUE(s.at("finished").get<bool>());
  EXPECT_EQ(s.at("end_reason"), "crashed");
  EXPECT_EQ(s.at("end_detail"), "world crashed 6 times");
  EXPECT_EQ(s.at("cycles_completed"), 2);  // no record: the summary's own count stays
}

TEST(SupervisionTest, ResumeTakesOnlyAFolderWithARunThatHasNotEnded) {
  ScratchDir dir("supervision");
  const std::string d = dir.path();
  auto refusal = [&](bool others) {
    try {
      ResumedExperiment(d, others);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal(false).find("no config.textproto"), std::string::npos) << refusal(false);
  testing::WriteFile(d + "/config.textproto", DefaultExperimentText());
  EXPECT_NE(refusal(false).find("no run.pb"), std::string::npos) << refusal(false);
  testing::WriteFile(d + "/run.pb", "");
  EXPECT_NE(refusal(true).find("as it was started"), std::string::npos) << refusal(true);
  testing::WriteFile(d + "/summary.json",
                     R"({"cycles_completed": 5, "finished": true, "end_reason": "cycles done"})");
  EXPECT_NE(refusal(false).find("the run is over (cycles done, 5 Rw cycles)"), std::string::npos)
      << refusal(false);
  testing::WriteFile(
      d + "/summary.json",
      R"({"cycles_completed": 3, "finished": true, "end_reason": "launcher killed"})");
  EXPECT_EQ(refusal(false), "");
  EXPECT_EQ(ResumedExperiment(d, false).robots(), DefaultExperiment().robots());
}

}  // namespace
}  // namespace bioforage::cli
