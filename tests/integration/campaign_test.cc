// The real smoke campaign (configs/campaigns/smoke.textproto) through the built binary with two
// jobs: killed mid-way (SIGKILL to the campaign's process group) and started again, it finishes
// without redoing the runs finished before the kill; every run ends complete, concurrent runs
// are on distinct DDS domains, and the report has every table filled. A second test stops a
// campaign with SIGTERM: exit 130 and every process of its runs gone.
//
// Every wait has a deadline; on a failure the campaign's processes are killed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "app/campaign/campaign.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::BinDir;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;
using bioforage::testing::SourceDir;

std::string SmokeSpec() { return SourceDir() + "/configs/campaigns/smoke.textproto"; }

// Starts `bioforage ARGS...` in its own process group, output to `log`.
pid_t Start(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all = {BinDir() + "/bioforage"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (const std::string& a : all) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

// Waits for a child up to `seconds`; its exit code (128 + signal if killed), or nullopt.
std::optional<int> Wait(pid_t pid, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    if (r < 0) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return std::nullopt;
}

// Kills a campaign that overstayed (its runs get SIGTERM by their parent-death signal).
void KillGroup(pid_t pid) {
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

// Kills the campaign on the way out of a test that failed while it ran.
struct Reaper {
  pid_t pid = -1;
  ~Reaper() {
    if (pid > 0) KillGroup(pid);
  }
};

// runs.csv as id -> column -> value.
std::map<std::string, std::map<std::string, std::string>> Csv(const std::string& out) {
  std::map<std::string, std::map<std::string, std::string>> rows;
  std::istringstream in(ReadFile(out + "/runs.csv"));
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::string cell;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        f.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    f.push_back(cell);
    return f;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    for (size_t i = 0; i < f.size() && i < header.size(); ++i) rows[f[0]][header[i]] = f[i];
  }
  return rows;
}

int CountStatus(const std::map<std::string, std::map<std::string, std::string>>& csv,
                const std::string& status) {
  int n = 0;
  for (const auto& [id, row] : csv) n += row.at("status") == status;
  return n;
}

// True once no process holds the campaign folder's lock (every run process inherits it).
bool LockFree(const std::string& out, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  const int fd = ::open((out + "/.campaign.lock").c_str(), O_RDWR);
  if (fd < 0) return false;
  bool free = false;
  while (!free && std::chrono::steady_clock::now() < deadline) {
    free = flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (!free) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ::close(fd);
  return free;
}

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

TEST(IntegrationCampaign, SmokeCampaignKilledResumedAndReported) {
  ScratchDir dir("int-campaign");
  const std::string out = dir.path() + "/smoke";
  const std::string log = dir.path() + "/campaign.log";
  const int first_domain = bioforage::testing::UniqueDomains(2);
  const std::vector<std::string> args = {
      "campaign", SmokeSpec(), "--jobs",         "2",
      "--out",    out,         "--first-domain", std::to_string(first_domain)};
  const Campaign smoke = LoadCampaign(SmokeSpec(), SourceDir());
  ASSERT_EQ(smoke.runs.size(), 8u);

  // 1. Start it and kill it (SIGKILL to its process group) once two runs are done.
  pid_t pid = Start(args, log);
  Reaper reaper{pid};
  std::map<std::string, fs::file_time_type> finished_before;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(8);
  for (;;) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << ReadFile(log);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the campaign ended early:\n" << ReadFile(log);
    if (fs::exists(out + "/runs.csv")) {
      const auto csv = Csv(out);
      ASSERT_EQ(CountStatus(csv, "failed"), 0) << ReadFile(log);
      const int done = CountStatus(csv, "ok") + CountStatus(csv, "max_sim_time");
      if (done >= 2 && CountStatus(csv, "running") >= 1) {
        for (const auto& [id, row] : csv) {
          if (row.at("status") == "ok" || row.at("status") == "max_sim_time") {
            finished_before[id] = fs::last_write_time(out + "/runs/" + id + "/run.pb");
          }
        }
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // let the running ones write a little
  KillGroup(pid);
  reaper.pid = -1;

  // 2. Start it again: it waits for the killed runs' processes, redoes the unfinished runs and
  // keeps the finished ones.
  pid = Start(args, log);
  reaper.pid = pid;
  const std::optional<int> rc = Wait(pid, 12 * 60);
  if (rc) reaper.pid = -1;
  ASSERT_TRUE(rc.has_value()) << "the resumed campaign did not finish:\n" << ReadFile(log);
  ASSERT_EQ(*rc, 0) << ReadFile(log);
  const std::string text = ReadFile(log);
  EXPECT_NE(text.find(std::to_string(finished_before.size()) + " already complete"),
            std::string::npos)
      << text;
  for (const auto& [id, mtime] : finished_before) {
    EXPECT_EQ(fs::last_write_time(out + "/runs/" + id + "/run.pb"), mtime) << id << " was rerun";
  }

  // 3. Every run complete, on one of the two domains; runs that overlapped in time on distinct
  // ones; the record says the domain runs.csv says.
  const auto csv = Csv(out);
  ASSERT_EQ(csv.size(), 8u);
  std::set<int> domains;
  bool overlapped = false;
  for (const campaign::Run& run : smoke.runs) {
    ASSERT_TRUE(csv.count(run.id)) << run.id;
    const auto& row = csv.at(run.id);
    // A run whose robots got stuck may end at the spec's max_sim_time_s: a success too.
    EXPECT_TRUE(row.at("status") == "ok" || row.at("status") == "max_sim_time") << run.id;
    const int cycles = std::stoi(row.at("cycles_completed"));
    EXPECT_GE(cycles, 1) << run.id;
    if (row.at("status") == "ok") {
      EXPECT_EQ(cycles, run.cycles) << run.id;
    }
    EXPECT_EQ(CheckRun(out + "/runs/" + run.id, run), RunState::kComplete) << run.id;
    const int domain = std::stoi(row.at("domain"));
    domains.insert(domain);
    EXPECT_TRUE(domain == first_domain || domain == first_domain + 1) << domain;
    const RunRecord rec = ReadRunRecord(out + "/runs/" + run.id + "/run.pb");
    EXPECT_EQ(rec.domain, domain) << run.id;
    const double start = std::stod(row.at("start_unix_s"));
    const double end = std::stod(row.at("end_unix_s"));
    for (const auto& [other_id, other] : csv) {
      if (other_id == run.id) continue;
      if (start < std::stod(other.at("end_unix_s")) && std::stod(other.at("start_unix_s")) < end) {
        overlapped = true;
        EXPECT_NE(other.at("domain"), row.at("domain")) << run.id << " and " << other_id;
      }
    }
  }
  EXPECT_EQ(domains.size(), 2u);
  EXPECT_TRUE(overlapped) << "two jobs should have run at once";

  // 4. The report.
  const std::optional<int> report_rc = Wait(Start({"report", out}, log), 300);
  ASSERT_TRUE(report_rc.has_value());
  EXPECT_EQ(*report_rc, 0) << ReadFile(log);
  const std::string md = ReadFile(out + "/report.md");
  EXPECT_NE(md.find("Runs: 8 complete; 0 incomplete"), std::string::npos) << md.substr(0, 600);
  ExpectEveryTableFilled(md);
  for (const char* heading :
       {"## Tables 1-3 like", "### Table 1 like: asymmetric arenas", "## Fig. 3 like",
        "## Table 4 like", "## Table 5 like", "## Fig. 4 like"}) {
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  }
  for (const std::string& png : PlotFiles()) EXPECT_TRUE(fs::exists(out + "/" + png)) << png;
}

TEST(IntegrationCampaign, SigtermStopsEveryProcessAndExits130) {
  ScratchDir dir("int-campaign-term");
  const std::string out = dir.path() + "/smoke";
  const std::string log = dir.path() + "/campaign.log";
  const int first_domain = bioforage::testing::UniqueDomains(2);
  const pid_t pid = Start({"campaign", SmokeSpec(), "--jobs", "2", "--out", out, "--first-domain",
                           std::to_string(first_domain)},
                          log);
  Reaper reaper{pid};
  // Wait until two runs have started writing their records.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  for (;;) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no run started:\n" << ReadFile(log);
    int started = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out + "/runs", ec)) {
      started += fs::exists(e.path() / "run.pb");
    }
    if (started >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  kill(pid, SIGTERM);
  const std::optional<int> rc = Wait(pid, 60);
  if (rc) reaper.pid = -1;
  ASSERT_TRUE(rc.has_value()) << "SIGTERM did not stop the campaign:\n" << ReadFile(log);
  EXPECT_EQ(*rc, 130) << ReadFile(log);
  EXPECT_TRUE(LockFree(out, 20)) << "processes of the stopped runs are still alive";
  const auto csv = Csv(out);
  EXPECT_EQ(CountStatus(csv, "interrupted"), 2) << ReadFile(out + "/runs.csv");
  EXPECT_EQ(CountStatus(csv, "running"), 0);
}

}  // namespace
}  // namespace bioforage::campaign
