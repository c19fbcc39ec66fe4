// `bioforage campaign --slurm` on a real one-node Slurm cluster. The test starts its
// own munged (a fresh key and socket), slurmctld and slurmd from a generated slurm.conf in a
// scratch folder, on free localhost ports, so it never talks to a cluster of the machine; runs
// the smoke campaign (configs/campaigns/smoke.textproto, with 2 Rw cycles a run) through
// `--slurm --shards 2`; checks `--slurm --status` and the report that `bioforage report OUT`
// merges from the two shards; then removes one run and submits again, which redoes only that
// shard's missing run.
//
// Every daemon is a Child (process/child.h) started in the foreground, stopped by its pid (and
// process group) when the test ends, even on failure, after the queue is emptied with scancel.
// Skipped with a message when not root (slurmd runs jobs as their user) or when the Slurm and
// MUNGE programs are missing or cannot start (scripts/deps slurm installs them).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <thread>

#include "app/campaign/runs_csv.h"
#include "app/campaign/spec.h"
#include "process/child.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::BinDir;
using bioforage::testing::ReadFile;
using bioforage::testing::RunCommand;
using bioforage::testing::ScratchDir;
using bioforage::testing::WriteFile;
using Clock = std::chrono::steady_clock;

// A TCP port on 127.0.0.1 that nothing listens on now (the kernel's choice).
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(addr);
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  ::close(fd);
  return port;
}

// The first of `programs` not found in PATH; "" if all are.
std::string MissingProgram(const std::vector<std::string>& programs) {
  for (const std::string& p : programs) {
    if (RunCommand("command -v " + p + " >/dev/null") != 0) return p;
  }
  return "";
}

// A one-node cluster in `dir`: munged, slurmctld, slurmd. Start() returns "" once the node is
// idle, or why it could not start (the test is skipped); the destructor cancels every job and
// stops the daemons, slurmd first.
class LocalSlurm {
 public:
  explicit LocalSlurm(std::string dir) : dir_(std::move(dir)) {}
  ~LocalSlurm() { StopAll(); }

  std::string conf() const { return dir_ + "/slurm.conf"; }
  // `command` with this cluster's SLURM_CONF, for RunCommand.
  std::string With(const std::string& command) const {
    return "SLURM_CONF='" + conf() + "' " + command;
  }

  std::string Start() {
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
    for (const char* d : {"state", "spool"}) fs::create_directories(dir_ + "/" + d);
    if (std::string why = StartMunge(); !why.empty()) return why;
    WriteConf(FreePort(), FreePort());
    slurmctld_ = Daemon({"slurmctld", "-D", "-i", "-f", conf()}, "slurmctld.out");
    slurmd_ = Daemon({"slurmd", "-D", "-N", "localhost", "-f", conf()}, "slurmd.out");
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline) {
      if (!slurmctld_.Running() || !slurmd_.Running()) {
        return "a Slurm daemon could not start:\n" + ReadFile(dir_ + "/slurmctld.out") +
               ReadFile(dir_ + "/slurmd.out");
      }
      RunCommand(With("sinfo -h -o %T"), dir_ + "/sinfo.out", 10);
      if (ReadFile(dir_ + "/sinfo.out").find("idle") != std::string::npos) return "";
      slurmd_.Wait(std::chrono::milliseconds(200));  // a pause that ends if slurmd dies
    }
    ADD_FAILURE() << "the Slurm node was not idle within 60 s:\n"
                  << ReadFile(dir_ + "/sinfo.out") << ReadFile(dir_ + "/slurmctld.out");
    return "the node never became idle";
  }

 private:
  Child Daemon(const std::vector<std::string>& args, const std::string& log) {
    return bioforage::testing::Start(args, dir_ + "/" + log);
  }

  std::string StartMunge() {
    std::string key(1024, '\0');
    std::random_device rd;
    for (char& c : key) c = static_cast<char>(rd());
    WriteFile(dir_ + "/munge.key", key);
    fs::permissions(dir_ + "/munge.key", fs::perms::owner_read | fs::perms::owner_write);
    const std::string sock = dir_ + "/munge.sock";
    munged_ = Daemon({"munged", "-F", "--force", "--socket=" + sock,
                      "--key-file=" + dir_ + "/munge.key", "--log-file=" + dir_ + "/munged.log",
                      "--pid-file=" + dir_ + "/munged.pid", "--seed-file=" + dir_ + "/munged.seed"},
                     "munged.out");
    if (!bioforage::testing::WaitForText(dir_ + "/munged.out", "Created socket", 20, &munged_)) {
      return "munged did not start:\n" + ReadFile(dir_ + "/munged.out");
    }
    if (RunCommand("munge -S '" + sock + "' -n | unmunge -S '" + sock + "'", dir_ + "/unmunge.out",
                   20) != 0) {
      return "munge -n | unmunge fails:\n" + ReadFile(dir_ + "/unmunge.out");
    }
    return "";
  }

  void WriteConf(int ctld_port, int slurmd_port) {
    const std::string& d = dir_;
    const int cpus = static_cast<int>(std::max(2u, std::thread::hardware_concurrency()));
    WriteFile(
        conf(),
        "ClusterName=bioforage-test\n"
        "SlurmctldHost=localhost(127.0.0.1)\n"
        "SlurmctldPort=" +
            std::to_string(ctld_port) + "\n" + "SlurmdPort=" + std::to_string(slurmd_port) + "\n" +
            "SlurmUser=root\nSlurmdUser=root\n"
            "AuthType=auth/munge\nCredType=cred/munge\n"
            "AuthInfo=socket=" +
            d + "/munge.sock\n" + "StateSaveLocation=" + d + "/state\n" + "SlurmdSpoolDir=" + d +
            "/spool\n" + "SlurmctldPidFile=" + d + "/slurmctld.pid\n" + "SlurmdPidFile=" + d +
            "/slurmd.pid\n" + "SlurmctldLogFile=" + d + "/slurmctld.log\n" + "SlurmdLogFile=" + d +
            "/slurmd.log\n" +
            "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
            "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
            "MpiDefault=none\nReturnToService=2\nMinJobAge=300\n"
            "NodeName=localhost NodeAddr=127.0.0.1 CPUs=" +
            std::to_string(cpus) +
            " State=UNKNOWN\n"
            "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n");
  }

  void StopAll() {
    if (slurmctld_.valid() && slurmctld_.Running()) {
      RunCommand(With("scancel --user=$(id -un)"), dir_ + "/scancel.out", 20);
      const auto deadline = Clock::now() + std::chrono::seconds(30);
      while (Clock::now() < deadline) {
        RunCommand(With("squeue -h -o %i"), dir_ + "/squeue.out", 10);
        if (ReadFile(dir_ + "/squeue.out").find_first_of("0123456789") == std::string::npos) break;
        slurmctld_.Wait(std::chrono::milliseconds(200));
      }
    }
    for (Child* c : {&slurmd_, &slurmctld_, &munged_}) {
      if (c->valid()) c->Stop(std::chrono::seconds(10));
    }
  }

  std::string dir_;
  Child munged_;
  Child slurmctld_;
  Child slurmd_;
};

// The smoke campaign with 2 Rw cycles a run, not 12, in `dir`: its 8 runs and their ids, in
// shards as before, a quarter of the simulated time (the 12-cycle campaign and its report's
// tables are integration_campaign_test's; this test is about the shards, the merge and the
// resubmission).
std::string SmokeSpec(const std::string& dir) {
  const std::string path = dir + "/smoke-2.textproto";
  WriteFile(path, bioforage::testing::ReplaceOnce(
                      ReadFile(bioforage::testing::DataDir() + "/campaigns/smoke.textproto"),
                      "\ncycles: 12\n", "\ncycles: 2\n"));
  return path;
}

// `bioforage ARGS` under this cluster, to its end or `timeout_s`; its exit code.
int Bioforage(const LocalSlurm& slurm, const std::string& args, const std::string& log,
              double timeout_s) {
  return RunCommand(slurm.With("'" + BinDir() + "/bioforage' " + args), log, timeout_s);
}

int CountStatus(const std::string& csv, const std::string& status) {
  int n = 0;
  for (const auto& [id, row] : ReadRunsCsv(csv)) n += row.at("status") == status;
  return n;
}

// Deadlines in s, adding up to less than the ctest timeout (600): the cluster up, the smoke
// campaign's 8 runs in two shards of one run at a time, the report, the one run redone.
constexpr double kCampaignS = 360;
constexpr double kReportS = 60;
constexpr double kResubmitS = 120;

TEST(IntegrationSlurm, SmokeCampaignInTwoShardsMergedAndResumed) {
  if (::geteuid() != 0) GTEST_SKIP() << "a one-node Slurm cluster needs root (slurmd)";
  if (const std::string p = MissingProgram({"munged", "munge", "unmunge", "slurmctld", "slurmd",
                                            "sbatch", "squeue", "sinfo", "scancel"});
      !p.empty()) {
    GTEST_SKIP() << p << " is not installed (scripts/deps slurm installs slurmctld slurmd "
                 << "slurm-client munge)";
  }
  ScratchDir dir("int-slurm");
  const std::string out = dir.path() + "/smoke";
  fs::create_directories(dir.path() + "/cluster");
  LocalSlurm slurm(dir.path() + "/cluster");
  if (const std::string why = slurm.Start(); !why.empty()) {
    GTEST_SKIP() << "cannot start a one-node Slurm cluster here: " << why;
  }
  const std::string spec = SmokeSpec(dir.path());
  const Campaign smoke = LoadCampaign(spec, bioforage::testing::DataDir());
  ASSERT_EQ(smoke.runs.size(), 8u);
  ASSERT_EQ(smoke.runs[0].cycles, 2);
  const int first_domain = bioforage::testing::UniqueDomains(2);
  const std::string submit = "campaign '" + spec + "' --slurm --shards 2 --out '" + out +
                             "' --first-domain " + std::to_string(first_domain);

  // 1. Submit and follow: every run complete, in two shard folders, with progress on the way.
  const std::string log = dir.path() + "/campaign.log";
  ASSERT_EQ(Bioforage(slurm, submit, log, kCampaignS), 0) << ReadFile(log);
  const std::string text = ReadFile(log);
  EXPECT_NE(text.find("submitted job"), std::string::npos) << text;
  EXPECT_NE(text.find("8/8 runs done, 0 failed"), std::string::npos) << text;
  EXPECT_NE(text.find("shard 1: 4/4 runs done, finished (exit 0)"), std::string::npos) << text;
  for (int i = 0; i < 2; ++i) {
    const std::string csv = out + "/shards/" + std::to_string(i) + "/runs.csv";
    EXPECT_EQ(CountStatus(csv, "ok") + CountStatus(csv, "max_sim_time"), 4) << ReadFile(csv);
    EXPECT_TRUE(fs::exists(out + "/slurm/shard-" + std::to_string(i) + ".log"));
  }
  EXPECT_NE(ReadFile(out + "/slurm/job.sh").find("#SBATCH --array=0-1"), std::string::npos);

  // 2. The status and the merged report.
  const std::string status_log = dir.path() + "/status.log";
  EXPECT_EQ(Bioforage(slurm, "campaign --slurm --status '" + out + "'", status_log, 30), 0)
      << ReadFile(status_log);
  EXPECT_NE(ReadFile(status_log).find("8/8 runs done"), std::string::npos) << ReadFile(status_log);
  const std::string report_log = dir.path() + "/report.log";
  ASSERT_EQ(Bioforage(slurm, "report '" + out + "'", report_log, kReportS), 0)
      << ReadFile(report_log);
  const std::string md = ReadFile(out + "/report.md");
  EXPECT_NE(md.find("Runs: 8 complete; 0 incomplete"), std::string::npos) << md.substr(0, 800);
  EXPECT_NE(md.find("2 shard folders of a Slurm campaign"), std::string::npos) << md.substr(0, 800);

  // 3. A lost run: submitting again runs only its shard, and only that run.
  const campaign::Run& lost = smoke.runs[1];  // index 1: shard 1
  fs::remove_all(out + "/shards/1/runs/" + lost.id);
  const auto kept = fs::last_write_time(out + "/shards/1/runs/" + smoke.runs[3].id + "/run.pb");
  const std::string again_log = dir.path() + "/again.log";
  ASSERT_EQ(Bioforage(slurm, submit, again_log, kResubmitS), 0) << ReadFile(again_log);
  EXPECT_NE(ReadFile(again_log).find("1 of 2 shards"), std::string::npos) << ReadFile(again_log);
  EXPECT_TRUE(fs::exists(out + "/shards/1/runs/" + lost.id + "/run.pb"));
  EXPECT_EQ(fs::last_write_time(out + "/shards/1/runs/" + smoke.runs[3].id + "/run.pb"), kept);
}

}  // namespace
}  // namespace bioforage::campaign
