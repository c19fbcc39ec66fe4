// The one-process executor (bioforage run --executor inproc): the world step, the supervisor
// step and one agent step per robot in this process, in the lockstep's own order, with no DDS.
// The agents still share nothing: each is its own AgentStep, fed only its own robot's frame and
// the global Rw, as over DDS. A tick:
//   1. the world senses tick k: every robot's frame, the world state, the contacts (each frame
//      carries the Rw count of the supervisor's ack of tick k-1, as the world publishes it);
//   2. the supervisor takes the world state: its Rw (if any) goes to every agent, its ack to the
//      world;
//   3. each agent takes its frame, learns every Rw the frame announces (its telemetry goes to the
//      supervisor) and answers with its wheel speeds;
//   4. the tick is complete: the world steps (or, the ack saying the run is over, the agents get
//      the final frame, learn the last Rw, and the supervisor ends the run).
// The outcome of a DDS lockstep tick does not depend on the order its samples arrive in (the
// determinism contract of world/world_step.h and agent/agent_step.h), so this run's events.csv
// is byte-identical to the DDS run's for the same config and seed. The steps' notes go to
// OUT/logs/world.log, supervisor.log and agent-N.log, as the processes' logs would.
#ifndef BIOFORAGE_CLI_INPROC_RUN_H_
#define BIOFORAGE_CLI_INPROC_RUN_H_

#include <functional>
#include <memory>
#include <string>

#include "app/cli/run_watch.h"
#include "core/proto/config.pb.h"

namespace bioforage::cli {

struct InprocOptions {
  bool realtime = false;       // pace the ticks at the simulated rate
  bool agent_state = false;    // each agent's state in OUT/agent-ID.state after each Rw
  bool stats = false;          // stage timings in OUT/stats/inproc.json at the end
  long long log_every = 2000;  // the world's progress note every K ticks (0: never)
  ViewOptions view;
};

class InprocRun {
 public:
  // Creates the run's files in `out` (its logs/ must exist). Throws std::runtime_error if it
  // cannot write there.
  InprocRun(const config::Experiment& config, const std::string& out, const InprocOptions& options);
  ~InprocRun();

  // Runs to the end, calling `after_tick` after each tick (the progress line; it may ask to stop
  // by returning false: the run is then "interrupted"). Returns the supervisor's exit code
  // (kExitOk, kExitMaxSimTime, kExitStalled), or -1 if `after_tick` stopped it.
  int Run(const std::function<bool()>& after_tick);

  const RunProgress& progress() const;
  long long ticks() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_INPROC_RUN_H_
