// Campaigns: a spec (core/proto/campaign.proto) names arenas, group sizes, activation
// sequences, alpha values and seeds; every combination is one run. This file holds the pure logic
// of `bioforage campaign` (spec loading and validation, run enumeration, shards, resume
// bookkeeping, runs.csv) and of `bioforage report` (per-run metrics from run.pb, aggregation into
// the paper's tables), plus the two commands themselves, so that tests can call them in-process.
#ifndef BIOFORAGE_CAMPAIGN_H_
#define BIOFORAGE_CAMPAIGN_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/proto/campaign.pb.h"
#include "core/proto/config.pb.h"

namespace bioforage::campaign {

// --- Locations ---------------------------------------------------------------------------------

// The repository root (it holds configs/default.textproto): $BIOFORAGE_ROOT if set, else the
// nearest folder above the executable `exe` that has configs/default.textproto, else `fallback`.
std::string FindRepoRoot(const std::string& exe, const std::string& fallback = "");

// The arena config an entry of Spec.arena names: ENTRY, then ENTRY.textproto, relative to
// `spec_dir` (or absolute), then the same in REPO_ROOT/configs/arenas/. "" if none exists.
std::string ResolveArena(const std::string& entry, const std::string& spec_dir,
                         const std::string& repo_root);

// --- Spec and runs -----------------------------------------------------------------------------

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
  uint64_t seed = 0;
  int cycles = 0;
  config::Experiment experiment;  // the arena config with the run's values put in
};

struct Campaign {
  std::string spec_file;
  Spec spec;
  std::vector<Run> runs;  // arena x robots x sequence x alpha x seed, seed varying fastest
};

// Parses and validates a spec; `name` is its file name in errors, `spec_dir` the folder arenas
// are resolved from. Throws ConfigError("file", line, message) for every problem: parse errors,
// unknown arenas, an empty set (no arena, robots, sequence, alpha or seed), duplicate values,
// robots < 1, alpha outside [0, 1], bad sequences or ones naming a colour an arena lacks, cycles
// < 1, and combinations the arena config rejects.
Campaign ParseCampaign(const std::string& text, const std::string& name,
                       const std::string& spec_dir, const std::string& repo_root);
Campaign LoadCampaign(const std::string& path, const std::string& repo_root);

// "A1-r3-BYRV-a1.0-s1". Characters other than letters, digits, '_' and '.' in the arena name
// become '_'.
std::string RunId(const std::string& arena, int robots, const std::string& sequence, double alpha,
                  uint64_t seed);
// Shortest decimal that reads back as v, always with a '.': 1 -> "1.0", 0.5 -> "0.5".
std::string FormatAlpha(double alpha);

// --shard i/n: the runs with index % n == i.
struct Shard {
  int index = 0;
  int count = 1;
};
// "i/n" with 0 <= i < n; throws std::invalid_argument otherwise.
Shard ParseShard(const std::string& text);
std::vector<size_t> ShardIndices(size_t total, const Shard& shard);

// --- Run records -------------------------------------------------------------------------------

// What the report and the resume logic need from a run.pb.
struct RunRecord {
  bool has_header = false;
  config::Experiment config;
  int domain = -1;
  std::vector<metrics::CycleRecord> cycles;  // in order
  // telemetry[k][robot]: robot's thresholds after Rw k+1 (empty if none was received);
  // telemetry_colours[robot]: the colours of those thresholds.
  std::vector<std::vector<std::vector<float>>> telemetry;
  std::vector<std::vector<int>> telemetry_colours;
  bool has_end = false;
  int cycles_completed = 0;
  std::string end_reason;
  double wall_time_s = 0.0;
  bool truncated = false;  // the file ended inside an entry
};

// Reads a record; throws std::runtime_error if it is missing or not a record.
RunRecord ReadRunRecord(const std::string& path);

enum class RunState {
  kMissing,   // no run.pb (never started)
  kPartial,   // a record without End, or with fewer cycles than asked, or for another run
  kComplete,  // End with cycles_completed == cycles (or ended by max sim time)
};
// The state of run `run` in its folder `run_dir` (which holds run.pb).
RunState CheckRun(const std::string& run_dir, const Run& run);

// --- Per-run measures --------------------------------------------------------------------------

struct RunMetrics {
  std::string arena;
  std::string arena_class;
  int robots = 0;
  std::string sequence;
  double alpha = 1.0;
  uint64_t seed = 0;
  int cycles_requested = 0;
  int cycles = 0;         // completed cycles in the record
  bool complete = false;  // End present with every requested cycle
  std::vector<int> sequence_colours;
  int window = 0;                       // the S(w) and solution window used: min(w, cycles)
  int early_window = 0;                 // cycles averaged for "early" and "late": min(w, cycles/2)
  metrics::Solution solution;           // over the last `window` cycles
  std::string solution_string;          // the paper's notation
  std::vector<double> specialisation;   // S(w), window ends window..cycles
  std::vector<double> diversity;        // D(k) eq. 7 as printed, k = 0 (start) .. cycles
  std::vector<double> caste_diversity;  // CasteDiversity(k), k = 0 .. cycles
  int diversity_rise = -1;              // RiseTime(diversity), cycles
  int caste_diversity_rise = -1;
  double solution_entropy = 0.0;  // SocialEntropy(solution)
  double learned_entropy = 0.0;   // SocialEntropy of the final active sets
  bool has_telemetry = false;
  double rw_time_first = 0.0;  // mean Rw time (s) over the first early_window cycles
  double rw_time_last = 0.0;   // ... over the last early_window cycles
  double space_first = 0.0;    // mean normalised group space, same windows
  double space_last = 0.0;
  std::string target_distances;  // "BY = 1.98, BR = 2.49, ..." in the arena config's order
};

// The measures of one run; `window` is the nominal w (10 in the paper).
RunMetrics AnalyseRun(const RunRecord& record, int window = 10);

// --- runs.csv ----------------------------------------------------------------------------------

struct RunRow {
  const Run* run = nullptr;
  int domain = -1;
  // pending, running, ok, max_sim_time (stopped by max_sim_time_s: a success), failed,
  // interrupted
  std::string status;
  int exit_code = -1;
  bool has_metrics = false;
  RunMetrics metrics;
  double wall_time_s = 0.0;
  double start_unix_s = 0.0;  // 0: unknown
  double end_unix_s = 0.0;
};
std::string RunsCsvHeader();
std::string RunsCsvLine(const RunRow& row);
// A field quoted as CSV needs it (commas, quotes, newlines).
std::string CsvField(const std::string& text);

// --- Report ------------------------------------------------------------------------------------

// A run found in a campaign folder.
struct ReportRun {
  std::string id;
  std::string dir;
  RunMetrics metrics;
};

struct ReportInput {
  std::string title;
  std::vector<std::string> sources;  // the campaign folders
  std::vector<ReportRun> runs;       // complete runs, sorted by id
  int incomplete = 0;                // run folders without a complete record (left out)
  int unreadable = 0;                // run folders whose run.pb could not be read
  int duplicates = 0;                // the same run id in more than one folder (first kept)
  int stopped_by_time = 0;           // complete runs that max_sim_time_s ended early (kept)
  std::vector<std::string> notes;    // one line each, shown in the report
  int window = 10;
};

// Reads every DIR/runs/*/run.pb of the folders. Throws ConfigError(dir, 0, ...) for a folder
// that is not a campaign folder (no runs/).
ReportInput CollectRuns(const std::vector<std::string>& dirs, int window = 10);

// The report (Markdown). `plots` names the PNG files written (empty if none); `plot_error` says
// why they are missing.
std::string ReportMarkdown(const ReportInput& input, const std::vector<std::string>& plots,
                           const std::string& plot_error);
// The data the plotting script draws (JSON).
std::string ReportJson(const ReportInput& input);
// The PNG files scripts/report_plots.py writes.
std::vector<std::string> PlotFiles();

// --- Commands ----------------------------------------------------------------------------------

struct CommandEnv {
  std::string exe;        // the bioforage binary (campaign runs `exe run ...`)
  std::string repo_root;  // configs/arenas/ and scripts/ are found here
  std::string python = "/usr/bin/python3";
};

// `bioforage campaign SPEC --jobs J --out DIR [--shard i/n] [--first-domain D]`; argv[0] is
// "campaign". Returns 0 if every run succeeded, 1 if any failed, 2 for bad input, 130 when
// stopped by SIGINT or SIGTERM.
int CampaignCommand(int argc, char** argv, const CommandEnv& env);

// `bioforage report DIR [DIR2 ...] [--out DIR] [--window W]`; argv[0] is "report". Returns 0 with
// every table and plot written, 1 if the plots could not be made (report.md says why), 2 for bad
// input.
int ReportCommand(int argc, char** argv, const CommandEnv& env);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_CAMPAIGN_H_
