// The supervising launcher (docs/faults.md, "Unplanned crashes"): processes killed from outside
// the launcher (kill -9 of their pid) are started again from what they saved and the run
// completes with every Rw counted once; a process that keeps crashing ends the run with a
// truthful status; --no-restart keeps the launcher of before; a killed launcher's run goes on
// with --resume; credentials DDS Security refuses end the run at start with exit 2. Each test
// owns its launcher (process/child.h), runs on its own DDS domain and waits for states (rows of
// events.csv, pids in processes.txt, exits) with deadlines.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::CountLines;
using testing::ReadFile;
using testing::ScratchDir;
using testing::WaitUntil;

// True while `pid` runs (not a zombie: an orphan's parent may be slow to reap it).
bool Alive(pid_t pid) {
  const std::string stat = ReadFile("/proc/" + std::to_string(pid) + "/stat");
  const size_t paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
}

// A launcher of `args` into dir/out, on its own domain.
struct Launched {
  explicit Launched(const ScratchDir& dir, const std::string& args, const std::string& name = "run")
      : out(dir.path() + "/out"), log(dir.path() + "/" + name + ".log") {
    std::vector<std::string> argv = {BinDir() + "/bioforage", "run"};
    std::string word;
    const bool resume = args.find("--resume") != std::string::npos;
    for (std::istringstream in(args + " --quiet --no-pictures --domain " +
                               std::to_string(testing::UniqueDomain()));
         in >> word;) {
      argv.push_back(word);
    }
    // A resumed run goes on with the run's own config and folder.
    if (!resume) argv.insert(argv.end(), {"--max-sim-time", "3000", "--out", out});
    child = testing::Start(argv, log);
  }
  int Rw() const { return CountLines(ReadFile(out + "/events.csv"), "rw,"); }
  int Rows(const std::string& kind) const {
    return CountLines(ReadFile(out + "/events.csv"), kind + ",");
  }
  // The pid of `name` in processes.txt (0 if none yet).
  pid_t Pid(const std::string& name) const {
    std::ifstream in(out + "/processes.txt");
    std::string n;
    long pid = 0;
    while (in >> n >> pid) {
      if (n == name) return static_cast<pid_t>(pid);
    }
    return 0;
  }
  // Waits for `rw` Rw rows, then kill -9 of `name`'s pid (not its group: one process dies).
  void KillAfter(int rw, const std::string& name) {
    ASSERT_TRUE(WaitUntil([&] { return Rw() >= rw; }, 240, &child)) << ReadFile(log);
    const pid_t pid = Pid(name);
    ASSERT_GT(pid, 0) << ReadFile(out + "/processes.txt");
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    ASSERT_TRUE(WaitUntil([&] { return Rows("crash:" + name) > crashes[name]; }, 60, &child))
        << ReadFile(log);
    ++crashes[name];
  }
  int Exit() {
    EXPECT_TRUE(child.Wait(std::chrono::seconds(400))) << ReadFile(log);
    return child.exit_code();
  }
  nlohmann::json Summary() const { return testing::ReadJson(out + "/summary.json"); }
  // The record's Rw cycles, in order.
  std::vector<int> RecordCycles() const {
    std::vector<int> cycles;
    ReadRecord(out + "/run.pb", [&](const record::RecordEntry& e) {
      if (e.has_cycle()) cycles.push_back(e.cycle().cycle());
    });
    return cycles;
  }
  // Every Rw 1..n once, in order: in the record, in events.csv and in summary.json.
  void ExpectEveryRwOnce(int n) const {
    std::vector<int> want;
    for (int k = 1; k <= n; ++k) want.push_back(k);
    EXPECT_EQ(RecordCycles(), want);
    EXPECT_EQ(Rw(), n) << ReadFile(out + "/events.csv");
    EXPECT_EQ(Summary().at("cycles_completed").get<int>(), n);
  }

  std::string out, log;
  Child child;
  std::map<std::string, int> crashes;
};

TEST(IntegrationLauncherTest, AWorldAndASupervisorKilledFromOutsideAreStartedAgain) {
  ScratchDir dir("launcher-crash");
  // 20 Rw: the kills at Rw 3 and 6, then 14 cycles (about 8000 ticks, seconds even on a quiet
  // machine) between the second kill and the end, against a kill within 20 ms of its Rw row.
  Launched run(dir, "--robots 3 --cycles 20 --seed 3");
  run.KillAfter(3, "world");
  run.KillAfter(6, "supervisor");
  EXPECT_EQ(run.Exit(), kExitOk) << ReadFile(run.log);
  run.ExpectEveryRwOnce(20);
  EXPECT_EQ(run.Rows("crash:world"), 1);
  EXPECT_EQ(run.Rows("crash:supervisor"), 1);
  EXPECT_EQ(run.Rows("restart:world"), 1);
  EXPECT_EQ(run.Rows("restart:supervisor"), 1);
  EXPECT_EQ(run.Summary().at("end_reason"), "cycles done");
  // The crash entries of the record say how each died.
  int killed = 0;
  ReadRecord(run.out + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_fault() && e.fault().action() == "crash") {
      killed += e.fault().detail() == "killed by signal 9";
    }
  });
  EXPECT_EQ(killed, 2);
  EXPECT_NE(ReadFile(run.out + "/logs/world.log").find("from the checkpoint of tick"),
            std::string::npos);
}

TEST(IntegrationLauncherTest, AnAgentKilledFromOutsideRejoinsWithItsState) {
  ScratchDir dir("launcher-agent");
  Launched run(dir, "--robots 3 --cycles 6 --seed 4");
  run.KillAfter(2, "agent-1");
  EXPECT_EQ(run.Exit(), kExitOk) << ReadFile(run.log);
  run.ExpectEveryRwOnce(6);
  EXPECT_EQ(run.Rows("restart:agent-1"), 1);
  EXPECT_NE(ReadFile(run.log).find("from its state saved at the last Rw"), std::string::npos)
      << ReadFile(run.log);
}

TEST(IntegrationLauncherTest, AProcessThatKeepsCrashingEndsTheRunSayingSo) {
  ScratchDir dir("launcher-budget");
  Launched run(dir, "--robots 2 --cycles 200 --seed 5 --restart-limit 1 --restart-window 600");
  run.KillAfter(1, "world");
  // The world started again (its new pid listed), then killed again: past the budget of one.
  const pid_t first = run.Pid("world");
  ASSERT_TRUE(WaitUntil([&] { return run.Rows("restart:world") == 1; }, 60, &run.child));
  ASSERT_TRUE(WaitUntil([&] { return run.Pid("world") != first; }, 60, &run.child));
  ASSERT_EQ(::kill(run.Pid("world"), SIGKILL), 0);
  EXPECT_EQ(run.Exit(), kExitFailure) << ReadFile(run.log);
  EXPECT_EQ(run.Rows("crash:world"), 2);
  const nlohmann::json summary = run.Summary();
  EXPECT_EQ(summary.at("end_reason"), "crashed");
  EXPECT_TRUE(summary.at("finished").get<bool>());
  const std::string detail = summary.at("end_detail");
  EXPECT_NE(detail.find("world crashed 2 times"), std::string::npos) << detail;
  EXPECT_NE(detail.find("killed by signal 9"), std::string::npos) << detail;
  EXPECT_EQ(summary.at("cycles_completed").get<int>(), static_cast<int>(run.RecordCycles().size()));
}

TEST(IntegrationLauncherTest, NoRestartEndsTheRunAtTheFirstCrashAsBefore) {
  ScratchDir dir("launcher-no-restart");
  Launched run(dir, "--robots 2 --cycles 200 --seed 6 --no-restart");
  ASSERT_TRUE(WaitUntil([&] { return run.Rw() >= 1; }, 240, &run.child)) << ReadFile(run.log);
  ASSERT_EQ(::kill(run.Pid("world"), SIGKILL), 0);
  EXPECT_EQ(run.Exit(), kExitFailure);
  EXPECT_NE(ReadFile(run.log).find("the world failed (killed by signal 9)"), std::string::npos)
      << ReadFile(run.log);
  EXPECT_EQ(run.Rows("crash:world"), 0);
  EXPECT_EQ(run.Rows("restart:world"), 0);
  // Without restarts nothing saves state for one: no checkpoint, no agent state.
  EXPECT_FALSE(std::filesystem::exists(run.out + "/world.checkpoint"));
}

TEST(IntegrationLauncherTest, AKilledLaunchersRunGoesOnWithResume) {
  ScratchDir dir("launcher-resume");
  Launched first(dir, "--robots 3 --cycles 8 --seed 7", "first");
  ASSERT_TRUE(WaitUntil([&] { return first.Rw() >= 3; }, 240, &first.child)) << ReadFile(first.log);
  ASSERT_EQ(::kill(first.child.pid(), SIGKILL), 0);
  ASSERT_TRUE(first.child.Wait(std::chrono::seconds(10)));
  // Its processes die with it; the supervisor says why the run stopped.
  ASSERT_TRUE(WaitUntil(
      [&] {
        for (const char* name : {"world", "supervisor", "agent-0", "agent-1", "agent-2"}) {
          if (Alive(first.Pid(name))) return false;
        }
        return true;
      },
      30))
      << ReadFile(first.out + "/processes.txt");
  const nlohmann::json stopped = first.Summary();
  EXPECT_EQ(stopped.at("end_reason"), "launcher killed");
  EXPECT_GE(stopped.at("cycles_completed").get<int>(), 3);

  Launched again(dir, "--resume " + first.out, "again");
  EXPECT_EQ(again.Exit(), kExitOk) << ReadFile(again.log);
  again.ExpectEveryRwOnce(8);
  EXPECT_EQ(again.Summary().at("end_reason"), "cycles done");
  EXPECT_EQ(again.Rows("resume:launcher"), 1);
  // A finished run is not resumed.
  Launched over(dir, "--resume " + first.out, "over");
  EXPECT_EQ(over.Exit(), kExitBadInput);
  EXPECT_NE(ReadFile(over.log).find("the run is over"), std::string::npos) << ReadFile(over.log);
}

TEST(IntegrationLauncherTest, CredentialsDdsSecurityRefusesEndTheRunWithExit2NamingThem) {
  ScratchDir dir("launcher-secure");
  const std::string creds = dir.path() + "/creds";
  const std::string certs_log = dir.path() + "/certs.log";
  ASSERT_EQ(
      testing::RunCommand(BinDir() + "/bioforage certs " + creds + " --robots 2", certs_log, 60),
      kExitOk)
      << ReadFile(certs_log);
  // Signed by the run's CA, so the launcher's own check passes, but granted to agent-0: Cyclone
  // refuses agent-1's participant (the subject name is not its identity's).
  std::filesystem::copy_file(creds + "/agent-0.permissions.p7s", creds + "/agent-1.permissions.p7s",
                             std::filesystem::copy_options::overwrite_existing);
  Launched run(dir, "--robots 2 --cycles 3 --secure " + creds);
  EXPECT_EQ(run.Exit(), kExitBadInput) << ReadFile(run.log);
  const std::string log = ReadFile(run.log);
  EXPECT_NE(log.find("agent-1 refused to run (exit 2, bad input)"), std::string::npos) << log;
  EXPECT_NE(log.find("DDS Security refused the credentials of agent-1"), std::string::npos) << log;
  const nlohmann::json summary = run.Summary();
  EXPECT_EQ(summary.at("end_reason"), "failed");
  EXPECT_NE(summary.at("end_detail").get<std::string>().find("agent-1"), std::string::npos);
}

TEST(IntegrationLauncherTest, AFileThatCannotBeWrittenEndsTheRunNamingItAndItsErrno) {
  // A file-size limit (ulimit -f, inherited by every process) stands for a full disk: the
  // record reaches it first (about 50 kB per Rw); the summary, a few kB, is still written.
  ScratchDir dir("launcher-full");
  const std::string out = dir.path() + "/out";
  const std::string log = dir.path() + "/run.log";
  const int exit = testing::RunCommand(
      "ulimit -f 200; exec " + BinDir() + "/bioforage run --robots 2 --cycles 100 --seed 8 " +
          "--quiet --no-pictures --max-sim-time 3000 --out " + out + " --domain " +
          std::to_string(testing::UniqueDomain()),
      log, 240);
  EXPECT_EQ(exit, kExitFailure) << ReadFile(log);
  const nlohmann::json summary = testing::ReadJson(out + "/summary.json");
  EXPECT_EQ(summary.at("end_reason"), "write failed") << summary.dump(2);
  EXPECT_TRUE(summary.at("finished").get<bool>());
  const nlohmann::json& error = summary.at("write_error");
  EXPECT_EQ(error.at("file"), out + "/run.pb");
  EXPECT_EQ(error.at("errno"), EFBIG);
  EXPECT_EQ(error.at("error"), std::strerror(EFBIG));
  EXPECT_EQ(CountLines(ReadFile(out + "/events.csv"), "crash:"), 0);  // not restarted
}

}  // namespace
}  // namespace bioforage
