// The campaign runner driven against a fake `bioforage run` (a shell script that copies a
// prepared record into the run's folder): two jobs on distinct domains, resume, failures, a stop
// by max_sim_time, a domain in use, SIGTERM. It forks (the fake), so it is an integration test;
// no DDS. Every wait is for a state with a deadline.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "app/campaign/command.h"
#include "app/campaign/run_state.h"
#include "app/campaign/runner.h"
#include "app/campaign/runs_csv.h"
#include "app/campaign/spec.h"
#include "app/runs/records.h"
#include "app/runs/runs.h"
#include "core/config.h"
#include "core/record_io.h"
#include "process/domain_lock.h"
#include "tests/unit/app/campaign_fixtures.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;
using bioforage::testing::WriteFile;

using fixtures::WriteArena;
using fixtures::WriteRecord;

struct Invocation {
  std::string id;
  int domain;
  double start;
  double end;
};

class Runner : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteArena(dir_.path(), "T1.textproto", "T1");
    spec_ = dir_.path() + "/spec.textproto";
    first_ = bioforage::testing::UniqueDomains(2);
    WriteFile(spec_,
              "name: \"fake\"\narena: \"T1\"\nrobots: [3, 4]\nsequence: \"B-Y-R-V\"\n"
              "alpha: [1, 0.5]\nseed: 1\ncycles: 3\nfirst_domain: " +
                  std::to_string(first_) + "\n");
    campaign_ = LoadCampaign(spec_, dir_.path());
    templates_ = dir_.path() + "/templates";
    fs::create_directories(templates_);
    for (const campaign::Run& r : campaign_.runs) {
      WriteRecord(templates_ + "/" + r.id + ".pb", r.experiment, 3, true);
    }
    log_ = dir_.path() + "/invocations.log";
    env_.exe = dir_.path() + "/fake-bioforage";
    env_.data_dir = dir_.path();
    // Records when it ran, then copies the prepared record (or fails). With T/barrier present,
    // it first waits (up to 20 s) until two runs have started, so two jobs are sure to overlap.
    WriteFile(
        env_.exe,
        "#!/bin/sh\n"
        "[ \"$1\" = run ] || exit 3\n"
        "out=''; domain=''; config=''\n"
        "while [ $# -gt 0 ]; do case \"$1\" in --out) out=\"$2\"; shift;;\n"
        "  --domain) domain=\"$2\"; shift;; --config) config=\"$2\"; shift;; esac; shift; "
        "done\n"
        "[ -f \"$config\" ] || exit 4\n"
        "id=$(basename \"$out\")\n"
        "T='" +
            templates_ +
            "'\n"
            "start=$(date +%s.%N)\n"
            "if [ -f \"$T/$id.sleep\" ]; then sleep $(cat \"$T/$id.sleep\"); fi\n"
            "touch \"$T/started.$id\"\n"
            "if [ -f \"$T/barrier\" ]; then i=0; while [ \"$(ls \"$T\" | grep -c '^started\\.')\" "
            "-lt 2 ] && [ $i -lt 400 ]; do sleep 0.05; i=$((i+1)); done; fi\n"
            "[ -f \"$T/$id.fail\" ] && exit 1\n"
            "cp \"$T/$id.pb\" \"$out/run.pb\"\n"
            "echo \"$id $domain $start $(date +%s.%N)\" >> '" +
            log_ +
            "'\n"
            "if [ -f \"$T/$id.exit\" ]; then exit $(cat \"$T/$id.exit\"); fi\n");
    fs::permissions(env_.exe, fs::perms::owner_all);
    out_ = dir_.path() + "/out";
  }

  std::vector<Invocation> Invocations() const {
    std::vector<Invocation> out;
    std::istringstream in(ReadFile(log_));
    Invocation v;
    while (in >> v.id >> v.domain >> v.start >> v.end) out.push_back(v);
    return out;
  }

  // runs.csv as id -> column -> value (the runner's own reader).
  std::map<std::string, CsvRow> Csv() const {
    EXPECT_EQ(ReadFile(out_ + "/runs.csv").substr(0, RunsCsvHeader().size()), RunsCsvHeader());
    return ReadRunsCsv(out_ + "/runs.csv");
  }

  // The campaign command in-process; its log (stdout) and progress (stderr) in output_.
  int Campaign(int jobs) {
    const std::vector<std::string> args = {"campaign",           spec_,   "--jobs",
                                           std::to_string(jobs), "--out", out_};
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    const int rc = CampaignCommand(static_cast<int>(args.size()), argv.data(), env_);
    stderr_ = ::testing::internal::GetCapturedStderr();
    stderr_ += ::testing::internal::GetCapturedStdout();
    return rc;
  }

  ScratchDir dir_{"campaign-runner"};
  std::string spec_;
  std::string templates_;
  std::string log_;
  std::string out_;
  std::string stderr_;
  int first_ = 0;  // the spec's first_domain
  campaign::Campaign campaign_;
  CommandEnv env_;
};

TEST_F(Runner, RunsEveryCombinationTwoAtATimeOnDistinctDomains) {
  WriteFile(templates_ + "/barrier", "");  // the first two runs wait for each other
  ASSERT_EQ(Campaign(2), 0) << stderr_;
  const auto inv = Invocations();
  ASSERT_EQ(inv.size(), 4u) << stderr_;
  std::set<std::string> ids;
  bool overlapped = false;
  for (const Invocation& a : inv) {
    ids.insert(a.id);
    EXPECT_TRUE(a.domain == first_ || a.domain == first_ + 1) << a.domain;
    for (const Invocation& b : inv) {
      if (&a == &b) continue;
      if (a.start < b.end && b.start < a.end) {
        overlapped = true;
        EXPECT_NE(a.domain, b.domain) << a.id << " and " << b.id << " ran together";
      }
    }
  }
  EXPECT_EQ(ids.size(), 4u);
  EXPECT_TRUE(overlapped) << "two jobs should run at once";
  const auto csv = Csv();
  ASSERT_EQ(csv.size(), 4u);
  for (const campaign::Run& r : campaign_.runs) {
    ASSERT_TRUE(csv.count(r.id)) << r.id;
    const auto& f = csv.at(r.id);
    EXPECT_EQ(f.at("arena"), "T1");
    EXPECT_EQ(f.at("arena_class"), "asymmetric");
    EXPECT_EQ(f.at("robots"), std::to_string(r.robots));
    EXPECT_EQ(f.at("alpha"), FormatAlpha(r.alpha));
    EXPECT_EQ(f.at("status"), "ok");
    EXPECT_EQ(f.at("cycles_completed"), "3");  // cycles completed
    EXPECT_EQ(f.at("rw_time_first_s"),
              "51.000");  // mean Rw time of the first cycle (3 cycles: window 1)
    EXPECT_EQ(f.at("rw_time_last_s"), "53.000");  // ... of the last
    // The run's input: the arena with the run's values.
    const config::Experiment in = LoadExperiment(out_ + "/runs/" + r.id + "/input.textproto");
    EXPECT_EQ(in.robots(), r.robots);
    EXPECT_DOUBLE_EQ(in.brain().alpha(), r.alpha);
    EXPECT_EQ(in.cycles(), 3);
    EXPECT_EQ(in.seed(), 1u);
  }
  EXPECT_NE(stderr_.find("[4/4]"), std::string::npos) << "a plain line per run without a TTY";
  EXPECT_TRUE(fs::exists(out_ + "/campaign.textproto"));

  // Again: everything is complete, nothing runs; runs.csv keeps what the first session measured.
  ASSERT_EQ(Campaign(2), 0) << stderr_;
  EXPECT_EQ(Invocations().size(), 4u);
  EXPECT_NE(stderr_.find("4 already complete, 0 to run"), std::string::npos) << stderr_;
  const auto csv2 = Csv();
  for (const auto& [id, f] : csv) {
    EXPECT_EQ(csv2.at(id).at("domain"), f.at("domain")) << "domain of " << id;
    EXPECT_EQ(csv2.at(id).at("wall_time_s"), f.at("wall_time_s")) << "wall time of " << id;
    EXPECT_EQ(csv2.at(id).at("start_unix_s"), f.at("start_unix_s")) << "start of " << id;
    EXPECT_FALSE(f.at("start_unix_s").empty());
  }

  // A partial record is redone from scratch; the others are kept.
  const std::string partial = out_ + "/runs/" + campaign_.runs[2].id;
  WriteRecord(partial + "/run.pb", campaign_.runs[2].experiment, 1, false);
  WriteFile(partial + "/stale.txt", "left by the dead run");
  const auto kept_mtime = fs::last_write_time(out_ + "/runs/" + campaign_.runs[0].id + "/run.pb");
  ASSERT_EQ(Campaign(2), 0) << stderr_;
  const auto again = Invocations();
  ASSERT_EQ(again.size(), 5u);
  EXPECT_EQ(again.back().id, campaign_.runs[2].id);
  EXPECT_FALSE(fs::exists(partial + "/stale.txt"));
  EXPECT_EQ(CheckRun(partial, campaign_.runs[2]), RunState::kComplete);
  EXPECT_EQ(fs::last_write_time(out_ + "/runs/" + campaign_.runs[0].id + "/run.pb"), kept_mtime);
}

TEST_F(Runner, AFailedRunExitsOne) {
  WriteFile(templates_ + "/" + campaign_.runs[1].id + ".fail", "");
  EXPECT_EQ(Campaign(1), 1) << stderr_;
  const auto csv = Csv();
  EXPECT_EQ(csv.at(campaign_.runs[1].id).at("status"), "failed");
  EXPECT_EQ(csv.at(campaign_.runs[1].id).at("exit_code"), "1");  // its exit code
  EXPECT_EQ(csv.at(campaign_.runs[0].id).at("status"), "ok");
  EXPECT_EQ(csv.at(campaign_.runs[3].id).at("status"), "ok");
  EXPECT_EQ(csv.at(campaign_.runs[0].id).at("domain"),
            std::to_string(first_));  // one job: one domain
  EXPECT_NE(stderr_.find(campaign_.runs[1].id + " failed"), std::string::npos) << stderr_;
  // The failed run is retried next time; it succeeds now.
  fs::remove(templates_ + "/" + campaign_.runs[1].id + ".fail");
  EXPECT_EQ(Campaign(1), 0) << stderr_;
  EXPECT_EQ(Invocations().size(), 4u);  // 3 the first time, the failed one now
}

TEST_F(Runner, AStopByMaxSimTimeIsASuccess) {
  WriteFile(spec_, ReadFile(spec_) + "max_sim_time_s: 100\n");
  const campaign::Run& run = campaign_.runs[1];
  config::Experiment limited = run.experiment;
  limited.set_max_sim_time_s(100);
  WriteRecord(templates_ + "/" + run.id + ".pb", limited, 2, true, 2, "max sim time");
  WriteFile(templates_ + "/" + run.id + ".exit", "3");  // what `bioforage run` exits with then
  // Another run exits 3 with a record cut short for another reason: a failure.
  const campaign::Run& cut = campaign_.runs[2];
  WriteRecord(templates_ + "/" + cut.id + ".pb", cut.experiment, 2, true, 2, "interrupted");
  WriteFile(templates_ + "/" + cut.id + ".exit", "3");
  EXPECT_EQ(Campaign(2), 1) << stderr_;
  auto csv = Csv();
  EXPECT_EQ(csv.at(run.id).at("status"), "max_sim_time");
  EXPECT_EQ(csv.at(run.id).at("cycles_completed"), "2");
  EXPECT_EQ(csv.at(campaign_.runs[2].id).at("status"), "failed");
  EXPECT_EQ(csv.at(campaign_.runs[0].id).at("status"), "ok");
  // Next time only the failed run is redone, and the stopped one keeps its status.
  fs::remove(templates_ + "/" + cut.id + ".exit");
  WriteRecord(templates_ + "/" + cut.id + ".pb", cut.experiment, 3, true);
  EXPECT_EQ(Campaign(2), 0) << stderr_;
  csv = Csv();
  EXPECT_EQ(csv.at(run.id).at("status"), "max_sim_time");
  EXPECT_EQ(csv.at(campaign_.runs[2].id).at("status"), "ok");
  EXPECT_NE(stderr_.find("3 already complete, 1 to run"), std::string::npos) << stderr_;
}

TEST_F(Runner, ADomainInUseOnTheHostExitsOne) {
  DomainLockOptions run_prefix;
  run_prefix.prefix = DomainLock::kRunPrefix;
  std::optional<DomainLock> taken = DomainLock::TryTake(first_ + 1, 1, run_prefix);
  ASSERT_TRUE(taken.has_value());
  EXPECT_EQ(Campaign(2), 1);
  EXPECT_NE(stderr_.find("DDS domain " + std::to_string(first_ + 1) + " is in use"),
            std::string::npos)
      << stderr_;
  EXPECT_TRUE(Invocations().empty());
  EXPECT_EQ(Campaign(1), 0) << "one job needs only the first domain: " << stderr_;
  taken.reset();
}

TEST_F(Runner, SigtermStopsTheRunsAndExits130) {
  for (const campaign::Run& r : campaign_.runs) WriteFile(templates_ + "/" + r.id + ".sleep", "30");
  // SIGTERM once runs.csv shows two runs running (deadline 20 s, then it is sent anyway).
  std::thread killer([this] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      int running = 0;
      for (const auto& [id, row] : ReadRunsCsv(out_ + "/runs.csv")) {
        running += row.at("status") == "running";
      }
      if (running == 2) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(getpid(), SIGTERM);
  });
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = Campaign(2);
  killer.join();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(rc, 130) << stderr_;
  EXPECT_LT(took, 25.0) << "the fake runs sleep 30 s: they were stopped";
  EXPECT_TRUE(Invocations().empty());
  const auto csv = Csv();
  int interrupted = 0;
  for (const auto& [id, f] : csv) interrupted += f.at("status") == "interrupted";
  EXPECT_EQ(interrupted, 2);
  // Every process it started goes (a killed run's last process may still be exiting when the
  // campaign returns): they hold the folder's lock.
  DomainLockOptions folder;
  folder.prefix = FolderLockPrefix(out_);
  folder.wait_s = 5;
  EXPECT_TRUE(DomainLock::TryTake(0, 1, folder).has_value());
}

}  // namespace
}  // namespace bioforage::campaign
