// The real smoke campaign (configs/campaigns/smoke.textproto) through the built binary with two
// jobs: killed mid-way (SIGKILL to the campaign's process group) and started again, it finishes
// without redoing the runs finished before the kill; every run ends complete, concurrent runs
// are on distinct DDS domains, and the report has every table filled. A second test stops a
// campaign with SIGTERM: exit 130 and every process of its runs gone.
//
// Every wait is for a state, with a deadline; the deadlines of a test add up to less than the
// ctest timeout (600 s), and on a failure the campaign's processes are killed and reaped.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "app/campaign/run_state.h"
#include "app/campaign/runner.h"
#include "app/campaign/runs_csv.h"
#include "app/campaign/spec.h"
#include "app/report/plots.h"
#include "app/runs/records.h"
#include "process/child.h"
#include "process/domain_lock.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::BinDir;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;

// The smoke campaign as the build tree's data folder holds it (share/bioforage, as installed).
std::string SmokeSpec() { return bioforage::testing::DataDir() + "/campaigns/smoke.textproto"; }

using Clock = std::chrono::steady_clock;
Clock::time_point After(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// Starts `bioforage ARGS...` in its own process group, output to `log`. The Child kills the
// group and reaps it when it goes (a failed test leaves no campaign behind), and the campaign
// gets SIGTERM if this test process dies (a test killed at the ctest timeout does not orphan it).
Child Start(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all = {BinDir() + "/bioforage"};
  all.insert(all.end(), args.begin(), args.end());
  ChildOptions options;
  options.log = log;
  options.truncate_log = true;
  options.die_with_parent = true;
  return Child::Spawn(all, options);
}

// Waits for a child until `deadline`; true if it ended.
bool Wait(Child& child, Clock::time_point deadline) {
  return child.Wait(std::chrono::duration_cast<std::chrono::milliseconds>(
      std::max(Clock::duration::zero(), deadline - Clock::now())));
}

// runs.csv as id -> column -> value (the campaign's own reader).
std::map<std::string, CsvRow> Csv(const std::string& out) { return ReadRunsCsv(out + "/runs.csv"); }

int CountStatus(const std::map<std::string, CsvRow>& csv, const std::string& status) {
  int n = 0;
  for (const auto& [id, row] : csv) n += row.at("status") == status;
  return n;
}

// True once no process holds the campaign folder's lock (every run process inherits it),
// waiting up to `seconds`.
bool LockFree(const std::string& out, double seconds) {
  DomainLockOptions options;
  options.prefix = FolderLockPrefix(out);
  options.wait_s = seconds;
  return DomainLock::TryTake(0, 1, options).has_value();
}

// On the way out of a test, even a failed one, waits (bounded) until the processes of the
// campaign's runs, which hold the folder's lock, are gone. Declared before the campaign's Child,
// so it runs after the Child has killed and reaped the campaign.
struct RunsGone {
  std::string out;
  ~RunsGone() { LockFree(out, 20); }
};

// Every table row of a Markdown document has no empty cell.
void ExpectEveryTableFilled(const std::string& md) {
  std::istringstream in(md);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.rfind("| ", 0) != 0 || line.rfind("| --- |", 0) == 0) continue;
    ++rows;
    EXPECT_EQ(line.find("|  |"), std::string::npos) << line;
    EXPECT_EQ(line.find("| |"), std::string::npos) << line;
  }
  EXPECT_GT(rows, 40);
}

// True once a run that runs.csv says is running has at least one cycle in its record.
bool ARunningRunHasACycle(const std::string& out, const std::map<std::string, CsvRow>& csv) {
  for (const auto& [id, row] : csv) {
    if (row.at("status") != "running") continue;
    try {
      if (!ReadRunRecord(out + "/runs/" + id + "/run.pb").cycles.empty()) return true;
    } catch (const std::exception&) {
    }
  }
  return false;
}

// Deadlines, in s from the start of the test: they add up to less than the ctest timeout (600).
constexpr double kKillBy = 240;    // two runs done and a third one a cycle in
constexpr double kResumeBy = 500;  // the resumed campaign done
constexpr double kReportBy = 560;  // the report written

// Every run complete, on one of the two domains; runs that overlapped in time on distinct
// ones; the record says the domain runs.csv says.
void ExpectEveryRunComplete(const std::string& out, const Campaign& smoke, int first_domain) {
  const auto csv = Csv(out);
  ASSERT_EQ(csv.size(), 8u);
  std::set<int> domains;
  bool overlapped = false;
  for (const campaign::Run& run : smoke.runs) {
    ASSERT_TRUE(csv.count(run.id)) << run.id;
    const auto& row = csv.at(run.id);
    // A run whose robots got stuck may end at the spec's max_sim_time_s: a success too.
    EXPECT_TRUE(row.at("status") == "ok" || row.at("status") == "max_sim_time") << run.id;
    const int cycles = static_cast<int>(CsvNumber(row, "cycles_completed", -1));
    EXPECT_GE(cycles, 1) << run.id;
    if (row.at("status") == "ok") {
      EXPECT_EQ(cycles, run.cycles) << run.id;
    }
    EXPECT_EQ(CheckRun(out + "/runs/" + run.id, run), RunState::kComplete) << run.id;
    const int domain = static_cast<int>(CsvNumber(row, "domain", -1));
    domains.insert(domain);
    EXPECT_TRUE(domain == first_domain || domain == first_domain + 1) << domain;
    const RunRecord rec = ReadRunRecord(out + "/runs/" + run.id + "/run.pb");
    EXPECT_EQ(rec.domain, domain) << run.id;
    const double start = CsvNumber(row, "start_unix_s", 0);
    const double end = CsvNumber(row, "end_unix_s", 0);
    for (const auto& [other_id, other] : csv) {
      if (other_id == run.id) continue;
      if (start < CsvNumber(other, "end_unix_s", 0) && CsvNumber(other, "start_unix_s", 0) < end) {
        overlapped = true;
        EXPECT_NE(other.at("domain"), row.at("domain")) << run.id << " and " << other_id;
      }
    }
  }
  EXPECT_EQ(domains.size(), 2u);
  EXPECT_TRUE(overlapped) << "two jobs should have run at once";
}

// `bioforage report OUT` writes every table and plot before `deadline`.
void ExpectReport(const std::string& out, const std::string& log, Clock::time_point deadline) {
  Child report = Start({"report", out}, log);
  ASSERT_TRUE(Wait(report, deadline)) << ReadFile(log);
  EXPECT_EQ(report.exit_code(), 0) << ReadFile(log);
  const std::string md = ReadFile(out + "/report.md");
  EXPECT_NE(md.find("Runs: 8 complete; 0 incomplete"), std::string::npos) << md.substr(0, 600);
  ExpectEveryTableFilled(md);
  for (const char* heading :
       {"## Tables 1-3 like", "### Table 1 like: asymmetric arenas", "## Fig. 3 like",
        "## Table 4 like", "## Table 5 like", "## Fig. 4 like"}) {
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  }
  for (const std::string& png : report::PlotFiles()) {
    EXPECT_TRUE(fs::exists(out + "/" + png)) << png;
  }
}

TEST(IntegrationCampaign, SmokeCampaignKilledResumedAndReported) {
  const auto t0 = Clock::now();
  auto by = [&](double s) {
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  ScratchDir dir("int-campaign");
  const std::string out = dir.path() + "/smoke";
  std::string log = dir.path() + "/campaign.log";
  const int first_domain = bioforage::testing::UniqueDomains(2);
  const std::vector<std::string> args = {
      "campaign", SmokeSpec(), "--jobs",         "2",
      "--out",    out,         "--first-domain", std::to_string(first_domain)};
  const Campaign smoke = LoadCampaign(SmokeSpec(), bioforage::testing::DataDir());
  ASSERT_EQ(smoke.runs.size(), 8u);

  // 1. Start it and kill it (SIGKILL to its process group) once two runs are done and a running
  // one has recorded a cycle.
  RunsGone runs_gone{out};
  Child campaign = Start(args, log);
  std::map<std::string, fs::file_time_type> finished_before;
  for (;;) {
    ASSERT_LT(Clock::now(), by(kKillBy)) << ReadFile(log);
    ASSERT_TRUE(campaign.Running()) << "the campaign ended early:\n" << ReadFile(log);
    const auto csv = Csv(out);
    ASSERT_EQ(CountStatus(csv, "failed"), 0) << ReadFile(log);
    const int done = CountStatus(csv, "ok") + CountStatus(csv, "max_sim_time");
    if (done >= 2 && ARunningRunHasACycle(out, csv)) {
      for (const auto& [id, row] : csv) {
        if (row.at("status") == "ok" || row.at("status") == "max_sim_time") {
          finished_before[id] = fs::last_write_time(out + "/runs/" + id + "/run.pb");
        }
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  campaign = Child();  // SIGKILL to its process group, reaped

  // 2. Start it again: it waits for the killed runs' processes, redoes the unfinished runs and
  // keeps the finished ones.
  log = dir.path() + "/resumed.log";
  campaign = Start(args, log);
  ASSERT_TRUE(Wait(campaign, by(kResumeBy))) << "the resumed campaign did not finish:\n"
                                             << ReadFile(log);
  ASSERT_EQ(campaign.exit_code(), 0) << ReadFile(log);
  const std::string text = ReadFile(log);
  EXPECT_NE(text.find(std::to_string(finished_before.size()) + " already complete"),
            std::string::npos)
      << text;
  for (const auto& [id, mtime] : finished_before) {
    EXPECT_EQ(fs::last_write_time(out + "/runs/" + id + "/run.pb"), mtime) << id << " was rerun";
  }

  // 3. Every run complete; 4. the report.
  ExpectEveryRunComplete(out, smoke, first_domain);
  ExpectReport(out, dir.path() + "/report.log", by(kReportBy));
}

TEST(IntegrationCampaign, SigtermStopsEveryProcessAndExits130) {
  ScratchDir dir("int-campaign-term");
  const std::string out = dir.path() + "/smoke";
  const std::string log = dir.path() + "/campaign.log";
  const int first_domain = bioforage::testing::UniqueDomains(2);
  RunsGone runs_gone{out};
  Child campaign = Start({"campaign", SmokeSpec(), "--jobs", "2", "--out", out, "--first-domain",
                          std::to_string(first_domain)},
                         log);
  // Wait until two runs have started writing their records (deadline 180 s).
  const auto deadline = After(180);
  for (;;) {
    ASSERT_LT(Clock::now(), deadline) << "no run started:\n" << ReadFile(log);
    int started = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out + "/runs", ec)) {
      started += fs::exists(e.path() / "run.pb");
    }
    if (started >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(campaign.pid(), SIGTERM);
  // The runner's own limit is 30 s.
  ASSERT_TRUE(Wait(campaign, After(60))) << "SIGTERM did not stop the campaign:\n" << ReadFile(log);
  EXPECT_EQ(campaign.exit_code(), 130) << ReadFile(log);
  EXPECT_TRUE(LockFree(out, 20)) << "processes of the stopped runs are still alive";
  const auto csv = Csv(out);
  EXPECT_EQ(CountStatus(csv, "interrupted"), 2) << ReadFile(out + "/runs.csv");
  EXPECT_EQ(CountStatus(csv, "running"), 0);
}

}  // namespace
}  // namespace bioforage::campaign
