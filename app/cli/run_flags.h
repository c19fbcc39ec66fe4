// The flags of `bioforage run` (app/cli/run.cc): the experiment's overrides, the output, the
// faults and restarts, security, the network, the parts of a run on this host, the executor.
#ifndef BIOFORAGE_APP_CLI_RUN_FLAGS_H_
#define BIOFORAGE_APP_CLI_RUN_FLAGS_H_

#include <string>

#include "app/cli/faults.h"
#include "app/cli/run_parts.h"
#include "app/cli/run_watch.h"
#include "app/cli/supervision.h"
#include "core/proto/config.pb.h"
#include "process/flags.h"
#include "process/network_flags.h"
#include "process/security_flags.h"

namespace bioforage::cli {

struct RunFlags {
  std::string config;
  int robots = 0;
  int cycles = 0;
  long long seed = 0;
  double alpha = 1.0;
  std::string sequence;
  double max_sim_time_s = 0;
  int until_stable = 0;
  std::string out;
  int domain = 0;
  bool realtime = false;
  bool quiet = false;
  bool agent_state = false;
  bool no_pictures = false;
  bool mcap = false;
  bool stats = false;
  FaultFlags faults;
  RestartFlags restart;  // --no-restart, --restart-limit, --restart-window, --resume
  SecureFlags secure;
  ViewOptions view;
  NetworkFlags net;              // --peers, --interface: passed on to every process
  RunPartFlags parts;            // --only, --ids (app/cli/run_parts.h)
  std::string executor = "dds";  // --executor: dds (the processes) or inproc (one process)
  // Which of the experiment's fields the command line overrides.
  flags::Option* robots_opt = nullptr;
  flags::Option* cycles_opt = nullptr;
  flags::Option* seed_opt = nullptr;
  flags::Option* alpha_opt = nullptr;
  flags::Option* sequence_opt = nullptr;
  flags::Option* max_sim_time_opt = nullptr;
  flags::Option* until_stable_opt = nullptr;
  flags::Option* domain_opt = nullptr;
};

// Declares every flag of `bioforage run` on `app`, into `f`.
void AddRunFlags(flags::App& app, RunFlags* f);

// The experiment: the config file (or the default, or the run's own with --resume) with the
// command line's overrides.
config::Experiment ExperimentFromFlags(const RunFlags& f);

// What the one-process executor cannot do: exit 2 (UsageError), naming the flag and why.
void CheckInprocFlags(const RunFlags& flags);

}  // namespace bioforage::cli

#endif  // BIOFORAGE_APP_CLI_RUN_FLAGS_H_
