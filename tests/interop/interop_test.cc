// Another DDS vendor on bioforage's topics: fastdds_peer, a Fast DDS 2.9 program built
// from idl/bioforage.idl by fastddsgen, joins real runs on loopback. It reads world state, Rw,
// target state and one robot's frames of a `bioforage run`; and, in a run where one robot has no
// bioforage agent, it is that robot's agent and the world obeys its motor commands.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/exit_codes.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using std::chrono::seconds;
using testing::BinDir;
using testing::ReadFile;
using testing::ScratchDir;
using testing::Start;
using testing::UniqueDomain;

// The peer's command line: the loopback profile, the domain, the mode and its flags.
std::vector<std::string> PeerArgs(int domain, const std::vector<std::string>& rest) {
  std::vector<std::string> args = {BIOFORAGE_FASTDDS_PEER,
                                   "--profile",
                                   BIOFORAGE_FASTDDS_PROFILE,
                                   "--domain",
                                   std::to_string(domain),
                                   "--timeout",
                                   "150"};
  args.insert(args.end(), rest.begin(), rest.end());
  return args;
}

TEST(InteropTest, FastDdsReadsWorldStateRwTargetStateAndFrames) {
  ScratchDir dir("interop-observe");
  const int domain = UniqueDomain();
  const config::Experiment cfg = DefaultExperiment();
  const std::string peer_log = dir.path() + "/peer.log";
  // The peer first, so it is there from the run's first tick.
  auto peer = Start(PeerArgs(domain, {"--robot", "2", "--robots", "3", "observe", "--samples", "50",
                                      "--arena-x", std::to_string(cfg.arena().width_m() / 2),
                                      "--arena-y", std::to_string(cfg.arena().height_m() / 2)}),
                    peer_log);
  // A run far longer than the peer needs (a 3-cycle run lasts about a second here, less than
  // Fast DDS's discovery may take on a loaded machine): the test interrupts it once the peer is
  // done.
  const std::string run_log = dir.path() + "/run.log";
  auto run = Start({BinDir() + "/bioforage", "run", "--robots", "3", "--cycles", "1000", "--seed",
                    "5", "--max-sim-time", "1000000", "--domain", std::to_string(domain), "--quiet",
                    "--out", dir.path() + "/out"},
                   run_log);
  ASSERT_TRUE(peer.Wait(seconds(200))) << "the peer did not finish\n" << ReadFile(peer_log);
  ASSERT_TRUE(run.Running()) << "the run ended before the peer\n" << ReadFile(run_log);
  run.Signal(SIGINT);
  EXPECT_EQ(peer.exit_code(), 0) << ReadFile(peer_log);
  const std::string log = ReadFile(peer_log);
  EXPECT_NE(log.find("image 64 x 32 (6144 bytes)"), std::string::npos) << log;
  EXPECT_NE(log.find("type bioforage::msg::WorldState"), std::string::npos) << log;
  EXPECT_NE(log.find("all bound to 127.0.0.1"), std::string::npos) << log;
  ASSERT_TRUE(run.Wait(seconds(60))) << ReadFile(run_log);
  EXPECT_EQ(run.exit_code(), kExitSigint) << ReadFile(run_log);
}

TEST(InteropTest, WorldObeysAFastDdsAgentsMotorCommands) {
  ScratchDir dir("interop-drive");
  const std::string d = std::to_string(UniqueDomain());
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  cfg.set_cycles(100);  // the test stops the run once the peer is done
  const std::string config = dir.path() + "/config.textproto";
  testing::WriteFile(config, ExperimentToText(cfg));
  const std::string bin = BinDir();
  // Robot 0 has a bioforage agent; robot 1's agent is the Fast DDS peer.
  const std::string world_log = dir.path() + "/world.log";
  auto world = Start({bin + "/world", "--config", config, "--domain", d}, world_log);
  auto supervisor =
      Start({bin + "/supervisor", "--config", config, "--domain", d, "--out", dir.path()},
            dir.path() + "/supervisor.log");
  auto agent = Start({bin + "/agent", "--config", config, "--domain", d, "--id", "0"},
                     dir.path() + "/agent-0.log");
  const std::string peer_log = dir.path() + "/peer.log";
  auto peer =
      Start(PeerArgs(std::stoi(d), {"--robot", "1", "--robots", "2", "drive", "--wheel-base",
                                    std::to_string(cfg.robot().wheel_base_m()), "--period",
                                    std::to_string(cfg.physics().control_period_s())}),
            peer_log);
  ASSERT_TRUE(peer.Wait(seconds(200))) << "the peer did not finish\n" << ReadFile(peer_log);
  EXPECT_EQ(peer.exit_code(), 0) << ReadFile(peer_log) << ReadFile(world_log);
  const std::string wlog = ReadFile(world_log);
  EXPECT_NE(wlog.find("starting with 2 of 2 agents"), std::string::npos) << wlog;
  EXPECT_NE(wlog.find("agent 1 joined"), std::string::npos) << wlog;
  EXPECT_EQ(wlog.find("dropped a command from robot 1"), std::string::npos) << wlog;
}

}  // namespace
}  // namespace bioforage
