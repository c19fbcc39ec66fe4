// bioforage run --only PARTS [--ids LIST]: the part of a run this host starts, for a run split
// across hosts (docs/deploy.md). PARTS is a comma list of `world`, `supervisor`, `agents`
// (default: all three); LIST the agent ids this host runs (default: every robot).
//
//   host A:  bioforage run --only world,supervisor --domain 7 --peers hostB,hostC
//   host B:  bioforage run --only agents --ids 0,1 --domain 7 --peers hostA,hostC
//   host C:  bioforage run --only agents --ids 2,3 --domain 7 --peers hostA,hostB
//
// Each part writes its own OUT (logs/, processes.txt, config.textproto); the host with the
// supervisor also gets events.csv, run.pb, summary.json, the pictures and the closing summary.
// A part without the world needs --domain (it cannot agree on a free one alone); the world's
// part takes a free one when --domain is not given and prints it with the other hosts' command.
#ifndef BIOFORAGE_CLI_RUN_PARTS_H_
#define BIOFORAGE_CLI_RUN_PARTS_H_

#include <string>
#include <vector>

#include "process/flags.h"
#include "process/network_flags.h"

namespace bioforage::cli {

struct RunPartFlags {
  std::string only;  // --only, as typed
  std::string ids;   // --ids, as typed
  flags::Option* only_opt = nullptr;
  flags::Option* ids_opt = nullptr;
};

// --only PARTS and --ids LIST.
void AddRunPartFlags(flags::App& app, RunPartFlags* flags);

struct RunParts {
  bool world = true;
  bool supervisor = true;
  std::vector<int> agents;  // the agent ids started here
  bool whole = true;        // no --only: the whole run on this host
  // "world, supervisor" / "agents 2, 3" / "the whole run".
  std::string Describe() const;
};

// The parts of `flags` for an experiment of `robots` robots. Throws UsageError naming the flag and
// value: an unknown part, a bad or out-of-range id, --ids without agents, a part without the
// world but no --domain.
RunParts ResolveRunParts(const RunPartFlags& flags, int robots, bool domain_given);

// For the world's host of a split run: the command the other hosts run (one line per missing
// part), e.g. "bioforage run --only agents --ids 0,1,2,3 --domain 7 --peers 10.1.0.1"; "" for a
// whole run.
std::string OtherHostsHint(const RunParts& parts, int robots, int domain, const NetworkFlags& net);

// What the launcher of a part does besides starting its processes: says what this host runs,
// shows that it waits for a world elsewhere, and tells when a part without the supervisor is
// over (the run is over for a host when its supervisor ends, else when all its processes have).
class PartFollower {
 public:
  PartFollower(RunParts parts, const NetworkFlags& net, int domain, int robots);
  const RunParts& parts() const { return parts_; }
  // Logs the network and, for a part, what this host runs and what the other hosts run.
  void LogStart() const;
  // Without the world here and before the run is seen: "waiting for the world on domain D
  // (peers: ...)" at once and every 5 s.
  void PollWaiting(bool run_seen, double now_s);
  // A process of a part without the supervisor ended with `code`; -1 while others of the
  // `processes` run, else the part's exit code: 0 if every one exited 0, 2 if one exited 2 (bad
  // input: --peers reached no world, a refused agent id), else 1.
  int OnEnded(int code, size_t processes);

 private:
  RunParts parts_;
  const NetworkFlags& net_;
  int domain_;
  int robots_;
  WaitingNotice waiting_;
  size_t ended_ = 0;
  int result_ = 0;
};

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_RUN_PARTS_H_
