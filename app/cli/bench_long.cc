#include "app/cli/bench_long.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/exit_codes.h"
#include "process/child.h"
#include "process/paths.h"

namespace bioforage::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// VmHWM (peak resident set) of process `pid` in kB, -1 if it is gone.
int64_t PeakRssKb(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::strtoll(line.c_str() + 6, nullptr, 10);
  }
  return -1;
}

// Reads OUT/processes.txt ("name pid" lines, written by `bioforage run`) and raises each
// process's peak to what /proc says now.
void SamplePeaks(const std::string& out, std::map<std::string, int64_t>* peaks) {
  std::ifstream in(out + "/processes.txt");
  std::string name;
  long pid = 0;
  while (in >> name >> pid) {
    const int64_t kb = PeakRssKb(pid);
    if (kb > 0) (*peaks)[name] = std::max((*peaks)[name], kb);
  }
}

std::string FreshFolder() {
  char tmpl[] = "/tmp/bioforage-bench-long-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("cannot create a folder under /tmp");
  return std::string(tmpl) + "/run";
}

int64_t FolderBytes(const fs::path& dir) {
  int64_t total = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec)) total += static_cast<int64_t>(e.file_size(ec));
  }
  return total;
}

}  // namespace

void MeasureSpans(const std::string& path, int cycles, CycleSpan* early, CycleSpan* late) {
  early->first = cycles / 10 + 1;
  early->last = 2 * cycles / 10;
  late->first = 9 * cycles / 10 + 1;
  late->last = cycles;
  // (tick, wall) at the Rw of cycle k for the four cycles that bound the spans; cycle 0 is the
  // start (tick 0, wall 0).
  std::map<int, std::pair<int64_t, double>> at = {{0, {0, 0.0}}};
  const int wanted[] = {early->first - 1, early->last, late->first - 1, late->last};
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const Json j = Json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("cycle")) continue;
    const int k = j.value("cycle", 0);
    if (std::find(std::begin(wanted), std::end(wanted), k) == std::end(wanted)) continue;
    at[k] = {j.value("tick", int64_t{0}), j.value("wall_time_s", 0.0)};
  }
  for (CycleSpan* s : {early, late}) {
    const auto a = at.find(s->first - 1), b = at.find(s->last);
    if (a == at.end() || b == at.end() || s->last < s->first) continue;
    s->ticks = b->second.first - a->second.first;
    s->wall_s = b->second.second - a->second.second;
  }
}

LongBenchResult RunLongBench(const LongBenchOptions& o) {
  LongBenchResult r;
  r.out = o.out.empty() ? FreshFolder() : o.out;
  const std::string bin = o.bioforage.empty() ? ExecutableDir() + "/bioforage" : o.bioforage;
  const auto start = std::chrono::steady_clock::now();
  if (const fs::path parent = fs::path(r.out).parent_path(); !parent.empty()) {
    fs::create_directories(parent);
  }
  ChildOptions log;  // the run's own output, beside its folder
  log.log = r.out + ".log";
  log.truncate_log = true;
  Child run = Child::Spawn(
      {bin, "run", "--robots", std::to_string(o.robots), "--cycles", std::to_string(o.cycles),
       "--seed", std::to_string(o.seed), "--out", r.out, "--quiet", "--no-pictures"},
      log);
  const auto every = std::chrono::milliseconds(static_cast<int>(1e3 * o.sample_every_s));
  while (!run.Wait(every)) {
    SamplePeaks(r.out, &r.peak_rss_kb);
    const int64_t kb = PeakRssKb(run.pid());
    if (kb > 0) r.peak_rss_kb["bioforage run"] = std::max(r.peak_rss_kb["bioforage run"], kb);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = run.exit_code();
  MeasureSpans(r.out + "/cycles.jsonl", o.cycles, &r.early, &r.late);
  std::ifstream summary(r.out + "/summary.json");
  const Json s = Json::parse(summary, nullptr, false);
  if (s.is_object()) r.cycles_written = s.value("/files/cycles_written"_json_pointer, 0);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(r.out, ec)) {
    const int64_t bytes =
        e.is_directory(ec) ? FolderBytes(e.path()) : static_cast<int64_t>(e.file_size(ec));
    r.files.emplace_back(e.path().filename().string() + (e.is_directory(ec) ? "/" : ""), bytes);
  }
  std::sort(r.files.begin(), r.files.end());
  return r;
}

std::string FormatLongBench(const LongBenchResult& r) {
  std::ostringstream os;
  char line[160];
  std::snprintf(line, sizeof line, "run: %s, exit %d, %d cycles written, %.1f s wall\n",
                r.out.c_str(), r.exit_code, r.cycles_written, r.wall_s);
  os << line;
  for (const CycleSpan* s : {&r.early, &r.late}) {
    std::snprintf(line, sizeof line, "cycles %5d-%-5d  %8lld ticks  %8.2f s  %7.3f ms per tick\n",
                  s->first, s->last, static_cast<long long>(s->ticks), s->wall_s, s->ms_per_tick());
    os << line;
  }
  const double ratio =
      r.early.ms_per_tick() > 0 ? r.late.ms_per_tick() / r.early.ms_per_tick() : 0.0;
  std::snprintf(line, sizeof line, "ratio late/early per tick: %.3f (bar: <= 1.3)\n", ratio);
  os << line;
  os << "peak RSS (VmHWM, sampled):\n";
  for (const auto& [name, kb] : r.peak_rss_kb) {
    std::snprintf(line, sizeof line, "  %-16s %8.1f MB\n", name.c_str(), kb / 1024.0);
    os << line;
  }
  os << "outputs:\n";
  int64_t total = 0;
  for (const auto& [name, bytes] : r.files) {
    std::snprintf(line, sizeof line, "  %-20s %10.2f MB\n", name.c_str(), bytes / 1048576.0);
    os << line;
    total += bytes;
  }
  std::snprintf(line, sizeof line, "  %-20s %10.2f MB\n", "total", total / 1048576.0);
  os << line;
  return os.str();
}

int RunLongBenchCommand(const LongBenchOptions& options) {
  const LongBenchResult r = RunLongBench(options);
  std::fputs(FormatLongBench(r).c_str(), stdout);
  return r.exit_code == kExitOk ? kExitOk : kExitFailure;
}

}  // namespace bioforage::cli
