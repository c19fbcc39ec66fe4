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

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "process/network_flags.h"

namespace bioforage::cli {

struct RunPartFlags {
  std::string only;  // --only, as typed
  std::string ids;   // --ids, as typed
  CLI::Option* only_opt = nullptr;
  CLI::Option* ids_opt = nullptr;
};

// --only PARTS and --ids LIST.
void AddRunPartFlags(CLI::App& app, RunPartFlags* flags);

struct RunParts {
  bool world = true;
  bool supervisor = true;
  std::vector<int> agents;  // the agent ids started here
  bool whole = true;        // no --only: the whole run on this host
  // "world, supervisor" / "agents 2, 3" / "the whole run".
  std::string Describe() const;
  // The run is over for this host when the supervisor ends (if here), else when every local
  // process has ended.
  bool ends_with_supervisor() const { return supervisor; }
};

// The parts of `flags` for an experiment of `robots` robots. Throws UsageError naming the flag and
// value: an unknown part, a bad or out-of-range id, --ids without agents, a part without the
// world but no --domain.
RunParts ResolveRunParts(const RunPartFlags& flags, int robots, bool domain_given);

// For the world's host of a split run: the command the other hosts run (one line per missing
// part), e.g. "bioforage run --only agents --ids 0,1,2,3 --domain 7 --peers 10.1.0.1"; "" for a
// whole run.
std::string OtherHostsHint(const RunParts& parts, int robots, int domain, const NetworkFlags& net);

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_RUN_PARTS_H_
