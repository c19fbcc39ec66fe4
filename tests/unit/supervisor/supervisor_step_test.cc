// The supervisor node's rules without DDS: per world tick the sequencer's step, the run's record,
// the Rw before the ack, liveness, telemetry completeness and the end of the run. The step's
// outputs are asserted as it returns them (a Recorder); only the resume test reads the files a
// RunLog wrote, since what it takes up is a record.
#include "supervisor/supervisor_step.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/exit_codes.h"
#include "core/record_io.h"
#include "supervisor/run_log_outputs.h"
#include "tests/util/test_util.h"

namespace bioforage::supervisor {
namespace {

using testing::ReadFile;

// Records what the step sends (`sent`: the samples, in order) and what it records.
struct Recorder : SupervisorStep::Outputs {
  void Reward(const RewardMsg& rw) override { sent.push_back("rw " + std::to_string(rw.cycle)); }
  void Ack(const TargetStateMsg& t) override {
    sent.push_back("ack " + std::to_string(t.tick));
    last_ack = t;
  }
  void Tick(const TickRecord& t) override { ticks.push_back(t.tick); }
  void Retrieval(const RetrievalEvent& e) override { retrievals.push_back(e); }
  void Rw(const RwEvent& e) override { rws.push_back(e); }
  void Liveness(int64_t tick, int robot, bool alive) override {
    liveness.push_back(std::to_string(tick) + ":" + std::to_string(robot) + (alive ? "+" : "-"));
  }
  void Fault(const FaultRecord& f) override {
    faults.push_back(f.action + ":" + f.process + "," + std::to_string(f.cycle) + "," +
                     std::to_string(f.tick));
  }
  void Telemetry(const TelemetryEntry& t) override { telemetry.push_back(t.robot); }
  void End(const RunEnd& e) override { ends.push_back(e); }
  std::vector<std::string> sent;
  TargetStateMsg last_ack;
  std::vector<int64_t> ticks;
  std::vector<RetrievalEvent> retrievals;
  std::vector<RwEvent> rws;
  std::vector<std::string> liveness;
  std::vector<std::string> faults;
  std::vector<int> telemetry;
  std::vector<RunEnd> ends;
};

config::Experiment TwoRobotsOneCycle() {
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  cfg.set_cycles(1);
  return cfg;
}

// The world state of `tick` with the given robots on the active target, both alive unless told.
WorldStateMsg State(int64_t tick, std::vector<int> on_target, bool robot1_alive = true) {
  WorldStateMsg s;
  s.tick = tick;
  s.sim_time = tick * 0.05;
  s.robots = {RobotStateMsg{0, {}, tick * 0.01, true}, RobotStateMsg{1, {}, 0.0, robot1_alive}};
  s.on_target = std::move(on_target);
  return s;
}

TelemetryMsg Telemetry(int robot, int cycle) {
  return TelemetryMsg{robot, cycle, 0, {1, 2, 3, 4}, {20, 20, 20, 20}, {0, 0, 0, 0, 0, 0}, {}};
}

// A step on two robots, one cycle.
class SupervisorStepTest : public ::testing::Test {
 protected:
  explicit SupervisorStepTest(config::Experiment cfg = TwoRobotsOneCycle())
      : cfg(std::move(cfg)), step(this->cfg, out) {}
  // Robot 0 retrieves the four targets of B-Y-R-V at ticks 1..4 (robot 1 alive until `dies`).
  void OneCycle(int64_t dies = 99) {
    step.OnWorldTick(State(0, {}));
    for (int64_t tick = 1; tick <= 4; ++tick) step.OnWorldTick(State(tick, {0}, tick < dies));
  }
  config::Experiment cfg;
  Recorder out;
  SupervisorStep step;
};

TEST_F(SupervisorStepTest, EachTickIsAckedAndTheRwGoesOutBeforeTheAckOfItsTick) {
  EXPECT_EQ(step.Ack(-1).tick, -1);
  EXPECT_EQ(step.Ack(-1).active_target, 0);
  OneCycle();  // the Rw comes with tick 4
  EXPECT_EQ(out.sent,
            (std::vector<std::string>{"ack 0", "ack 1", "ack 2", "ack 3", "rw 1", "ack 4"}));
  EXPECT_TRUE(out.last_ack.finished);
  EXPECT_EQ(out.last_ack.cycle, 1);
  EXPECT_TRUE(step.finished());
  EXPECT_FALSE(step.Accepts(State(5, {})));  // finished: nothing more
  EXPECT_EQ(out.ticks, (std::vector<int64_t>{0, 1, 2, 3, 4}));
  ASSERT_EQ(out.retrievals.size(), 4u);
  EXPECT_EQ(out.retrievals[0].tick, 1);
  EXPECT_EQ(out.retrievals[0].robot, 0);
  EXPECT_EQ(out.retrievals[0].cycle, 1);
  ASSERT_EQ(out.rws.size(), 1u);
  EXPECT_EQ(out.rws[0].cycle, 1);
  EXPECT_EQ(out.rws[0].tick, 4);
}

TEST_F(SupervisorStepTest, OnlyNewTicksAreAccepted) {
  EXPECT_TRUE(step.Accepts(State(0, {})));
  step.OnWorldTick(State(0, {}));
  EXPECT_FALSE(step.Accepts(State(0, {})));
  EXPECT_TRUE(step.Accepts(State(3, {})));  // a jump is logged, not refused
  step.OnWorldTick(State(3, {}));
  EXPECT_EQ(step.ticks(), 4);
}

TEST_F(SupervisorStepTest, TelemetryIsCompleteWhenEveryLiveAgentReportedTheLastRw) {
  OneCycle();
  EXPECT_FALSE(step.TelemetryComplete());
  step.OnTelemetry(Telemetry(0, 1));
  EXPECT_FALSE(step.TelemetryComplete());
  step.OnTelemetry(Telemetry(9, 1));  // unknown robot: ignored
  EXPECT_FALSE(step.TelemetryComplete());
  step.OnTelemetry(Telemetry(1, 1));
  EXPECT_TRUE(step.TelemetryComplete());
  EXPECT_EQ(out.telemetry, (std::vector<int>{0, 9, 1}));  // recorded as it came
  EXPECT_EQ(step.Finish(1.0), kExitOk);
  ASSERT_EQ(out.ends.size(), 1u);
  EXPECT_EQ(out.ends[0].reason, "cycles done");
  EXPECT_EQ(out.ends[0].ticks, 5);
  EXPECT_TRUE(out.ends[0].stall_json.empty());
}

TEST_F(SupervisorStepTest, ADeadAgentsTelemetryIsNotWaitedFor) {
  OneCycle(/*dies=*/2);
  EXPECT_EQ(out.liveness, (std::vector<std::string>{"0:0+", "0:1+", "2:1-"}));
  step.OnTelemetry(Telemetry(0, 1));
  EXPECT_TRUE(step.TelemetryComplete());
}

// The step on the config `Make` returns.
template <config::Experiment (*Make)()>
class SupervisorStepWith : public SupervisorStepTest {
 protected:
  SupervisorStepWith() : SupervisorStepTest(Make()) {}
};

config::Experiment MaxSimTimeOneSecond() {
  config::Experiment cfg = TwoRobotsOneCycle();
  cfg.set_max_sim_time_s(1.0);
  return cfg;
}
using SupervisorStepMaxSimTimeTest = SupervisorStepWith<MaxSimTimeOneSecond>;

TEST_F(SupervisorStepMaxSimTimeTest, MaxSimTimeBeforeTheCyclesExitsWithItsCode) {
  for (int64_t tick = 0; tick <= 40 && !step.finished(); ++tick) {
    step.OnWorldTick(State(tick, {}));
  }
  ASSERT_TRUE(step.finished());
  EXPECT_TRUE(out.last_ack.finished);
  EXPECT_EQ(step.Finish(1.0), kExitMaxSimTime);
}

config::Experiment UntilStableThree() {
  config::Experiment cfg = TwoRobotsOneCycle();
  cfg.set_cycles(50);
  cfg.set_until_stable_cycles(3);
  return cfg;
}
using SupervisorStepUntilStableTest = SupervisorStepWith<UntilStableThree>;

TEST_F(SupervisorStepUntilStableTest, TheSameSolutionForWCyclesEndsTheRunStableWithExitOk) {
  // Robot 0 retrieves every target, one per tick: S_1 = S_2 = S_3 = R_{B,Y,R,V}.
  int64_t tick = 0;
  step.OnWorldTick(State(tick++, {}));
  while (!step.finished() && tick < 400) step.OnWorldTick(State(tick++, {0}));
  ASSERT_TRUE(step.finished());
  EXPECT_EQ(step.sequencer().cycles_completed(), 3);
  EXPECT_TRUE(out.last_ack.finished);
  EXPECT_EQ(step.Finish(1.0), kExitOk);
  ASSERT_EQ(out.ends.size(), 1u);
  EXPECT_EQ(out.ends[0].reason, "stable");
  EXPECT_EQ(step.sequencer().stability().since(), 1);
  EXPECT_EQ(step.sequencer().stability().window(), 3);
}

config::Experiment StallAfterTenSeconds() {
  config::Experiment cfg = TwoRobotsOneCycle();
  cfg.set_cycles(5);
  cfg.set_stall_time_s(10.0);
  return cfg;
}
using SupervisorStepStallTest = SupervisorStepWith<StallAfterTenSeconds>;

TEST_F(SupervisorStepStallTest, NoRwForStallTimeEndsTheRunStalledNamingTheUnattractedColour) {
  OneCycle();  // Rw 1 at tick 4 (0.2 s)
  ASSERT_FALSE(step.finished());
  // After Rw 1 robot 0 holds B and R, robot 1 holds B only: Y and V attract no robot.
  step.OnTelemetry(TelemetryMsg{0, 1, 4, {1, 2, 3, 4}, {22, 0, 15, 5}, {}, {}});
  step.OnTelemetry(TelemetryMsg{1, 1, 4, {1, 2, 3, 4}, {16, 13.9f, 0, 0}, {}, {}});
  int64_t tick = 5;
  while (!step.finished() && tick < 1000) step.OnWorldTick(State(tick++, {}));
  ASSERT_TRUE(step.stalled());
  // 10 s after the Rw at 0.2 s: about tick 204 (10.2 s).
  EXPECT_NEAR(static_cast<double>(step.ticks()), 205.0, 1.0);
  EXPECT_TRUE(out.last_ack.finished);
  EXPECT_EQ(step.UnattractedColours(), (std::vector<int>{config::YELLOW, config::VIOLET}));
  EXPECT_NE(step.StallReason().find("no live robot is attracted to YELLOW (Y), VIOLET (V)"),
            std::string::npos)
      << step.StallReason();
  EXPECT_EQ(step.Finish(1.0), kExitStalled);
  ASSERT_EQ(out.ends.size(), 1u);
  EXPECT_EQ(out.ends[0].reason, "stalled");
  const nlohmann::json stall = nlohmann::json::parse(out.ends[0].stall_json);
  EXPECT_EQ(stall["unattracted"], (nlohmann::json{"Y", "V"}));
  EXPECT_EQ(stall["last_rw_cycle"], 1);
}

TEST_F(SupervisorStepStallTest, ADeadRobotAttractsNothingAndAnRwResetsTheClock) {
  OneCycle(/*dies=*/2);  // robot 1 dead from tick 2
  step.OnTelemetry(TelemetryMsg{0, 1, 4, {1, 2, 3, 4}, {22, 0, 22, 22}, {}, {}});
  step.OnTelemetry(TelemetryMsg{1, 1, 4, {1, 2, 3, 4}, {0, 22, 0, 0}, {}, {}});
  EXPECT_EQ(step.UnattractedColours(), (std::vector<int>{config::YELLOW}));
  // Robot 0 retrieves the whole sequence every 150 ticks (7.5 s < 10 s): no stall.
  for (int64_t tick = 5; tick < 1200; ++tick) {
    const bool on = tick % 150 < 4;
    step.OnWorldTick(State(tick, on ? std::vector<int>{0} : std::vector<int>{}, false));
    if (step.finished()) break;
  }
  EXPECT_FALSE(step.stalled());
  EXPECT_EQ(step.sequencer().cycles_completed(), 5);
}

TEST_F(SupervisorStepTest, AnAbortedRunKeepsItsReason) {
  step.OnWorldTick(State(0, {}));
  step.Abort("world gone", 2.0);
  ASSERT_EQ(out.ends.size(), 1u);
  EXPECT_EQ(out.ends[0].reason, "world gone");
  EXPECT_EQ(out.ends[0].ticks, 1);
}

// The run's files (RunLogOutputs) with the samples recorded as the Recorder does.
struct FileRecorder : RunLogOutputs {
  FileRecorder(const std::string& dir, const config::Experiment& cfg, bool resume)
      : RunLogOutputs(dir, cfg, 7, resume) {}
  void Reward(const RewardMsg& rw) override { sent.push_back("rw " + std::to_string(rw.cycle)); }
  void Ack(const TargetStateMsg& t) override { sent.push_back("ack " + std::to_string(t.tick)); }
  std::vector<std::string> sent;
};

// A restarted supervisor (resume) takes up the run from the record its predecessor wrote: the Rw
// count, the sequence position, the summary's cycles; a tick the record holds is acknowledged
// again, not counted twice; events.csv and run.pb are appended to.
TEST(SupervisorResumeTest, ARestartedSupervisorCountsNoCycleTwiceAndLosesNone) {
  testing::ScratchDir dir("resume");
  config::Experiment cfg = DefaultExperiment();
  cfg.set_robots(2);
  cfg.set_cycles(3);
  int64_t tick = 0;
  {
    // The first supervisor: one whole cycle (4 retrievals), then two retrievals of the second.
    FileRecorder first(dir.path(), cfg, /*resume=*/false);
    SupervisorStep step(cfg, first);
    for (int k = 0; k < 6; ++k) {
      step.OnWorldTick(State(tick++, {}));
      step.OnWorldTick(State(tick++, {0}));
    }
    EXPECT_EQ(step.sequencer().cycles_completed(), 1);
    EXPECT_EQ(step.sequencer().sequence_pos(), 2);
  }  // killed: no End entry
  FileRecorder out(dir.path(), cfg, /*resume=*/true);
  ASSERT_NE(out.resume(), nullptr);
  SupervisorStep step(cfg, out, out.resume());
  EXPECT_EQ(step.sequencer().cycles_completed(), 1);
  EXPECT_EQ(step.sequencer().sequence_pos(), 2);
  EXPECT_EQ(step.Ack(-1).active_target, step.sequencer().active_target());
  // The world republishes the last tick the record holds: acknowledged, not counted again.
  out.sent.clear();
  const WorldStateMsg last = State(tick - 1, {0});
  ASSERT_TRUE(step.Accepts(last));
  step.OnWorldTick(last);
  EXPECT_EQ(out.sent, std::vector<std::string>{"ack " + std::to_string(tick - 1)});
  EXPECT_EQ(step.sequencer().sequence_pos(), 2);
  // The run goes on to its third Rw.
  while (!step.finished()) {
    step.OnWorldTick(State(tick++, {}));
    step.OnWorldTick(State(tick++, {0}));
  }
  EXPECT_EQ(step.Finish(1.0), kExitOk);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir.path() + "/summary.json"));
  EXPECT_EQ(summary.at("cycles_completed"), 3);
  // cycles.jsonl: a line per Rw, once each, in order, across the restart.
  std::vector<int> lines;
  std::istringstream jsonl(ReadFile(dir.path() + "/cycles.jsonl"));
  for (std::string line; std::getline(jsonl, line);) {
    lines.push_back(nlohmann::json::parse(line).at("cycle").get<int>());
  }
  EXPECT_EQ(lines, (std::vector<int>{1, 2, 3}));
  // Each Rw once in events.csv, the resume between them; each cycle once in the record.
  const std::string events = ReadFile(dir.path() + "/events.csv");
  EXPECT_EQ(events.find("kind,"), 0u);
  EXPECT_NE(events.find("resumed:supervisor,1,"), std::string::npos) << events;
  for (const char* rw : {"\nrw,1,", "\nrw,2,", "\nrw,3,"}) {
    const size_t at = events.find(rw);
    EXPECT_NE(at, std::string::npos) << rw;
    EXPECT_EQ(events.find(rw, at + 1), std::string::npos) << rw;
  }
  std::vector<int> cycles;
  int headers = 0, faults = 0;
  EXPECT_TRUE(ReadRecord(dir.path() + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_cycle()) cycles.push_back(e.cycle().cycle());
    headers += e.has_header();
    faults += e.has_fault() && e.fault().action() == "resumed";
  }));
  EXPECT_EQ(cycles, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(headers, 1);
  EXPECT_EQ(faults, 1);
}

TEST_F(SupervisorStepTest, ALostWorldAndTheSupervisorsOwnSleepAreRowsAndRecordEntries) {
  step.OnWorldTick(State(0, {}));
  step.OnWorldTick(State(1, {0}));
  step.OnWorldLost(16.0);
  step.OnWorldBack(20.0);
  step.OnAsleep(3.0);  // shorter than peer_timeout_s: nobody lost it
  out.sent.clear();
  EXPECT_FALSE(step.Accepts(State(1, {0})));
  step.OnAsleep(20.0);  // past peer_timeout_s: the world had lost it
  // The world's state of the tick acknowledged last comes again: acknowledged, not counted.
  ASSERT_TRUE(step.Accepts(State(1, {0})));
  step.OnWorldTick(State(1, {0}));
  EXPECT_EQ(out.sent, std::vector<std::string>{"ack 1"});
  EXPECT_EQ(step.sequencer().sequence_pos(), 1);
  EXPECT_EQ(out.faults,
            (std::vector<std::string>{"lost:world,0,1", "rejoined:world,0,1", "lost:supervisor,0,1",
                                      "rejoined:supervisor,0,1"}));
}

TEST(SupervisorResumeTest, ResumingWithoutARecordThrows) {
  testing::ScratchDir dir("resume");
  config::Experiment cfg = DefaultExperiment();
  EXPECT_THROW(FileRecorder(dir.path(), cfg, true), std::runtime_error);
}

}  // namespace
}  // namespace bioforage::supervisor
