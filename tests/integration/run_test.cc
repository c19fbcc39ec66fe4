// Multi-process integration tests: the real world, supervisor and agent executables, started by
// the real launcher, over real Cyclone DDS on loopback, each test on its own domain.
#include <bioforage.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>
#include <thread>

#include "transport/dds.h"
#include "process/process.h"
#include "transport/topics.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;
using testing::UniqueDomain;

std::string Launcher() { return BinDir() + "/bioforage"; }

int CountLines(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
  return n;
}

// Runs `bioforage run` with the given arguments on a fresh domain; returns its exit code.
int RunLauncher(const std::string& args, const std::string& out, const std::string& log) {
  return RunCommand(Launcher() + " run " + args + " --out " + out + " --domain " +
                        std::to_string(UniqueDomain()) + " --quiet --max-sim-time 2000",
                    log);
}

TEST(IntegrationRunTest, FourRobotsCompleteTheRequestedCycles) {
  ScratchDir dir("run");
  const std::string out = dir.path() + "/out";
  ASSERT_EQ(RunLauncher("--robots 4 --cycles 3 --seed 1", out, dir.path() + "/launcher.log"), 0)
      << ReadFile(dir.path() + "/launcher.log");
  // Six processes, six logs.
  for (const char* name : {"world", "supervisor", "agent-0", "agent-1", "agent-2", "agent-3"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/logs/" + name + ".log")) << name;
  }
  const std::string events = ReadFile(out + "/events.csv");
  EXPECT_EQ(CountLines(events, "rw,"), 3) << events;
  // Each cycle retrieves the four targets in the sequence's order, B-Y-R-V.
  EXPECT_EQ(CountLines(events, "retrieval,"), 12) << events;
  EXPECT_NE(events.find("retrieval,1,"), std::string::npos);
  const std::regex order(
      "retrieval,1,[0-9]+,[0-9.]+,[0-9],0,B,0,\n"
      "retrieval,1,[0-9]+,[0-9.]+,[0-9],1,Y,1,\n"
      "retrieval,1,[0-9]+,[0-9.]+,[0-9],2,R,2,\n"
      "retrieval,1,[0-9]+,[0-9.]+,[0-9],3,V,3,\n"
      "rw,1,");
  EXPECT_TRUE(std::regex_search(events, order)) << events;

  const std::string summary = ReadFile(out + "/summary.json");
  EXPECT_NE(summary.find("\"cycles_completed\": 3"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"finished\": true"), std::string::npos);
  EXPECT_NE(summary.find("\"seed\": 1"), std::string::npos);
  EXPECT_NE(summary.find("\"robot_count\": 4"), std::string::npos);
  EXPECT_NE(summary.find("\"thresholds\": {\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"solution\": \"R_"), std::string::npos) << summary;
  // Every agent reported its thresholds after the last Rw.
  EXPECT_EQ(CountLines(summary, "      \"telemetry_cycle\": 3"), 4) << summary;

  // The record reads back and ends with the End entry.
  const std::string printed = dir.path() + "/record.txt";
  ASSERT_EQ(RunCommand(Launcher() + " record " + out + "/run.pb", printed), 0);
  const std::string record = ReadFile(printed);
  EXPECT_EQ(record.rfind("header {", 0), 0u);
  EXPECT_EQ(CountLines(record, "cycle {"), 3);
  EXPECT_EQ(CountLines(record, "telemetry {"), 12);
  EXPECT_NE(record.find("end { cycles_completed: 3"), std::string::npos) << record.substr(0, 400);
}

TEST(IntegrationRunTest, SameSeedGivesIdenticalEvents) {
  ScratchDir dir("det");
  const std::string a = dir.path() + "/a";
  const std::string b = dir.path() + "/b";
  ASSERT_EQ(RunLauncher("--robots 3 --cycles 2 --seed 7", a, dir.path() + "/a.log"), 0)
      << ReadFile(dir.path() + "/a.log");
  ASSERT_EQ(RunLauncher("--robots 3 --cycles 2 --seed 7", b, dir.path() + "/b.log"), 0)
      << ReadFile(dir.path() + "/b.log");
  const std::string ea = ReadFile(a + "/events.csv");
  EXPECT_EQ(CountLines(ea, "rw,"), 2);
  EXPECT_EQ(ea, ReadFile(b + "/events.csv"));
  // A different seed starts the robots elsewhere, so the events differ.
  const std::string c = dir.path() + "/c";
  ASSERT_EQ(RunLauncher("--robots 3 --cycles 2 --seed 8", c, dir.path() + "/c.log"), 0);
  EXPECT_NE(ea, ReadFile(c + "/events.csv"));
}

TEST(IntegrationRunTest, KilledAgentDoesNotStopTheRun) {
  ScratchDir dir("kill");
  const std::string out = dir.path() + "/out";
  ASSERT_EQ(RunLauncher("--robots 4 --cycles 3 --seed 2 --kill-agent 1@1", out,
                        dir.path() + "/launcher.log"),
            0)
      << ReadFile(dir.path() + "/launcher.log");
  const std::string events = ReadFile(out + "/events.csv");
  EXPECT_EQ(CountLines(events, "rw,"), 3);
  const std::string world = ReadFile(out + "/logs/world.log");
  EXPECT_NE(world.find("agent 1 "), std::string::npos) << world;
  EXPECT_TRUE(world.find("agent 1 is gone") != std::string::npos ||
              world.find("agent 1 silent") != std::string::npos)
      << world;
  // After the kill (during cycle 2 at the latest), robot 1 retrieves nothing more.
  std::istringstream in(events);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("retrieval,3,", 0) == 0) {
      EXPECT_EQ(line.find("retrieval,3,", 0), 0u);
      std::vector<std::string> cols;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
      ASSERT_GE(cols.size(), 5u);
      EXPECT_NE(cols[4], "1") << line;
    }
  }
  EXPECT_NE(ReadFile(out + "/summary.json").find("\"cycles_completed\": 3"), std::string::npos);
}

TEST(IntegrationRunTest, RestartedAgentRejoins) {
  ScratchDir dir("rejoin");
  const std::string out = dir.path() + "/out";
  const int domain = UniqueDomain();
  // The launcher kills agent 0 after the first Rw; this test then starts a new agent 0.
  const pid_t launcher = fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    const std::string log = dir.path() + "/launcher.log";
    freopen(log.c_str(), "w", stderr);
    const std::string exe = Launcher();
    const std::string d = std::to_string(domain);
    execl(exe.c_str(), exe.c_str(), "run", "--robots", "2", "--cycles", "4", "--seed", "3",
          "--kill-agent", "0@1", "--max-sim-time", "2000", "--out", out.c_str(), "--domain",
          d.c_str(), "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string world_log = out + "/logs/world.log";
  const double start = NowSeconds();
  while (ReadFile(world_log).find("agent 0 is gone") == std::string::npos &&
         ReadFile(world_log).find("agent 0 silent") == std::string::npos &&
         NowSeconds() - start < 240) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_LT(NowSeconds() - start, 240) << ReadFile(world_log);
  const std::string agent = BinDir() + "/agent --id 0 --config " + out +
                            "/config.textproto --domain " + std::to_string(domain) + " > " +
                            dir.path() + "/agent0-again.log 2>&1 &";
  ASSERT_EQ(RunCommand(agent), 0);
  int status = 0;
  ASSERT_EQ(waitpid(launcher, &status, 0), launcher);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << ReadFile(dir.path() + "/launcher.log");
  EXPECT_NE(ReadFile(world_log).find("agent 0 joined at tick"), std::string::npos)
      << ReadFile(world_log);
  EXPECT_NE(ReadFile(dir.path() + "/agent0-again.log").find("first frame"), std::string::npos);
  EXPECT_EQ(CountLines(ReadFile(out + "/events.csv"), "rw,"), 4);
}

TEST(IntegrationRunTest, BadConfigExitsWithTwoAndSaysWhere) {
  ScratchDir dir("bad");
  const std::string config = dir.path() + "/bad.textproto";
  testing::WriteFile(config,
                     "robots: 3\n"
                     "target { colour: BLUE position { x: 0 y: 0 } }\n"
                     "sequence: \"B-Y\"\n");
  const std::string log = dir.path() + "/log";
  EXPECT_EQ(RunCommand(Launcher() + " run --config " + config + " --out " + dir.path() + "/o", log),
            2);
  EXPECT_NE(ReadFile(log).find(config + ":3: sequence names yellow (Y) but no target has that "
                                        "colour"),
            std::string::npos)
      << ReadFile(log);
  EXPECT_EQ(RunCommand(Launcher() + " run --robots -1", log), 2);
  EXPECT_NE(ReadFile(log).find("robots must be at least 1"), std::string::npos) << ReadFile(log);
  EXPECT_EQ(RunCommand(Launcher() + " run --bogus", log), 2);
  EXPECT_NE(ReadFile(log).find("unknown option --bogus"), std::string::npos);
  // Each executable alone rejects bad input the same way.
  EXPECT_EQ(RunCommand(BinDir() + "/world --config " + config, log), 2);
  EXPECT_NE(ReadFile(log).find(config + ":3:"), std::string::npos);
  EXPECT_EQ(RunCommand(BinDir() + "/agent --id 9", log), 2);
  EXPECT_NE(ReadFile(log).find("--id must be in 0..3"), std::string::npos) << ReadFile(log);
  EXPECT_EQ(RunCommand(BinDir() + "/supervisor", log), 2);
}

TEST(IntegrationRunTest, WorldGoneMakesTheOthersExitWithAMessage) {
  ScratchDir dir("gone");
  const std::string config = dir.path() + "/c.textproto";
  testing::WriteFile(config, ReadFile(testing::SourceDir() + "/configs/default.textproto") +
                                 "timing { peer_timeout_s: 2 startup_timeout_s: 3 }\n");
  const int domain = UniqueDomain();
  const std::string d = std::to_string(domain);
  const std::string bin = BinDir();
  // A supervisor and an agent with no world: both give up after the startup timeout.
  const std::string sup_log = dir.path() + "/sup.log";
  const std::string agent_log = dir.path() + "/agent.log";
  const double start = NowSeconds();
  ASSERT_EQ(RunCommand("(" + bin + "/supervisor --config " + config + " --domain " + d + " --out " +
                       dir.path() + "/o > " + sup_log + " 2>&1; echo $? > " + dir.path() +
                       "/sup.rc) & " + bin + "/agent --id 0 --config " + config + " --domain " + d +
                       " > " + agent_log + " 2>&1; echo $? > " + dir.path() + "/agent.rc; wait"),
            0);
  EXPECT_LT(NowSeconds() - start, 20.0);
  EXPECT_EQ(ReadFile(dir.path() + "/sup.rc"), "1\n");
  EXPECT_EQ(ReadFile(dir.path() + "/agent.rc"), "1\n");
  EXPECT_NE(ReadFile(sup_log).find("the world is gone"), std::string::npos) << ReadFile(sup_log);
  EXPECT_NE(ReadFile(agent_log).find("the world is gone"), std::string::npos)
      << ReadFile(agent_log);
  // A world with no supervisor gives up too.
  const std::string world_log = dir.path() + "/world.log";
  EXPECT_EQ(RunCommand(bin + "/world --config " + config + " --domain " + d, world_log), 1);
  EXPECT_NE(ReadFile(world_log).find("no supervisor"), std::string::npos) << ReadFile(world_log);
}

// Starts `bioforage run ARGS` in the background; returns its pid.
pid_t StartLauncher(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    freopen(log.c_str(), "w", stderr);
    std::vector<char*> argv;
    const std::string exe = Launcher();
    argv.push_back(const_cast<char*>(exe.c_str()));
    argv.push_back(const_cast<char*>("run"));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

bool WaitForText(const std::string& path, const std::string& text, double seconds) {
  const double start = NowSeconds();
  while (NowSeconds() - start < seconds) {
    if (ReadFile(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(IntegrationRunTest, BadCommandSamplesAreDroppedCountedAndLogged) {
  ScratchDir dir("badcmd");
  const std::string out = dir.path() + "/out";
  const int domain = UniqueDomain();
  const pid_t launcher =
      StartLauncher({"--robots", "2", "--cycles", "3", "--seed", "4", "--max-sim-time", "2000",
                     "--realtime", "--out", out, "--domain", std::to_string(domain), "--quiet"},
                    dir.path() + "/launcher.log");
  ASSERT_GT(launcher, 0);
  const std::string world_log = out + "/logs/world.log";
  ASSERT_TRUE(WaitForText(world_log, "starting with 2 of 2 agents", 60)) << ReadFile(world_log);
  {
    // A rogue writer on the run's domain: an unknown robot, a stale tick, a future tick.
    dds::Participant p(domain);
    dds::Topic<bioforage_msg_MotorCommand> t(p, &bioforage_msg_MotorCommand_desc,
                                             topics::kMotorCommand);
    dds::Writer<bioforage_msg_MotorCommand> w(p, t, topics::LockstepQos());
    bioforage_msg_MotorCommand c{};
    c.robot_id = 99;
    c.tick = 1;
    w.Write(c);
    c.robot_id = -5;
    w.Write(c);
    EXPECT_TRUE(WaitForText(world_log, "dropped a command from robot 99", 10))
        << ReadFile(world_log);
    EXPECT_TRUE(WaitForText(world_log, "dropped a command from robot -5", 10));
    dds_wait_for_acks(w.handle(), DDS_SECS(2));
  }
  // The run stops early by --realtime pacing; interrupt it (Ctrl-C) and check the clean stop.
  kill(launcher, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(launcher, &status, 0), launcher);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << ReadFile(dir.path() + "/launcher.log");
  EXPECT_NE(ReadFile(dir.path() + "/launcher.log").find("interrupted"), std::string::npos);
  // Every process of the run is gone, and each said why.
  const std::string processes = ReadFile(out + "/processes.txt");
  std::istringstream in(processes);
  int listed = 0;
  for (std::string name, pid; in >> name >> pid;) {
    ++listed;
    EXPECT_NE(kill(std::stoi(pid), 0), 0) << name << " still running";
  }
  EXPECT_EQ(listed, 4);
  EXPECT_NE(ReadFile(world_log).find("stopped by signal 15"), std::string::npos)
      << ReadFile(world_log);
  // What was recorded before the stop is kept: the record reads back and ends "interrupted".
  const std::string printed = dir.path() + "/record.txt";
  ASSERT_EQ(RunCommand(Launcher() + " record " + out + "/run.pb --only end", printed), 0);
  EXPECT_NE(ReadFile(printed).find("reason: \"interrupted\""), std::string::npos)
      << ReadFile(printed);
}

TEST(IntegrationRunTest, NonFiniteWheelSpeedsHoldTheRobotAndAreLogged) {
  // A fake agent 1 answers every frame with NaN speeds; the run must go on (robot 1 holds
  // still, and the world logs it) while agent 0 does the work.
  ScratchDir dir("nan");
  const std::string config = dir.path() + "/c.textproto";
  testing::WriteFile(config, ReadFile(testing::SourceDir() + "/configs/default.textproto") +
                                 "max_sim_time_s: 120\n");
  const int domain = UniqueDomain();
  const std::string d = std::to_string(domain);
  const std::string bin = BinDir();
  ASSERT_EQ(RunCommand("sed -i 's/^robots: 4/robots: 2/; s/^cycles: 5/cycles: 1/' " + config), 0);
  const std::string launch = "(" + bin + "/world --config " + config + " --domain " + d + " > " +
                             dir.path() + "/world.log 2>&1 &) ; (" + bin + "/supervisor --config " +
                             config + " --domain " + d + " --out " + dir.path() + "/o > " +
                             dir.path() + "/sup.log 2>&1 &) ; " + bin + "/agent --id 0 --config " +
                             config + " --domain " + d + " > " + dir.path() + "/agent0.log 2>&1 &";
  ASSERT_EQ(RunCommand(launch), 0);
  dds::Participant p(domain);
  dds::Topic<bioforage_msg_SensorFrame> ft(p, &bioforage_msg_SensorFrame_desc,
                                           topics::kSensorFrame);
  dds::Topic<bioforage_msg_MotorCommand> ct(p, &bioforage_msg_MotorCommand_desc,
                                            topics::kMotorCommand);
  dds::Reader<bioforage_msg_SensorFrame> frames(p, ft, topics::SensorFrameQos(1));
  dds::Writer<bioforage_msg_MotorCommand> commands(p, ct, topics::LockstepQos());
  bioforage_msg_MotorCommand c{};
  c.robot_id = 1;
  c.tick = -1;
  commands.Write(c);
  bool finished = false;
  const double start = NowSeconds();
  while (!finished && NowSeconds() - start < 120) {
    frames.Wait(std::chrono::milliseconds(100));
    frames.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds_sample_info_t&) {
      if (f == nullptr) return;
      if (f->finished) finished = true;
      c.tick = f->tick;
      c.left_mps = std::nan("");
      c.right_mps = 0.1;
      commands.Write(c);
    });
  }
  EXPECT_TRUE(finished) << ReadFile(dir.path() + "/world.log");
  EXPECT_TRUE(WaitForText(dir.path() + "/world.log", "non-finite wheel speeds", 5))
      << ReadFile(dir.path() + "/world.log");
  // The run ends normally (here by its max simulated time: one robot alone is slow).
  EXPECT_TRUE(WaitForText(dir.path() + "/sup.log", "Rw cycles in", 10))
      << ReadFile(dir.path() + "/sup.log");
  // Robot 1 never moved: every retrieval is robot 0's.
  const std::string events = ReadFile(dir.path() + "/o/events.csv");
  EXPECT_GE(CountLines(events, "retrieval,1,"), 1) << events;
  EXPECT_FALSE(std::regex_search(events, std::regex("retrieval,[0-9]+,[0-9]+,[0-9.]+,1,")))
      << events;
}

}  // namespace
}  // namespace bioforage
