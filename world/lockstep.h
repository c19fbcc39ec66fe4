// The world's lockstep bookkeeping, without DDS: which agents are live, which have answered the
// current tick, whether the supervisor has acknowledged it, and which silent agents to drop.
//
// Tick k: the world publishes the frames of tick k, then waits until every live agent has
// answered tick k and the supervisor has acknowledged it, then steps. An agent that is silent for
// `agent_timeout_s` within a tick, or whose writer DDS reports gone, is dropped (its robot stops);
// a command from a dropped robot id makes it live again (an agent restarted with the same id). A
// live robot's writer changes with an answer from a new writer, not with a mere hello.
#ifndef BIOFORAGE_LOCKSTEP_H_
#define BIOFORAGE_LOCKSTEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"

namespace bioforage {

class Lockstep {
 public:
  enum class CommandResult {
    kAccepted,        // an answer for the current tick
    kHello,           // a live agent's hello (tick -1): nothing to do
    kJoined,          // a robot not live before is live now (first hello, or a restarted agent)
    kStale,           // an answer for an earlier tick: dropped
    kFuture,          // an answer for a tick not yet published: dropped
    kDuplicate,       // a second answer for the current tick: dropped
    kUnknownRobot,    // robot id outside 0 .. robots - 1: dropped
    kWrongPartition,  // written in another robot's partition (an agent claiming a robot its
                      // DDS Security permissions do not grant it): dropped
    kBadValue,        // non-finite wheel speeds: the robot holds still this tick
  };

  Lockstep(int robots, double agent_timeout_s);

  // Starts waiting for tick `tick` (clears the answers) at wall time now_s.
  void BeginTick(int64_t tick, double now_s);
  // A motor command sample for `robot` answering `tick` (-1: hello) from `writer`
  // (its DDS publication handle), received in the partition of robot `partition` (-1: not
  // known). Only robot `partition` may be commanded from its partition.
  CommandResult OnCommand(int robot, int64_t tick, uint64_t writer, WheelSpeeds speeds,
                          double now_s, int partition = -1);
  // DDS reports the robot's command `writer` gone (disposed, or no writers left); a
  // report about an older writer of a restarted agent, or from another robot's partition, is
  // ignored (writer 0 matches any). Returns true if the robot was live.
  bool OnAgentGone(int robot, uint64_t writer, int partition = -1);
  // The supervisor acknowledged `tick`.
  void OnSupervisorAck(int64_t tick);
  // The wait for the current tick's answers counts from since_s (which may be ahead of now: a
  // grace) for every agent.
  void RestartWait(double since_s);
  // Drops live agents that have not answered within the timeout; returns their ids.
  std::vector<int> ExpireSilent(double now_s);

  // Every live agent has answered and the supervisor has acknowledged the current tick.
  bool Complete() const;
  bool supervisor_acked() const { return acked_ == tick_; }
  int64_t tick() const { return tick_; }
  bool live(int robot) const { return slots_.at(robot).live; }
  bool answered(int robot) const { return slots_.at(robot).answered; }
  int live_count() const;
  int robots() const { return static_cast<int>(slots_.size()); }
  // The command to apply for the current tick (zero for robots that did not answer).
  WheelSpeeds command(int robot) const { return slots_.at(robot).command; }
  // Counters of dropped samples, for the log.
  int64_t dropped() const { return dropped_; }
  std::string DescribeWaiting() const;  // e.g. "agents 1, 3; supervisor"

 private:
  struct Slot {
    bool live = false;
    bool answered = false;
    uint64_t writer = 0;  // the DDS publication handle of the agent's command writer
    WheelSpeeds command;
    double waiting_since_s = 0.0;
  };
  std::vector<Slot> slots_;
  double agent_timeout_s_;
  int64_t tick_ = -1;
  int64_t acked_ = -2;
  int64_t dropped_ = 0;
};

const char* ToString(Lockstep::CommandResult result);

}  // namespace bioforage

#endif  // BIOFORAGE_LOCKSTEP_H_
