// The supervisor node's rules, without DDS and without I/O: per world tick, the Sequencer's step,
// the run's record, the Rw and the tick's acknowledgement, in that order (the Rw goes out before
// the ack of its tick, and the world does not step until it has the ack, so every agent sees the
// Rw in time); liveness changes; and, at the end, whether every live agent's telemetry of the
// last Rw is in. Everything the step makes goes to its Outputs, in the order it is made: the
// samples to write (Rw, ack) and the entries of the run's record (ticks, retrievals, Rw, liveness,
// faults, telemetry, the end); RunLogOutputs (supervisor/run_log_outputs.h) writes the record
// into the run's files. Lines to log are its notes().
// The stall detector: once no Rw has been given for stall_time_s of simulated time, the run ends
// "stalled" (exit kExitStalled), naming the colours no live robot is attracted to (every live
// robot's threshold at its last telemetry below I_ina), also in the end's stall document.
// A world silent past peer_timeout_s is lost ("lost:world" in events.csv and the record) and
// waited for lost_wait_s more; its next state is "rejoined:world". The supervisor itself asleep
// past peer_timeout_s (stopped and continued) was lost to the world: it says so
// ("lost:supervisor", "rejoined:supervisor") and acknowledges again the tick it acknowledged
// last, which a world that had lost it may not have received; no tick is counted twice.
// supervisor/main.cc (or the one-process executor) feeds it the world's states and the agents'
// telemetry.
#ifndef BIOFORAGE_SUPERVISOR_SUPERVISOR_STEP_H_
#define BIOFORAGE_SUPERVISOR_SUPERVISOR_STEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/messages.h"
#include "core/proto/config.pb.h"
#include "core/util/notes.h"
#include "supervisor/run_record.h"
#include "supervisor/sequencer.h"

namespace bioforage::supervisor {

class SupervisorStep {
 public:
  // Where the step's results go, in the order they are made.
  class Outputs {
   public:
    virtual ~Outputs() = default;
    // Samples to write.
    virtual void Reward(const RewardMsg& rw) = 0;
    virtual void Ack(const TargetStateMsg& target) = 0;
    // The run's record (RunLog's entries, supervisor/run_log.h).
    virtual void Tick(const TickRecord& tick) = 0;
    virtual void Retrieval(const RetrievalEvent& event) = 0;
    virtual void Rw(const RwEvent& event) = 0;
    virtual void Liveness(int64_t tick, int robot, bool alive) = 0;
    virtual void Fault(const FaultRecord& fault) = 0;
    virtual void Telemetry(const TelemetryEntry& telemetry) = 0;
    virtual void End(const RunEnd& end) = 0;
  };

  // `config` and `out` must outlive the step. `resume`: a restarted supervisor takes up the run
  // from what its predecessor's record held (docs/faults.md); null: a new run.
  SupervisorStep(const config::Experiment& config, Outputs& out,
                 const RunLogResume* resume = nullptr);

  // The target state that acknowledges `tick` (-1: the supervisor is up).
  TargetStateMsg Ack(int64_t tick) const;
  // A world state worth handling: a tick not seen yet, while the run goes on (resumed: also the
  // last tick the record holds, which the supervisor before may not have acknowledged).
  bool Accepts(const WorldStateMsg& state) const;
  void OnWorldTick(const WorldStateMsg& state);
  void OnTelemetry(const TelemetryMsg& telemetry);
  // The world silent for silent_s, past peer_timeout_s (lost); heard again after silent_s.
  void OnWorldLost(double silent_s);
  void OnWorldBack(double silent_s);
  // The supervisor itself was asleep for slept_s (supervisor/main.cc's SleepWatch).
  void OnAsleep(double slept_s);
  // Every live agent's telemetry of the last Rw is in.
  bool TelemetryComplete() const;

  bool finished() const { return sequencer_.finished() || stalled_; }
  bool stalled() const { return stalled_; }
  // The colours (config::Colour) no live robot is attracted to: g_a V_th < I_ina at the robot's
  // latest telemetry (a robot without telemetry yet holds vth_initial for every colour).
  std::vector<int> UnattractedColours() const;
  // Why the run stalled, in words (empty unless stalled()).
  std::string StallReason() const;
  // Ends the run early ("interrupted", "world gone"): its End.
  void Abort(const std::string& reason, double wall_s);
  // Ends the run after the sequencer finished (or the run stalled): its End; returns the exit
  // code (kExitOk for "cycles done" and "stable", kExitMaxSimTime if max_sim_time_s stopped the
  // run before either, kExitStalled for "stalled").
  int Finish(double wall_s);

  int64_t ticks() const { return last_tick_ + 1; }
  double sim_time() const { return last_sim_time_; }
  const Sequencer& sequencer() const { return sequencer_; }
  // What the step had to say since the last call (core/util/notes.h).
  Notes& notes() { return notes_; }

 private:
  void CheckStall(const WorldStateMsg& state);
  int FinishStalled(double wall_s);
  // The stall document (stall.json, docs/outputs.md).
  std::string StallJson() const;
  void Resume(const RunLogResume& from);

  const config::Experiment& cfg_;
  Outputs& out_;
  Sequencer sequencer_;
  std::vector<bool> alive_;
  std::vector<double> travelled_;  // OnWorldTick's per-robot scratch, kept (no allocation per tick)
  std::vector<RobotTick> robots_;
  int64_t last_tick_ = -1;
  double last_sim_time_ = 0.0;
  double last_rw_sim_time_ = 0.0;
  bool stalled_ = false;
  std::vector<std::vector<float>> thresholds_;  // per robot, at its latest telemetry
  std::vector<int> thresholds_cycle_;           // the cycle of that telemetry (-1: none)
  std::vector<int> telemetry_cycle_;            // per robot: its latest telemetry's Rw (-1: none)
  bool resumed_ = false;                        // a restarted supervisor (docs/faults.md)
  bool woke_ = false;                           // asleep past peer_timeout_s once
  Notes notes_;
};

}  // namespace bioforage::supervisor

#endif  // BIOFORAGE_SUPERVISOR_SUPERVISOR_STEP_H_
