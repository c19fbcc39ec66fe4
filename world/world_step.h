// The world node's rules, without DDS: a WorldSim in lockstep with the agents and the supervisor.
// world/main.cc (or the one-process executor) feeds it what arrives (commands, agents gone, the
// supervisor's acks) and writes out what it returns (frames, world state, contacts, checkpoints,
// notes to log); everything here is plain data and time, and nothing here writes a file or a log.
//
// Rules:
// - Start: once the supervisor is up and every agent has said hello, or join_wait_s after the
//   start if the supervisor is up; no supervisor after startup_timeout_s: give up.
// - A robot whose agent is gone (DDS says so, or silent for agent_timeout_s within a tick) stops;
//   with dead_robot REMOVED it also leaves the arena, with OBSTACLE it stays as an obstacle. Either
//   way it retrieves nothing: it is left out of on_target. A command from it makes it live again.
// - Tick k completes when every live agent has answered k and the supervisor acknowledged k; a
//   robot that did not answer gets a zero command. Commands above the top speed are clamped
//   (counted; the first five logged). The supervisor silent for peer_timeout_s within a tick:
//   it is lost (logged; the world waits for it, or a restarted one, lost_wait_s more); then gone.
// - The world itself asleep (stopped and continued, OnAsleep): its sleep is nobody's silence;
//   for kRejoinGraceS after it wakes every live agent stays live (DDS's reports that their
//   writers are gone, its own view of them expired while it slept, are ignored) and the wait for
//   their answers counts from the end of the grace.
#ifndef BIOFORAGE_WORLD_WORLD_STEP_H_
#define BIOFORAGE_WORLD_WORLD_STEP_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/messages.h"
#include "core/proto/config.pb.h"
#include "core/proto/world_checkpoint.pb.h"
#include "core/util/notes.h"
#include "core/util/peer_watch.h"
#include "world/lockstep.h"
#include "world/world_sim.h"

namespace bioforage::world {

class WorldStep {
 public:
  // `config` must outlive the step; now_s starts the wait for the supervisor.
  WorldStep(const config::Experiment& config, double now_s);

  // What arrives, at any time. `writer` identifies the sample's DDS writer (a restarted agent
  // has a new one). `partition`: the robot whose DDS partition the sample came in (-1: not
  // known); a command or a gone instance for another robot than the partition's is dropped
  // (logged), so an agent can move only the robot its permissions grant it.
  void OnCommand(const MotorCommandMsg& command, uint64_t writer, double now_s, int partition = -1);
  void OnAgentGone(int robot, uint64_t writer, bool disposed, int partition = -1,
                   double now_s = 0.0);
  // The world was asleep for slept_s until now_s (world/main.cc's SleepWatch).
  static constexpr double kRejoinGraceS = 5.0;
  void OnAsleep(double slept_s, double now_s);
  void OnTarget(const TargetStateMsg& target);

  // A restarted world (docs/faults.md): the checkpoint's robots now; TryStart goes on at the
  // tick after the supervisor's latest ack, waiting at most agent_timeout_s for the agents.
  void Resume(const WorldCheckpoint& checkpoint);
  // The checkpoint to write now: at the first tick, at each Rw the latest ack announces and
  // every kCheckpointEveryTicks; nullopt between them.
  static constexpr int64_t kCheckpointEveryTicks = 200;
  std::optional<WorldCheckpoint> CheckpointDue();

  // Before tick 0: the start rule.
  enum class Start { kWaiting, kStarted, kNoSupervisor };
  Start TryStart(double now_s);

  // Tick k: Sense() renders every robot's frame of k (and finds who is on the active target);
  // then frames(), State() and Contacts() are what to publish; BeginTick() starts the wait.
  void Sense();
  const std::vector<SensorData>& frames() const { return frames_; }
  WorldStateMsg State() const;
  // The same into `out`, reusing its vectors (no allocation per tick for a kept message).
  void State(WorldStateMsg* out) const;
  std::vector<TargetContactMsg> Contacts() const;
  void BeginTick(double now_s);

  enum class Wait { kWaiting, kComplete, kSupervisorGone };
  // Drops agents silent too long, and says whether the tick is complete.
  Wait Poll(double now_s);
  // The supervisor's ack of the current tick says the run is over.
  bool finished() const { return ack_.finished; }
  // Applies the tick's commands and the active target, and steps one control period.
  void ApplyAndStep();
  // Notes: progress after stepping `tick`, and the end of the run after wall_s of ticks.
  void NoteProgress(int64_t tick);
  void NoteFinished(double wall_s);
  // What the step had to say since the last call (core/util/notes.h): who joined, left,
  // was dropped or clamped; the supervisor lost or back.
  Notes& notes() { return notes_; }

  int64_t tick() const { return sim_.tick(); }
  int cycle() const { return ack_.cycle; }  // Rw completed, as the supervisor last said
  long long clamped() const { return clamped_; }
  const WorldSim& sim() const { return sim_; }
  const Lockstep& lockstep() const { return lockstep_; }

 private:
  void SetAlive(int robot, bool alive);
  void HeardSupervisor(double now_s);
  const config::Experiment& cfg_;
  WorldSim sim_;
  Lockstep lockstep_;
  PeerWatch supervisor_;
  double start_s_;
  TargetStateMsg ack_;  // the latest acknowledgement
  bool supervisor_up_ = false;
  std::vector<SensorData> frames_;
  std::vector<int> on_target_;  // live robots on the active target, nearest first
  int warnings_ = 0;
  std::optional<int64_t> resumed_from_;  // the checkpoint's tick, resuming
  int checkpoint_cycle_ = -1;
  int64_t checkpoint_tick_ = 0;
  std::vector<int64_t> left_at_;  // per robot: the tick its agent was last dropped, -1: never
  long long clamped_ = 0;
  double grace_until_ = -1e300;  // after a sleep: agents kept live until then
  Notes notes_;
};

}  // namespace bioforage::world

#endif  // BIOFORAGE_WORLD_WORLD_STEP_H_
