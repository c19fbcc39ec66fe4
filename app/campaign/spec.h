// Campaign specs (core/proto/campaign.proto): a spec names arenas, group sizes, activation
// sequences, alpha values and seeds; every combination is one run. Parsing, validation (every
// error names the spec file and line) and the enumeration of the runs.
#ifndef BIOFORAGE_APP_CAMPAIGN_SPEC_H_
#define BIOFORAGE_APP_CAMPAIGN_SPEC_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/proto/campaign.pb.h"
#include "core/proto/config.pb.h"

namespace bioforage::campaign {

// The largest DDS domain id with the default RTPS port mapping.
inline constexpr int kMaxDomain = 232;

// One combination of the spec.
struct Run {
  size_t index = 0;         // position in the enumeration order
  std::string id;           // e.g. "A1-r3-BYRV-a1.0-s1", also the folder name under runs/
  std::string arena;        // the arena's name (arena.name, else the file's stem)
  std::string arena_class;  // arena.arena_class
  std::string arena_file;   // the resolved arena config
  int robots = 0;
  std::string sequence;  // normalised, e.g. "B-Y-R-V"
  double alpha = 1.0;
  int ltm_mode = -1;  // Spec.ltm_mode value (config::Brain::LtmMode); -1: the arena config's
  uint64_t seed = 0;
  int cycles = 0;
  std::string variant;            // Spec.variant name ("" without variants or for the plain one)
  std::string controller;         // Spec.controller name ("" without the controller axis)
  std::string fault_name;         // Spec.fault name ("" without faults)
  std::string faults;             // the schedule for `bioforage run --faults` ("" for none)
  config::Experiment experiment;  // the arena config with the run's values put in
};

struct Campaign {
  std::string spec_file;
  Spec spec;
  // arena x robots x sequence x alpha (x LTM reading for alpha < 1) x controller x variant x
  // fault x seed,
  // seed varying fastest; with Spec.sequence_per_seed only the seeds i with i mod S equal to the
  // sequence's index (the paired design)
  std::vector<Run> runs;
};

// The arena config an entry of Spec.arena names: ENTRY, then ENTRY.textproto, relative to
// `spec_dir` (or absolute), then the same in DATA_DIR/arenas/ (data_dir: process/paths.h
// DataDir()). "" if none exists.
std::string ResolveArena(const std::string& entry, const std::string& spec_dir,
                         const std::string& data_dir);

// Parses and validates a spec; `name` is its file name in errors, `spec_dir` the folder arenas
// are resolved from first. Throws ConfigError("file", line, message) for every problem: parse
// errors, unknown arenas, an empty set (no arena, robots, sequence, alpha or seed), duplicate
// values, robots < 1, alpha outside [0, 1], an ltm_mode without an alpha < 1 to use it, bad
// sequences or ones naming a colour an arena lacks,
// cycles < 1, variant or fault names that are unnamed, repeated or not [A-Za-z0-9._]+, and
// combinations the arena config rejects.
Campaign ParseCampaign(const std::string& text, const std::string& name,
                       const std::string& spec_dir, const std::string& data_dir);
Campaign LoadCampaign(const std::string& path, const std::string& data_dir);

// Sets every run's cycles (and its experiment's) to `cycles`, for `bioforage campaign --cycles
// N`: the whole design tried small. A record of another length is never taken for a complete run
// (CheckRun compares the cycles), so a campaign folder resumed at the spec's length redoes them.
void OverrideCycles(int cycles, Campaign* campaign);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_SPEC_H_
