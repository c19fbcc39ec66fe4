// Multi-process integration tests: the real world, supervisor and agent executables, started by
// the real launcher, over real Cyclone DDS on loopback, each test on its own domain. Every
// process a test starts is a Child (process/child.h): killed with its group when the test ends,
// passed or not. Every wait is for a state (a line in a log, a process ending) with a deadline,
// and a test's deadlines add up to less than its ctest timeout (600 s).
#include <bioforage.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/exit_codes.h"
#include "core/record_io.h"
#include "core/util/clock.h"
#include "process/child.h"
#include "tests/util/test_util.h"
#include "transport/dds.h"
#include "transport/topics.h"

namespace bioforage {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::BinDir;
using testing::CountLines;
using testing::CountLinesContaining;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;
using testing::UniqueDomain;
using testing::WaitForText;

std::string Launcher() { return BinDir() + "/bioforage"; }

// Runs `bioforage run` with the given arguments on a fresh domain; returns its exit code.
int RunLauncher(const std::string& args, const std::string& out, const std::string& log,
                double timeout_s = 150) {
  return RunCommand(Launcher() + " run " + args + " --out " + out + " --domain " +
                        std::to_string(UniqueDomain()) + " --quiet --max-sim-time 2000",
                    log, timeout_s);
}

// Starts `bioforage run ARGS` in its own process group, output to `log`.
Child StartLauncher(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {Launcher(), "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  return testing::Start(argv, log);
}

// The run's record entries by kind.
struct Recorded {
  std::vector<record::Retrieval> retrievals;
  std::vector<record::Cycle> cycles;
  std::vector<record::Telemetry> telemetry;
  record::End end;
  bool complete = false;
};

Recorded ReadRun(const std::string& out) {
  Recorded r;
  r.complete = ReadRecord(out + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_retrieval()) r.retrievals.push_back(e.retrieval());
    if (e.has_cycle()) r.cycles.push_back(e.cycle());
    if (e.has_telemetry()) r.telemetry.push_back(e.telemetry());
    if (e.has_end()) r.end = e.end();
  });
  return r;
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
  EXPECT_EQ(CountLines(ReadFile(out + "/events.csv"), "rw,"), 3);
  const Recorded rec = ReadRun(out);
  EXPECT_TRUE(rec.complete);
  ASSERT_EQ(rec.cycles.size(), 3u);
  // Each cycle retrieves the four targets in the sequence's order, B-Y-R-V.
  ASSERT_EQ(rec.retrievals.size(), 12u);
  const std::string letters = "BYRV";
  for (size_t i = 0; i < rec.retrievals.size(); ++i) {
    const record::Retrieval& r = rec.retrievals[i];
    EXPECT_EQ(r.cycle(), static_cast<int>(i / 4)) << r.DebugString();
    EXPECT_EQ(r.sequence_pos(), static_cast<int>(i % 4)) << r.DebugString();
    EXPECT_EQ(r.target(), static_cast<int>(i % 4)) << r.DebugString();
    EXPECT_LE(r.tick(), rec.cycles[i / 4].tick());
  }
  EXPECT_EQ(rec.end.cycles_completed(), 3);
  // Every agent reported its thresholds after each Rw.
  EXPECT_EQ(rec.telemetry.size(), 12u);

  const nlohmann::json summary = testing::ReadJson(out + "/summary.json");
  EXPECT_EQ(summary.at("cycles_completed"), 3) << summary.dump(2);
  EXPECT_EQ(summary.at("finished"), true);
  EXPECT_EQ(summary.at("seed"), 1);
  EXPECT_EQ(summary.at("robot_count"), 4);
  EXPECT_EQ(summary.at("solution").get<std::string>().rfind("R_", 0), 0u) << summary.dump(2);
  ASSERT_EQ(summary.at("robots").size(), 4u);
  for (const nlohmann::json& robot : summary.at("robots")) {
    EXPECT_EQ(robot.at("telemetry_cycle"), 3) << robot.dump(2);
    EXPECT_EQ(robot.at("thresholds").size(), 4u) << robot.dump(2);
  }

  // The record prints back and ends with the End entry.
  const std::string printed = dir.path() + "/record.txt";
  ASSERT_EQ(RunCommand(Launcher() + " record " + out + "/run.pb", printed, 60), 0);
  const std::string text = ReadFile(printed);
  EXPECT_EQ(text.rfind("header {", 0), 0u);
  EXPECT_EQ(CountLines(text, "cycle {"), 3);
  EXPECT_EQ(CountLines(text, "telemetry {"), 12);
  EXPECT_NE(text.find("end { cycles_completed: 3"), std::string::npos) << text.substr(0, 400);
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
  EXPECT_NE(ReadFile(dir.path() + "/launcher.log").find("killed agent 1"), std::string::npos);
  const std::string world = ReadFile(out + "/logs/world.log");
  EXPECT_TRUE(world.find("agent 1 is gone") != std::string::npos ||
              world.find("agent 1 silent") != std::string::npos)
      << world;
  const Recorded rec = ReadRun(out);
  EXPECT_EQ(rec.cycles.size(), 3u);
  EXPECT_EQ(rec.end.cycles_completed(), 3);
  // Killed after Rw 1 (during cycle 2 at the latest), robot 1 retrieves nothing in cycle 3.
  int third_cycle = 0;
  for (const record::Retrieval& r : rec.retrievals) {
    if (r.cycle() < 2) continue;
    ++third_cycle;
    EXPECT_NE(r.robot_id(), 1) << r.DebugString();
  }
  EXPECT_EQ(third_cycle, 4);
  EXPECT_EQ(testing::ReadJson(out + "/summary.json").at("cycles_completed"), 3);
}

TEST(IntegrationRunTest, RestartedAgentRejoins) {
  ScratchDir dir("rejoin");
  const std::string out = dir.path() + "/out";
  const std::string d = std::to_string(UniqueDomain());
  const std::string world_log = out + "/logs/world.log";
  // The launcher kills agent 0 after the first Rw of twenty; this test then starts a new agent
  // 0 and waits for the world to take it back while the run still has cycles to go (here the
  // rejoin takes 2-5 s, DDS discovery included, about 7 of the 19 cycles left).
  Child launcher =
      StartLauncher({"--robots", "2", "--cycles", "20", "--seed", "3", "--kill-agent", "0@1",
                     "--max-sim-time", "4000", "--out", out, "--domain", d, "--quiet"},
                    dir.path() + "/launcher.log");
  const bool gone = WaitForText(world_log, "agent 0 is gone", 120, &launcher) ||
                    WaitForText(world_log, "agent 0 silent", 10, &launcher);
  ASSERT_TRUE(gone) << ReadFile(world_log) << ReadFile(dir.path() + "/launcher.log");
  Child again = testing::Start(
      {BinDir() + "/agent", "--id", "0", "--config", out + "/config.textproto", "--domain", d,
       "--calibration", out + "/calibration.txt"},  // as the launcher starts it: no calibrating
      dir.path() + "/agent0-again.log");
  // The rejoin is the second "agent 0 joined" line, after the one at the start.
  const double start = NowSeconds();
  bool rejoined = false;
  while (!rejoined && NowSeconds() - start < 90 && launcher.Running()) {
    const std::string log = ReadFile(world_log);
    const size_t gone_line = log.find("agent 0 is gone") != std::string::npos
                                 ? log.find("agent 0 is gone")
                                 : log.find("agent 0 silent");
    rejoined = log.find("agent 0 joined at tick", gone_line) != std::string::npos;
    if (!rejoined) launcher.Wait(milliseconds(20));
  }
  ASSERT_TRUE(rejoined) << (launcher.Running() ? "no rejoin within 90 s\n"
                                               : "the run ended before agent 0 rejoined\n")
                        << ReadFile(world_log);
  ASSERT_TRUE(launcher.Wait(seconds(200))) << ReadFile(world_log);
  EXPECT_EQ(launcher.exit_code(), kExitOk) << ReadFile(dir.path() + "/launcher.log");
  EXPECT_NE(ReadFile(dir.path() + "/agent0-again.log").find("first frame"), std::string::npos);
  const Recorded rec = ReadRun(out);
  EXPECT_EQ(rec.cycles.size(), 20u);
  // The new agent 0 reported thresholds after Rw cycles of the run.
  bool reported = false;
  for (const record::Telemetry& t : rec.telemetry) reported |= t.robot_id() == 0 && t.cycle() > 1;
  EXPECT_TRUE(reported);
  EXPECT_TRUE(again.Wait(seconds(30)));  // it ends with the run
}

TEST(IntegrationRunTest, BadConfigExitsWithTwoAndSaysWhere) {
  ScratchDir dir("bad");
  const std::string config = dir.path() + "/bad.textproto";
  testing::WriteFile(config,
                     "robots: 3\n"
                     "target { colour: BLUE position { x: 0 y: 0 } }\n"
                     "sequence: \"B-Y\"\n");
  const std::string log = dir.path() + "/log";
  EXPECT_EQ(
      RunCommand(Launcher() + " run --config " + config + " --out " + dir.path() + "/o", log, 60),
      kExitBadInput);
  EXPECT_NE(ReadFile(log).find(config + ":3: sequence names yellow (Y) but no target has that "
                                        "colour"),
            std::string::npos)
      << ReadFile(log);
  EXPECT_EQ(RunCommand(Launcher() + " run --robots -1", log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find("robots must be at least 1"), std::string::npos) << ReadFile(log);
  EXPECT_EQ(RunCommand(Launcher() + " run --bogus", log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find("--bogus"), std::string::npos) << ReadFile(log);
  EXPECT_EQ(RunCommand(Launcher() + " run --until-stable -3", log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find("--until-stable"), std::string::npos) << ReadFile(log);
  EXPECT_EQ(RunCommand(Launcher() + " run --kill-agent 7@1", log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find("--kill-agent 7@1: fault 1 ('kill agent-7 @cycle 1'): no robot 7"),
            std::string::npos)
      << ReadFile(log);
  // Each executable alone rejects bad input the same way.
  EXPECT_EQ(RunCommand(BinDir() + "/world --config " + config, log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find(config + ":3:"), std::string::npos);
  EXPECT_EQ(RunCommand(BinDir() + "/agent --id 9", log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find("--id must be in 0..3"), std::string::npos) << ReadFile(log);
  EXPECT_EQ(RunCommand(BinDir() + "/supervisor", log, 60), kExitBadInput);
}

// A value only an agent used to check (it then exited 1 at start, the run went on without agents
// and ended stalled) is refused by the launcher at load: exit 2, the file and line, and nothing
// started: no output folder, no logs, no process. Bad --out and --peers values likewise.
TEST(IntegrationRunTest, AnAgentsValueIsRefusedBeforeAnyProcessStarts) {
  ScratchDir dir("sat-value");
  const std::string config = dir.path() + "/sat.textproto";
  testing::WriteFile(
      config, testing::ReplaceOnce(ReadFile(testing::DataDir() + "/default.textproto"), "\nbrain {",
                                   "\nbrain { vision_saturation_px: -3"));
  const std::string text = ReadFile(config);
  const std::string line = std::to_string(
      std::count(text.begin(), text.begin() + text.find("vision_saturation_px"), '\n') + 1);
  const std::string log = dir.path() + "/log";
  const std::string out = dir.path() + "/out";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(RunLauncher("--config " + config + " --cycles 2", out, log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find(config + ":" + line +
                               ": brain.vision_saturation_px must be in (0, 1048576] px, got -3"),
            std::string::npos)
      << ReadFile(log);
  EXPECT_FALSE(std::filesystem::exists(out)) << "a process was started";
  EXPECT_EQ(ReadFile(log).find("exited"), std::string::npos) << ReadFile(log);
  EXPECT_LT(std::chrono::steady_clock::now() - start, seconds(20));
  // --out "": an empty folder name, not a default folder.
  EXPECT_EQ(RunCommand(Launcher() + " run --cycles 1 --out ''", log, 60), kExitBadInput);
  EXPECT_NE(ReadFile(log).find("--out"), std::string::npos) << ReadFile(log);
  // An uncreatable --out names the folder and the reason.
  EXPECT_EQ(RunCommand(Launcher() + " run --cycles 1 --quiet --out /dev/null/x", log, 60),
            kExitBadInput);
  EXPECT_NE(ReadFile(log).find("--out /dev/null/x: cannot create /dev/null/x: Not a directory"),
            std::string::npos)
      << ReadFile(log);
  // --peers ,, is an empty host, and the flag after it stays a flag.
  EXPECT_EQ(RunCommand(Launcher() + " run --cycles 1 --peers ,, --quiet --out " + out, log, 60),
            kExitBadInput);
  EXPECT_NE(ReadFile(log).find("--peers: an empty host in ',,'"), std::string::npos)
      << ReadFile(log);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(IntegrationRunTest, WorldGoneMakesTheOthersExitWithAMessage) {
  ScratchDir dir("gone");
  const std::string config = dir.path() + "/c.textproto";
  testing::WriteFile(config, ReadFile(testing::DataDir() + "/default.textproto") +
                                 "timing { peer_timeout_s: 2 startup_timeout_s: 3 }\n");
  const std::string d = std::to_string(UniqueDomain());
  const std::string bin = BinDir();
  // A supervisor and an agent with no world: both give up after the startup timeout.
  const double start = NowSeconds();
  Child sup = testing::Start(
      {bin + "/supervisor", "--config", config, "--domain", d, "--out", dir.path() + "/o"},
      dir.path() + "/sup.log");
  Child agent = testing::Start({bin + "/agent", "--id", "0", "--config", config, "--domain", d},
                               dir.path() + "/agent.log");
  ASSERT_TRUE(sup.Wait(seconds(60)));
  ASSERT_TRUE(agent.Wait(seconds(30)));
  EXPECT_LT(NowSeconds() - start, 20.0);
  EXPECT_EQ(sup.exit_code(), kExitFailure);
  EXPECT_EQ(agent.exit_code(), kExitFailure);
  EXPECT_NE(ReadFile(dir.path() + "/sup.log").find("the world is gone"), std::string::npos)
      << ReadFile(dir.path() + "/sup.log");
  EXPECT_NE(ReadFile(dir.path() + "/agent.log").find("the world is gone"), std::string::npos)
      << ReadFile(dir.path() + "/agent.log");
  // A world with no supervisor gives up too.
  const std::string world_log = dir.path() + "/world.log";
  EXPECT_EQ(RunCommand(bin + "/world --config " + config + " --domain " + d, world_log, 60),
            kExitFailure);
  EXPECT_NE(ReadFile(world_log).find("no supervisor"), std::string::npos) << ReadFile(world_log);
}

// The world's latest tick, as the supervisor acknowledges it (transient-local: a late reader
// gets the last one), waiting up to `timeout_s` for one at or after `at_least`.
int64_t WaitForTick(int domain, int64_t at_least, double timeout_s) {
  dds::Participant p(domain);
  dds::Topic<bioforage_msg_TargetState> t(p, &bioforage_msg_TargetState_desc, topics::kTargetState);
  dds::Reader<bioforage_msg_TargetState> r(p, t, topics::LockstepQos());
  int64_t tick = -1;
  const double start = NowSeconds();
  while (tick < at_least && NowSeconds() - start < timeout_s) {
    r.Wait(milliseconds(100));
    r.TakeAll([&](const bioforage_msg_TargetState* s, const dds::SampleInfo&) {
      if (s != nullptr && s->tick > tick) tick = s->tick;
    });
  }
  return tick;
}

TEST(IntegrationRunTest, BadCommandSamplesAreDroppedCountedAndLogged) {
  ScratchDir dir("badcmd");
  const std::string out = dir.path() + "/out";
  const int domain = UniqueDomain();
  // Paced to the wall clock and stopped by its max simulated time (10 s): time enough for the
  // rogue samples, and the world then logs how many samples it dropped.
  Child launcher =
      StartLauncher({"--robots", "2", "--cycles", "3", "--seed", "4", "--max-sim-time", "10",
                     "--realtime", "--out", out, "--domain", std::to_string(domain), "--quiet"},
                    dir.path() + "/launcher.log");
  const std::string world_log = out + "/logs/world.log";
  ASSERT_TRUE(WaitForText(world_log, "starting with 2 of 2 agents", 60, &launcher))
      << ReadFile(world_log);
  const int64_t now = WaitForTick(domain, 5, 30);
  ASSERT_GE(now, 5) << ReadFile(world_log);
  {
    // A rogue writer on the run's domain: two unknown robots, a stale tick, a future tick. A
    // sample for a live robot can be replaced in the world's reader by that robot's own answer
    // before the world takes it, so each is sent again until the world has logged it.
    dds::Participant p(domain);
    dds::Topic<bioforage_msg_MotorCommand> t(p, &bioforage_msg_MotorCommand_desc,
                                             topics::kMotorCommand);
    // In robot 1's partition, where a live robot's commands travel (transport/topics.h).
    dds::Writer<bioforage_msg_MotorCommand> w(p, t, topics::MotorCommandTopic::Qos(1));
    const std::vector<std::tuple<int, int64_t, std::string>> rogue = {
        {99, 1, "dropped a command from robot 99 for tick 1 at tick"},
        {-5, 1, "dropped a command from robot -5 for tick 1 at tick"},
        {1, 1, "dropped a command from robot 1 for tick 1 at tick"},
        {1, 1000000, "dropped a command from robot 1 for tick 1000000"},
    };
    for (const auto& [robot, tick, line] : rogue) {
      bioforage_msg_MotorCommand sample{};
      sample.robot_id = robot;
      sample.tick = tick;
      bool logged = false;
      for (int attempt = 0; attempt < 20 && !logged; ++attempt) {
        w.Write(sample);
        logged = WaitForText(world_log, line, 1.0, &launcher);
      }
      EXPECT_TRUE(logged) << line << "\n" << ReadFile(world_log);
    }
    dds_wait_for_acks(w.handle(), DDS_SECS(2));
  }
  const std::string log = ReadFile(world_log);
  EXPECT_NE(log.find("robot 99 for tick 1 at tick "), std::string::npos);
  EXPECT_NE(log.find(": unknown robot id"), std::string::npos) << log;
  EXPECT_NE(log.find("robot 1 for tick 1 at tick"), std::string::npos);
  EXPECT_NE(log.find(": stale tick"), std::string::npos) << log;
  EXPECT_NE(log.find(": future tick"), std::string::npos) << log;
  // The run ends at its max simulated time; the world's count of dropped samples is the number
  // of drops it logged (each one, up to 50), at least the four rogue ones.
  ASSERT_TRUE(launcher.Wait(seconds(120))) << ReadFile(world_log);
  EXPECT_EQ(launcher.exit_code(), kExitMaxSimTime) << ReadFile(dir.path() + "/launcher.log");
  const std::string final_log = ReadFile(world_log);
  const int logged = CountLinesContaining(final_log, "world: dropped a command from robot");
  EXPECT_GE(logged, 4);
  EXPECT_NE(final_log.find(", " + std::to_string(logged) + " samples dropped"), std::string::npos)
      << final_log;
}

TEST(IntegrationRunTest, InterruptStopsEveryProcessAndKeepsTheRecord) {
  ScratchDir dir("sigint");
  const std::string out = dir.path() + "/out";
  Child launcher = StartLauncher(
      {"--robots", "2", "--cycles", "3", "--seed", "4", "--max-sim-time", "2000", "--realtime",
       "--out", out, "--domain", std::to_string(UniqueDomain()), "--quiet"},
      dir.path() + "/launcher.log");
  const std::string world_log = out + "/logs/world.log";
  ASSERT_TRUE(WaitForText(world_log, "starting with 2 of 2 agents", 60, &launcher))
      << ReadFile(world_log);
  // Paced by --realtime, the run is far from done: interrupt it (Ctrl-C) and check the stop.
  kill(launcher.pid(), SIGINT);
  ASSERT_TRUE(launcher.Wait(seconds(60)));
  EXPECT_EQ(launcher.exit_code(), kExitSigint) << ReadFile(dir.path() + "/launcher.log");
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
  EXPECT_EQ(ReadRun(out).end.reason(), "interrupted");
}

TEST(IntegrationRunTest, NonFiniteWheelSpeedsHoldTheRobotAndAreLogged) {
  // A fake agent 1 answers every frame with NaN speeds; the run must go on (robot 1 holds
  // still, and the world logs it) while agent 0 does the work.
  ScratchDir dir("nan");
  std::string cfg = ReadFile(testing::DataDir() + "/default.textproto");
  cfg = testing::ReplaceOnce(cfg, "\nrobots: 4\n", "\nrobots: 2\n");
  cfg = testing::ReplaceOnce(cfg, "\ncycles: 5\n", "\ncycles: 1\n");
  const std::string config = dir.path() + "/c.textproto";
  testing::WriteFile(config, cfg + "max_sim_time_s: 120\n");
  const int domain = UniqueDomain();
  const std::string d = std::to_string(domain);
  const std::string bin = BinDir();
  const std::vector<std::string> common = {"--config", config, "--domain", d};
  auto start = [&](const std::string& exe, std::vector<std::string> extra, const char* log) {
    std::vector<std::string> args = {bin + "/" + exe};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::Start(args, dir.path() + "/" + log);
  };
  Child world = start("world", {}, "world.log");
  Child sup = start("supervisor", {"--out", dir.path() + "/o"}, "sup.log");
  Child agent0 = start("agent", {"--id", "0"}, "agent0.log");
  dds::Participant p(domain);
  dds::Topic<bioforage_msg_SensorFrame> ft(p, &bioforage_msg_SensorFrame_desc,
                                           topics::kSensorFrame);
  dds::Topic<bioforage_msg_MotorCommand> ct(p, &bioforage_msg_MotorCommand_desc,
                                            topics::kMotorCommand);
  dds::Reader<bioforage_msg_SensorFrame> frames(p, ft, topics::SensorFrameQos(1));
  dds::Writer<bioforage_msg_MotorCommand> commands(p, ct, topics::MotorCommandTopic::Qos(1));
  bioforage_msg_MotorCommand c{};
  c.robot_id = 1;
  c.tick = -1;
  commands.Write(c);
  bool finished = false;
  const double begin = NowSeconds();
  while (!finished && NowSeconds() - begin < 240 && world.Running()) {
    frames.Wait(milliseconds(100));
    frames.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds::SampleInfo&) {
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
  // The run ends normally: one cycle done, or its max simulated time (one robot alone is slow).
  ASSERT_TRUE(sup.Wait(seconds(60))) << ReadFile(dir.path() + "/sup.log");
  EXPECT_TRUE(sup.exit_code() == kExitOk || sup.exit_code() == kExitMaxSimTime)
      << DescribeStatus(sup.status()) << "\n"
      << ReadFile(dir.path() + "/sup.log");
  // Robot 1 never moved: every retrieval is robot 0's.
  const Recorded rec = ReadRun(dir.path() + "/o");
  EXPECT_GE(rec.retrievals.size(), 1u);
  for (const record::Retrieval& r : rec.retrievals) EXPECT_EQ(r.robot_id(), 0) << r.DebugString();
}

}  // namespace
}  // namespace bioforage
