// The agent node's rules, without DDS: one robot's Controller (agent/controller.h; the spiking
// Brain by default) driven by its own frames and the global reward. agent/main.cc feeds it what
// arrives and writes out what it returns.
//
// The determinism contract: a frame of tick k carries the number of Rw given before k; before
// stepping on the frame the agent learns from every Rw up to that number, in order (the node
// waits for late Rw samples), so learning happens at the same tick in every run. A naive or
// restarted agent does not learn from Rw it did not live through: its first frame's count is
// where it starts. The telemetry of Rw n holds the cycle's STM and spike counts from before
// learning and the thresholds from after.
//
// Rejoin: a frame more than one tick after the last one answered means the world went on without
// this agent (it was cut off past the world's agent_timeout_s, e.g. a network outage, and the
// world dropped it). OnFrame then resynchronises: the Rw the frame announces are taken as learned
// without learning from them (those given while it was away, and one it may still be waiting
// for, are not waited for), the learned thresholds are kept, and the agent learns again from the
// next Rw. A run without a gap is unchanged (lockstep never skips a live agent's tick).
#ifndef BIOFORAGE_AGENT_AGENT_STEP_H_
#define BIOFORAGE_AGENT_AGENT_STEP_H_

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "agent/controller.h"
#include "core/messages.h"
#include "core/proto/config.pb.h"
#include "core/util/notes.h"

namespace bioforage::agent {

class AgentStep {
 public:
  // `calibrated`: the network's parameters (agent/calibration.h), computed once by the caller.
  // The robot's built-in controller (MakeBuiltInController).
  AgentStep(const config::Experiment& config, int robot_id, const ForagingParams& calibrated);
  AgentStep(const config::Experiment& config, int robot_id);
  // Any controller (e.g. a user's own, docs/controllers.md).
  AgentStep(int robot_id, std::unique_ptr<Controller> controller);

  int id() const { return id_; }
  // A reward sample; kept until learned (duplicates and Rw already learned are ignored).
  void OnReward(const RewardMsg& reward);
  // Whether a frame is one to act on: this robot's, newer than the last answered (the final
  // frame repeats the last tick with `finished` set).
  bool Accepts(const SensorFrameMsg& frame) const;
  // The frame to act on next (one Accepts); the first one sets where learning starts; one after
  // a gap resynchronises (see Rejoin above).
  void OnFrame(const SensorFrameMsg& frame);
  // Learns the next Rw the current frame announces, if it has arrived; returns its telemetry.
  std::optional<TelemetryMsg> LearnNext();
  // What the current frame's resynchronisation did (see Rejoin above); `gap_ticks` 0: none.
  struct Rejoin {
    int64_t gap_ticks = 0;       // ticks the world went on without this agent
    int64_t last_answered = -1;  // the last tick it answered before the gap
    int skipped_from = 0;        // Rw skipped_from .. skipped_to not learned (none if from > to)
    int skipped_to = -1;
  };
  bool rejoined() const { return rejoin_.gap_ticks > 0; }
  const Rejoin& rejoin() const { return rejoin_; }
  // Every Rw the current frame announces is learned: Act() may go.
  bool CaughtUp() const { return learned_cycle_ >= frame_.cycle; }
  // Steps the controller on the current frame (CaughtUp() must hold) and returns its answer.
  MotorCommandMsg Act();

  const SensorFrameMsg& frame() const { return frame_; }
  bool seen_frame() const { return seen_frame_; }
  int learned_cycle() const { return learned_cycle_; }
  // The learned state to save (Controller::SaveState), and one to resume from
  // (Controller::LoadState: throws ConfigError naming `name` if it is bad). The caller keeps it
  // in a file.
  std::string SaveState() const { return controller_->SaveState(); }
  void LoadState(const std::string& text, const std::string& name) {
    controller_->LoadState(text, name);
  }
  const Controller& controller() const { return *controller_; }
  // What the step had to say since the last call (core/util/notes.h).
  Notes& notes() { return notes_; }

 private:
  // After a gap: see Rejoin above.
  void Resync();

  int id_;
  std::unique_ptr<Controller> controller_;
  SensorFrameMsg frame_;
  bool seen_frame_ = false;
  Rejoin rejoin_;
  int64_t last_tick_ = -1;
  int learned_cycle_ = 0;
  std::map<int, int64_t> pending_rewards_;  // Rw cycle -> tick
  Notes notes_;
};

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_AGENT_STEP_H_
