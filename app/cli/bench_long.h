// `bioforage bench --long`, the long-run benchmark: one `bioforage run` of many Rw
// cycles (10,000 by default) in lockstep, and what it cost: the wall time per tick over the second
// tenth of the cycles (1,001-2,000 of 10,000) and over the last tenth (9,001-10,000), their ratio
// (constant work per Rw gives about 1), the peak RSS of every process of the run (VmHWM from /proc,
// sampled while they run) and the size of each output file. It prints figures and asserts nothing.
#ifndef BIOFORAGE_CLI_BENCH_LONG_H_
#define BIOFORAGE_CLI_BENCH_LONG_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace bioforage::cli {

struct LongBenchOptions {
  int cycles = 10000;
  int robots = 4;
  uint64_t seed = 1;
  std::string out;              // the run's folder; empty: a fresh folder under /tmp
  std::string bioforage;        // the bioforage binary; empty: this executable
  double sample_every_s = 0.5;  // how often the processes' peak RSS is read
};

// The cost of cycles [first, last]: wall seconds and ticks between the Rw of cycle first - 1
// (or the start) and the Rw of cycle last, from cycles.jsonl's tick and wall_time_s.
struct CycleSpan {
  int first = 0;
  int last = 0;
  int64_t ticks = 0;
  double wall_s = 0.0;
  double ms_per_tick() const { return ticks > 0 ? 1e3 * wall_s / static_cast<double>(ticks) : 0; }
};

struct LongBenchResult {
  int exit_code = 0;  // the run's
  int cycles_written = 0;
  double wall_s = 0.0;
  CycleSpan early, late;
  std::map<std::string, int64_t> peak_rss_kb;  // per process name (bioforage, world, agent-0, ...)
  std::vector<std::pair<std::string, int64_t>> files;  // name, bytes
  std::string out;
};

// The spans [n/10 + 1, 2n/10] and [9n/10 + 1, n] of an n-cycle run, read from its cycles.jsonl
// at `path` (streaming: memory does not grow with n); a span whose lines are missing stays
// zero.
void MeasureSpans(const std::string& path, int cycles, CycleSpan* early, CycleSpan* late);

// Runs the benchmark; throws std::runtime_error if the run cannot start.
LongBenchResult RunLongBench(const LongBenchOptions& options);

// The figures as the command prints them.
std::string FormatLongBench(const LongBenchResult& result);

// `bioforage bench --long`: runs it, prints the figures; 0 if the run succeeded, else 1.
int RunLongBenchCommand(const LongBenchOptions& options);

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_BENCH_LONG_H_
