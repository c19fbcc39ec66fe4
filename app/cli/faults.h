// The launcher's fault injection: `bioforage run --faults SPEC`, `--faults-file FILE`, `--chaos
// SEED[:MEAN_S]` (+ `--chaos-all`) and the shorthand `--kill-agent ID@CYCLE`. The schedule's
// grammar is core/faults.h (docs/faults.md). FaultExecutor fires the events while the launcher
// follows the run: kill (SIGKILL to the process group), restart (with the saved state: an agent's
// state file, the world's checkpoint, the supervisor's record; `fresh`: an agent without it),
// pause (SIGSTOP, SIGCONT after `for`). Each fault and recovery is a row of OUT/events.csv (kind
// "ACTION:PROCESS", e.g. "kill:world", "continue:agent-1") and a Fault entry of OUT/run.pb.
//
// Reads (only with an agent-specialist-COLOUR target): bioforage_AgentTelemetry.
#ifndef BIOFORAGE_CLI_FAULTS_H_
#define BIOFORAGE_CLI_FAULTS_H_

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/faults.h"
#include "core/proto/config.pb.h"
#include "process/child.h"
#include "process/flags.h"

namespace bioforage::cli {

struct FaultFlags {
  std::string spec;        // --faults
  std::string file;        // --faults-file
  std::string chaos;       // --chaos SEED[:MEAN_S]
  bool chaos_all = false;  // --chaos-all
  std::string kill_agent;  // --kill-agent ID@CYCLE
};
void AddFaultFlags(flags::App& app, FaultFlags* flags);

// OUT/processes.txt: each child's name and pid, one a line (rewritten after each restart).
void WriteProcessList(const std::string& out_dir, ChildGroup& children);

// Where a restarted process takes up its state (the launcher passes these paths).
std::string AgentStatePath(const std::string& out_dir, int robot);
std::string WorldCheckpointPath(const std::string& out_dir);

class FaultExecutor {
 public:
  // Starts `name` ("world", "supervisor", "agent-N") again; `restart` says it resumes.
  using Spawn = std::function<Child(const std::string& name)>;

  // The schedule of `flags` checked against cfg; nullptr when there is none, unless
  // `restarts` (the launcher restarts crashed processes: it needs the executor's restart, and
  // the saved state it restarts from). Throws UsageError (exit 2) naming the flag for a bad
  // schedule.
  static std::unique_ptr<FaultExecutor> FromFlags(const FaultFlags& flags,
                                                  const config::Experiment& cfg,
                                                  const std::string& out_dir, int domain,
                                                  bool restarts = false);
  ~FaultExecutor();

  // The run's config with this schedule: timing.lost_wait_s raised to wait out its longest
  // pause of the world or the supervisor (faults::LostWaitFor).
  void FitTiming(config::Experiment* cfg) const;

  // Fires what is due: `cycle` Rw done and `tick` acknowledged (as the launcher observes them),
  // now_s the wall time. `spawn` restarts a process.
  void Poll(ChildGroup& children, int cycle, long long tick, double now_s, const Spawn& spawn);
  // The launcher saw `name` end: true if a fault ended it (the run goes on).
  bool Expected(const std::string& name) const;
  // Starts `name` again the one way every restart takes (a fault's, a crash's): killed first if
  // it still runs, then `spawn` resuming its saved state; a "restart:NAME" row and Fault entry
  // saying why (`spec`) and what it resumes from.
  void Restart(ChildGroup& children, const std::string& name, int cycle, long long tick,
               double now_s, const Spawn& spawn, const std::string& spec);
  // A row of events.csv ("ACTION:NAME") and a Fault entry of run.pb, written by the launcher
  // (the supervisor need not be up): "crash:world" with the wait status as its detail, ...
  void Note(const std::string& action, const std::string& name, int cycle, long long tick,
            double now_s, const std::string& spec, const std::string& detail);
  // SIGCONT to every paused process (before stopping them at the end of the run).
  void ContinuePaused(ChildGroup& children);
  int injected() const { return injected_; }

 private:
  struct Impl;
  explicit FaultExecutor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  int injected_ = 0;
};

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_FAULTS_H_
