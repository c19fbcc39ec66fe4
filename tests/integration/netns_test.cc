// A run split across three network namespaces joined by a bridge: the world and the
// supervisor in one, agents 0-1 and 2-3 in the two others, started only with `bioforage run
// --only ...` and `--peers`. Needs root and `ip netns` (skipped with a message otherwise). All
// traffic stays inside the namespaces the test makes (a fourth one holds the bridge, so the
// host's own network is not touched); they are removed when the test ends, passed or not, after
// every process in them is killed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "core/util/clock.h"
#include "process/child.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::ReadFile;
using testing::RunCommand;
using testing::UniqueDomain;
using testing::WaitForText;
using testing::WaitUntil;

// Three namespaces "<p>0".."<p>2" with 10.77.<n>.1..3 on eth0, bridged in "<p>br".
class Namespaces {
 public:
  explicit Namespaces(const std::string& log) : prefix_("bf" + std::to_string(getpid()) + "n") {
    net_ = "10.77." + std::to_string(getpid() % 200 + 20);
    std::string s = "set -e\nip netns add " + Br() + "\nip -n " + Br() +
                    " link add br0 type bridge\nip -n " + Br() + " link set br0 up\n";
    for (int i = 0; i < 3; ++i) {
      const std::string ns = Name(i), v = "v" + std::to_string(i);
      s += "ip netns add " + ns + "\nip -n " + Br() + " link add " + v +
           " type veth peer name eth0 netns " + ns + "\nip -n " + Br() + " link set " + v +
           " master br0 up\nip -n " + ns + " addr add " + Address(i) + "/24 dev eth0\nip -n " + ns +
           " link set eth0 up\nip -n " + ns + " link set lo up\n";
    }
    made_ = true;
    ok_ = RunCommand(s, log, 20) == 0;
  }
  ~Namespaces() {
    std::string s;
    for (int i = 0; i < 3; ++i) s += "ip netns del " + Name(i) + " 2>/dev/null; ";
    s += "ip netns del " + Br() + " 2>/dev/null; true";
    if (made_) RunCommand(s, "", 20);
  }
  bool ok() const { return ok_; }
  std::string Name(int i) const { return prefix_ + std::to_string(i); }
  std::string Address(int i) const { return net_ + "." + std::to_string(i + 1); }
  // Cuts (or restores) namespace i's link at the bridge.
  bool SetLink(int i, bool up) const {
    return RunCommand("ip -n " + Br() + " link set v" + std::to_string(i) + (up ? " up" : " down"),
                      "", 10) == 0;
  }

 private:
  std::string Br() const { return prefix_ + "br"; }
  std::string prefix_;
  std::string net_;
  bool made_ = false;
  bool ok_ = false;
};

// Why the test cannot run here, or "".
std::string CannotRun() {
  if (geteuid() != 0) return "needs root (ip netns add)";
  if (RunCommand("ip netns list", "", 10) != 0) return "no `ip netns` here (iproute2)";
  return "";
}

// The three parts of one run, each `bioforage run --only ...` in its namespace, outputs in
// DIR/host0 (world and supervisor), DIR/host1 (agents 0, 1), DIR/host2 (agents 2, 3).
struct SplitRun {
  std::string dir;
  std::vector<Child> hosts;
  std::string host(int i) const { return dir + "/host" + std::to_string(i); }
  std::string log(int i) const { return host(i) + ".log"; }
};

SplitRun StartSplit(const Namespaces& ns, const std::string& dir,
                    const std::vector<std::string>& args, int domain) {
  SplitRun r{dir, {}};
  std::filesystem::create_directories(dir);
  const std::vector<std::vector<std::string>> only = {
      {"world,supervisor"}, {"agents", "--ids", "0,1"}, {"agents", "--ids", "2,3"}};
  for (int i = 0; i < 3; ++i) {
    std::string peers;
    for (int j = 0; j < 3; ++j) {
      if (j != i) peers += (peers.empty() ? "" : ",") + ns.Address(j);
    }
    std::vector<std::string> argv = {"/usr/sbin/ip",          "netns", "exec",  ns.Name(i),
                                     BinDir() + "/bioforage", "run",   "--only"};
    argv.insert(argv.end(), only[i].begin(), only[i].end());
    for (const std::string& a :
         {std::string("--domain"), std::to_string(domain), std::string("--peers"), peers,
          std::string("--out"), r.host(i), std::string("--no-pictures"), std::string("--quiet")}) {
      argv.push_back(a);
    }
    argv.insert(argv.end(), args.begin(), args.end());
    r.hosts.push_back(testing::Start(argv, r.log(i)));
  }
  return r;
}

// Waits up to `timeout_s` for every host's launcher to end; true if they all exited 0.
::testing::AssertionResult AllEnded(SplitRun& r, double timeout_s) {
  const double deadline = NowSeconds() + timeout_s;
  for (int i = 0; i < 3; ++i) {
    const double left = std::max(0.0, deadline - NowSeconds());
    if (!r.hosts[i].Wait(std::chrono::milliseconds(static_cast<long>(left * 1000)))) {
      return ::testing::AssertionFailure() << "host " << i << " still runs; " << ReadFile(r.log(i));
    }
    if (r.hosts[i].exit_code() != kExitOk) {
      return ::testing::AssertionFailure()
             << "host " << i << ": " << DescribeStatus(r.hosts[i].status()) << "\n"
             << ReadFile(r.log(i)) << ReadFile(r.host(i) + "/logs/world.log");
    }
  }
  return ::testing::AssertionSuccess();
}

// The robots of the events.csv retrievals after `tick`.
std::set<int> RetrieversAfter(const std::string& events, long long tick) {
  std::set<int> out;
  std::istringstream in(events);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("retrieval,", 0) != 0) continue;
    std::vector<std::string> f;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    if (f.size() > 4 && std::stoll(f[2]) > tick) out.insert(std::stoi(f[4]));
  }
  return out;
}

// The tick in the world log's "agent N joined at tick T: back after ..." line, or -1.
long long BackTick(const std::string& world_log, int robot) {
  const std::string key = "agent " + std::to_string(robot) + " joined at tick ";
  std::istringstream in(world_log);
  for (std::string line; std::getline(in, line);) {
    const size_t at = line.find(key);
    if (at != std::string::npos && line.find(": back after") != std::string::npos) {
      return std::stoll(line.substr(at + key.size()));
    }
  }
  return -1;
}

TEST(IntegrationNetnsTest, ASplitRunGivesTheLoopbackEventsAndAgentsRejoinAfterAnOutage) {
  if (const std::string why = CannotRun(); !why.empty()) GTEST_SKIP() << why;
  testing::ScratchDir dir("netns");
  Namespaces ns(dir.path() + "/netns.log");
  ASSERT_TRUE(ns.ok()) << ReadFile(dir.path() + "/netns.log");
  const std::vector<std::string> run = {"--robots", "4", "--seed", "1", "--max-sim-time", "2000"};

  // 1. Three cycles split across the namespaces give the loopback run's events.
  std::string loop_args;
  for (const std::string& a : run) loop_args += " " + a;
  ASSERT_EQ(RunCommand(BinDir() + "/bioforage run" + loop_args + " --cycles 3 --quiet " +
                           "--no-pictures --domain " + std::to_string(UniqueDomain()) + " --out " +
                           dir.path() + "/loop",
                       dir.path() + "/loop.log", 40),
            kExitOk)
      << ReadFile(dir.path() + "/loop.log");
  std::vector<std::string> three = run;
  three.insert(three.end(), {"--cycles", "3"});
  {
    SplitRun r = StartSplit(ns, dir.path() + "/split", three, UniqueDomain());
    ASSERT_TRUE(AllEnded(r, 40));
    EXPECT_EQ(ReadFile(r.host(0) + "/events.csv"), ReadFile(dir.path() + "/loop/events.csv"));
    EXPECT_NE(ReadFile(r.host(1) + "/logs/agent-0.log").find("peers"), std::string::npos);
  }

  // 2. Agents 2 and 3 cut off for longer than agent_timeout_s (3 s) and the DDS lease (3 s).
  std::vector<std::string> longer = run;
  longer.insert(longer.end(), {"--cycles", "8"});
  SplitRun r = StartSplit(ns, dir.path() + "/outage", longer, UniqueDomain());
  const std::string world_log = r.host(0) + "/logs/world.log";
  ASSERT_TRUE(WaitForText(r.host(0) + "/events.csv", "rw,1,", 30)) << ReadFile(r.log(0));
  ASSERT_TRUE(ns.SetLink(2, false));
  // Both robots stop (silent past the deadline, or DDS lost their writers); the link stays down
  // until then, longer than agent_timeout_s.
  auto stopped = [&](int robot) {
    const std::string log = ReadFile(world_log);
    return log.find("agent " + std::to_string(robot) + " silent") != std::string::npos ||
           log.find("agent " + std::to_string(robot) + " is gone") != std::string::npos;
  };
  EXPECT_TRUE(WaitUntil([&] { return stopped(2) && stopped(3); }, 10, &r.hosts[0]))
      << ReadFile(world_log);
  EXPECT_FALSE(stopped(0) || stopped(1)) << ReadFile(world_log);
  ASSERT_TRUE(ns.SetLink(2, true));
  // Both come back by themselves and the run completes.
  EXPECT_TRUE(WaitUntil(
      [&] {
        const std::string log = ReadFile(world_log);
        return BackTick(log, 2) >= 0 && BackTick(log, 3) >= 0;
      },
      20, &r.hosts[0]))
      << ReadFile(world_log);
  ASSERT_TRUE(AllEnded(r, 60));
  const std::string world = ReadFile(world_log);
  for (int robot : {2, 3}) {
    EXPECT_NE(ReadFile(r.host(2) + "/logs/agent-" + std::to_string(robot) + ".log")
                  .find("thresholds kept"),
              std::string::npos);
  }
  // What happened, for the test's output: the world's lines about agents 2 and 3.
  std::istringstream lines(world);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("agent 2 ") != std::string::npos || line.find("agent 3 ") != std::string::npos) {
      std::printf("world: %s\n", line.c_str());
    }
  }
  const long long back = std::max(BackTick(world, 2), BackTick(world, 3));
  ASSERT_GE(back, 0) << world;
  const std::set<int> after = RetrieversAfter(ReadFile(r.host(0) + "/events.csv"), back);
  EXPECT_TRUE(after.count(2) > 0 || after.count(3) > 0)
      << "no retrieval by robot 2 or 3 after tick " << back << "\n"
      << ReadFile(r.host(0) + "/events.csv");
}

}  // namespace
}  // namespace bioforage
