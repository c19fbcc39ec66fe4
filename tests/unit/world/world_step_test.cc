// The world node's rules without DDS: start, liveness, who retrieves, zero commands, clamping,
// the supervisor's silence.
#include "world/world_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "tests/unit/world/two_robots.h"

namespace bioforage::world {
namespace {


TargetStateMsg Ack(int64_t tick, int active_target = 0, bool finished = false) {
  TargetStateMsg t;
  t.tick = tick;
  t.active_target = active_target;
  t.finished = finished;
  return t;
}

void Hello(WorldStep& w, int robot, double now) {
  w.OnCommand(MotorCommandMsg{robot, -1, {}}, 100 + robot, now);
}

void Answer(WorldStep& w, int robot, WheelSpeeds speeds, double now) {
  w.OnCommand(MotorCommandMsg{robot, w.tick(), speeds}, 100 + robot, now);
}

// One whole tick at time `now`: the answers given (none for a robot without one), the ack, the
// step.
void Tick(WorldStep& w, double now, std::vector<std::optional<WheelSpeeds>> answers) {
  w.Sense();
  w.BeginTick(now);
  for (size_t r = 0; r < answers.size(); ++r) {
    if (answers[r]) Answer(w, static_cast<int>(r), *answers[r], now);
  }
  w.OnTarget(Ack(w.tick()));
  ASSERT_EQ(w.Poll(now), WorldStep::Wait::kComplete);
  w.ApplyAndStep();
}

// A step with both agents joined and the supervisor up, started at t = 0.
struct Started {
  explicit Started(const std::string& extra = "") : cfg(TwoRobots(extra)), w(cfg, 0.0) {
    Hello(w, 0, 0.0);
    Hello(w, 1, 0.0);
    w.OnTarget(Ack(-1));
    EXPECT_EQ(w.TryStart(0.1), WorldStep::Start::kStarted);
  }
  config::Experiment cfg;
  WorldStep w;
};

TEST(WorldStepTest, StartsOnceTheSupervisorAndEveryAgentAreUp) {
  const config::Experiment cfg = TwoRobots();
  WorldStep w(cfg, 0.0);
  Hello(w, 0, 0.0);
  Hello(w, 1, 0.0);
  EXPECT_EQ(w.TryStart(1.0), WorldStep::Start::kWaiting);  // no supervisor yet
  w.OnTarget(Ack(-1));
  EXPECT_EQ(w.TryStart(1.0), WorldStep::Start::kStarted);
  EXPECT_EQ(w.sim().active_target(), 0);
}

TEST(WorldStepTest, StartsWithoutAMissingAgentAfterJoinWait) {
  const config::Experiment cfg = TwoRobots();
  WorldStep w(cfg, 0.0);
  Hello(w, 0, 0.0);
  w.OnTarget(Ack(-1));
  EXPECT_EQ(w.TryStart(4.9), WorldStep::Start::kWaiting);
  EXPECT_EQ(w.TryStart(5.0), WorldStep::Start::kStarted);
  // The robot without an agent is out of the arena (dead_robot REMOVED, the default).
  EXPECT_FALSE(w.sim().present(1));
  EXPECT_FALSE(w.sim().enabled(1));
  EXPECT_TRUE(w.sim().present(0));
}

TEST(WorldStepTest, GivesUpWithoutASupervisorAfterTheStartupTimeout) {
  const config::Experiment cfg = TwoRobots();
  WorldStep w(cfg, 0.0);
  Hello(w, 0, 0.0);
  Hello(w, 1, 0.0);
  EXPECT_EQ(w.TryStart(19.0), WorldStep::Start::kWaiting);
  EXPECT_EQ(w.TryStart(20.5), WorldStep::Start::kNoSupervisor);
}

TEST(WorldStepTest, ATickCompletesWhenEveryLiveAgentAnsweredAndTheSupervisorAcked) {
  Started s;
  s.w.Sense();
  s.w.BeginTick(1.0);
  EXPECT_EQ(s.w.Poll(1.0), WorldStep::Wait::kWaiting);
  Answer(s.w, 0, {0.1, 0.1}, 1.0);
  Answer(s.w, 1, {0.1, 0.1}, 1.0);
  EXPECT_EQ(s.w.Poll(1.0), WorldStep::Wait::kWaiting);  // no ack
  s.w.OnTarget(Ack(0));
  EXPECT_EQ(s.w.Poll(1.0), WorldStep::Wait::kComplete);
  s.w.ApplyAndStep();
  EXPECT_EQ(s.w.tick(), 1);
}

TEST(WorldStepTest, ALiveRobotOnTheTargetRetrievesAndIsInTheState) {
  Started s;
  s.w.Sense();
  const WorldStateMsg state = s.w.State();
  EXPECT_EQ(state.on_target, (std::vector<int>{1}));
  ASSERT_EQ(state.robots.size(), 2u);
  EXPECT_TRUE(state.robots[1].alive);
  const std::vector<TargetContactMsg> contacts = s.w.Contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].robot, 1);
  EXPECT_EQ(contacts[0].colour, config::BLUE);
}

TEST(WorldStepTest, ARobotWhoseAgentIsGoneRetrievesNothingAndStaysAsAnObstacle) {
  Started s("dead_robot: DEAD_ROBOT_OBSTACLE\n");
  s.w.OnAgentGone(1, 101, /*disposed=*/false);
  s.w.Sense();
  // Still in the arena on the target (an obstacle), but it retrieves nothing and its target
  // sensor shows nothing.
  EXPECT_TRUE(s.w.sim().present(1));
  EXPECT_FALSE(s.w.sim().enabled(1));
  EXPECT_TRUE(s.w.sim().RobotsOnActiveTarget().empty());
  EXPECT_EQ(s.w.sim().Sense(1).ground_colour, 0);
  EXPECT_TRUE(s.w.State().on_target.empty());
  EXPECT_FALSE(s.w.State().robots[1].alive);
  EXPECT_TRUE(s.w.Contacts().empty());
}

TEST(WorldStepTest, ARemovedDeadRobotLeavesTheArenaAndARestartedAgentBringsItBack) {
  Started s;
  s.w.OnAgentGone(1, 101, /*disposed=*/true);
  EXPECT_FALSE(s.w.sim().present(1));
  // A report about an older writer of the robot is ignored once it has rejoined.
  s.w.OnCommand(MotorCommandMsg{1, -1, {}}, 555, 1.0);
  EXPECT_TRUE(s.w.sim().present(1));
  EXPECT_TRUE(s.w.lockstep().live(1));
  s.w.OnAgentGone(1, 101, false);
  EXPECT_TRUE(s.w.lockstep().live(1));
}

TEST(WorldStepTest, ASilentAgentExpiresAndItsRobotGetsAZeroCommand) {
  Started s;
  s.w.Sense();
  s.w.BeginTick(1.0);
  Answer(s.w, 0, {0.2, 0.2}, 1.0);
  s.w.OnTarget(Ack(0));
  EXPECT_EQ(s.w.Poll(3.9), WorldStep::Wait::kWaiting);   // robot 1 silent for 2.9 s
  EXPECT_EQ(s.w.Poll(4.0), WorldStep::Wait::kComplete);  // 3 s: it is dropped
  EXPECT_FALSE(s.w.lockstep().live(1));
  EXPECT_FALSE(s.w.sim().present(1));
  s.w.ApplyAndStep();
  for (int i = 0; i < 20; ++i) Tick(s.w, 5.0, {WheelSpeeds{0.2, 0.2}, std::nullopt});
  EXPECT_DOUBLE_EQ(s.w.sim().wheel_speeds(1).left, 0.0);
  EXPECT_DOUBLE_EQ(s.w.sim().wheel_speeds(1).right, 0.0);
  EXPECT_GT(s.w.sim().wheel_speeds(0).left, 0.1);
}

TEST(WorldStepTest, ALiveRobotThatDidNotAnswerHoldsStill) {
  Started s;
  s.w.Sense();
  s.w.BeginTick(1.0);
  Answer(s.w, 0, {0.2, 0.2}, 1.0);
  Answer(s.w, 1, {std::nan(""), 0.2}, 1.0);  // a bad value counts as an answer of zero
  s.w.OnTarget(Ack(0));
  ASSERT_EQ(s.w.Poll(1.0), WorldStep::Wait::kComplete);
  s.w.ApplyAndStep();
  EXPECT_DOUBLE_EQ(s.w.sim().wheel_speeds(1).left, 0.0);
  EXPECT_EQ(s.w.lockstep().dropped(), 1);
}

TEST(WorldStepTest, CommandsAboveTheTopSpeedAreClampedAndCounted) {
  Started s;
  for (int i = 0; i < 7; ++i) Tick(s.w, 1.0, {WheelSpeeds{5.0, 5.0}, WheelSpeeds{0.1, 0.1}});
  EXPECT_EQ(s.w.clamped(), 7);
}

TEST(WorldStepTest, TheSupervisorSilentForPeerTimeoutAndTheLostWaitWithinATickIsGone) {
  Started s;
  s.w.Sense();
  s.w.BeginTick(100.0);
  Answer(s.w, 0, {}, 100.0);
  Answer(s.w, 1, {}, 100.0);
  EXPECT_EQ(s.w.Poll(109.0), WorldStep::Wait::kWaiting);
  EXPECT_EQ(s.w.Poll(110.5), WorldStep::Wait::kWaiting);  // lost
  EXPECT_EQ(s.w.Poll(140.5), WorldStep::Wait::kSupervisorGone);
}

TEST(WorldStepTest, TheSupervisorLostIsWaitedForAndTakenBackWhenItAcks) {
  Started s;  // peer_timeout_s 10, lost_wait_s 30
  s.w.Sense();
  s.w.BeginTick(100.0);
  Answer(s.w, 0, {}, 100.0);
  Answer(s.w, 1, {}, 100.0);
  EXPECT_EQ(s.w.Poll(111.0), WorldStep::Wait::kWaiting);  // lost after 10 s: it waits
  EXPECT_EQ(s.w.Poll(139.0), WorldStep::Wait::kWaiting);
  s.w.OnTarget(Ack(0));  // continued (or restarted): the tick completes
  EXPECT_EQ(s.w.Poll(139.5), WorldStep::Wait::kComplete);
  s.w.ApplyAndStep();
  s.w.Sense();
  s.w.BeginTick(140.0);
  EXPECT_EQ(s.w.Poll(150.5), WorldStep::Wait::kWaiting);  // lost again, from this tick
  EXPECT_EQ(s.w.Poll(180.5), WorldStep::Wait::kSupervisorGone);
}

TEST(WorldStepTest, AWorldThatWasAsleepKeepsItsAgentsAndDoesNotLoseTheSupervisor) {
  Started s;
  s.w.Sense();
  s.w.BeginTick(100.0);
  Answer(s.w, 0, {}, 100.0);
  s.w.OnTarget(Ack(0));
  // Asleep from 100 to 120: DDS's view of the agents expired meanwhile.
  s.w.OnAsleep(20.0, 120.0);
  s.w.OnAgentGone(0, 100, false, -1, 120.0);
  s.w.OnAgentGone(1, 101, false, -1, 120.0);
  EXPECT_TRUE(s.w.lockstep().live(0));
  EXPECT_TRUE(s.w.lockstep().live(1));
  // Robot 1's wait counts from the end of the grace (125 s), not from 100 s.
  EXPECT_EQ(s.w.Poll(127.0), WorldStep::Wait::kWaiting);
  EXPECT_TRUE(s.w.lockstep().live(1));
  Answer(s.w, 1, {}, 127.0);
  EXPECT_EQ(s.w.Poll(127.0), WorldStep::Wait::kComplete);
  // After the grace DDS's word counts again.
  s.w.OnAgentGone(1, 101, false, -1, 126.0);
  EXPECT_FALSE(s.w.lockstep().live(1));
}

TEST(WorldStepTest, TheFinishedAckEndsTheRunAndOldAcksAreIgnored) {
  Started s;
  s.w.Sense();
  s.w.BeginTick(1.0);
  s.w.OnTarget(Ack(0, 0, /*finished=*/true));
  s.w.OnTarget(Ack(-1));  // older: ignored
  EXPECT_TRUE(s.w.finished());
  EXPECT_TRUE(s.w.lockstep().supervisor_acked());
}

}  // namespace
}  // namespace bioforage::world
