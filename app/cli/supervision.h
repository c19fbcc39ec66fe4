// The supervising launcher (docs/faults.md, "Unplanned crashes"): `bioforage run` starts again
// any process of the run that dies without being asked to (killed from outside, a segfault, the
// OOM killer), the one way a fault's restart does (FaultExecutor::Restart: the world from its
// checkpoint, the supervisor from its record, an agent from its saved state), after a back-off
// and within a budget per process (core/util/restart_budget.h). Each crash is a "crash:NAME"
// row of events.csv and a Fault entry of run.pb, written by the launcher at once (so also while
// the supervisor is the one down), with the wait status as the entry's detail; each restart a
// "restart:NAME" row. A process that keeps crashing past its budget ends the run: exit 1 and
// summary.json's end_reason "crashed" with an end_detail saying which and how.
//
// `bioforage run --resume DIR` goes on with a run whose launcher was killed: the processes it
// had died with it (each gets SIGTERM when the launcher dies; the supervisor writes end_reason
// "launcher killed"), and every one is started again as after a crash.
#ifndef BIOFORAGE_CLI_SUPERVISION_H_
#define BIOFORAGE_CLI_SUPERVISION_H_

#include <map>
#include <string>
#include <vector>

#include "app/cli/faults.h"
#include "core/metrics.h"
#include "core/proto/config.pb.h"
#include "core/util/restart_budget.h"
#include "process/flags.h"

namespace bioforage::cli {

struct RestartFlags {
  bool no_restart = false;  // --no-restart: a crash ends the run as before
  int limit = 5;            // --restart-limit N: restarts per process within the window
  double window_s = 60.0;   // --restart-window S
  std::string resume;       // --resume DIR
  flags::Option* resume_opt = nullptr;
};
void AddRestartFlags(flags::App& app, RestartFlags* flags);

class CrashRestarts {
 public:
  explicit CrashRestarts(const RestartFlags& flags);

  // Whether a process that ended with `wait_status`, unasked, crashed: killed by a signal or an
  // exit other than 0 (done), 2 (bad input: starting it again would not help), 3 (stalled, max
  // sim time) and 4 (a file could not be written).
  static bool IsCrash(int wait_status);
  // `name` crashed at now_s with `status` (DescribeStatus): its "crash:NAME" row (through
  // `faults`, at the launcher's cycle and tick); true if it is started again after its back-off
  // (TakeDue), false once its budget is spent (then Exhausted() says so).
  bool OnCrash(FaultExecutor& faults, const std::string& name, const std::string& status, int cycle,
               long long tick, double now_s, const std::string& out_dir);
  // The back-off of `name` before its restart (OnCrash true).
  double delay_s(const std::string& name) const;
  // The processes whose back-off is over, taken off the list.
  std::vector<std::string> TakeDue(double now_s);
  // "world crashed 6 times within 60 s (killed by signal 9); the restart budget is 5".
  std::string Exhausted(const std::string& name, const std::string& status) const;

 private:
  RestartPolicy policy_;
  std::map<std::string, RestartBudget> budgets_;
  std::map<std::string, double> due_;     // name -> wall time of its restart
  std::map<std::string, double> delays_;  // name -> its last back-off
};

// The run in out_dir ended as `status` although its summary may say otherwise (the supervisor
// stopped or gone): summary.json's finished, end_reason and end_detail, and cycles_completed
// the record's count of Rw if that is more. Best effort: a summary that cannot be read or
// written is said on stderr.
void MarkRunEnded(const std::string& out_dir, metrics::RunStatus status, const std::string& detail);

// The highest Rw cycle of the record at `path` (0 if none or unreadable).
int RecordCycles(const std::string& path);

// --resume DIR: the run's config (DIR/config.textproto). Throws UsageError (exit 2) naming DIR
// unless it holds a run to go on with (its config and run.pb; no process of its processes.txt
// still running; not ended by its own rules), or if `other_flags` (--config, --out, the
// experiment's flags: the run goes on as it was started).
config::Experiment ResumedExperiment(const std::string& dir, bool other_flags);

// The last error line of process `name`'s log (OUT/logs/NAME.log; its last line if none says
// "error"): what a process that exited 2 (bad input) refused, what a supervisor that exited 4
// could not write.
std::string LastErrorOf(const std::string& name, const std::string& out_dir);

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_SUPERVISION_H_
