// The half of app/campaign/slurm.h that talks to Slurm: sbatch to submit, squeue to follow, the
// shards' folders for the runs done.
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "app/campaign/progress.h"
#include "app/campaign/run_state.h"
#include "app/campaign/runs_csv.h"
#include "app/campaign/slurm.h"
#include "app/runs/format.h"
#include "app/runs/records.h"
#include "core/config.h"
#include "core/exit_codes.h"
#include "core/util/atomic_file.h"
#include "process/child.h"
#include "process/flags.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

fs::path SlurmDir(const std::string& out) { return fs::path(out) / "slurm"; }
fs::path SubmissionPath(const std::string& out) { return SlurmDir(out) / "submission.json"; }
fs::path ExitPath(const std::string& out, int shard) {
  return SlurmDir(out) / ("shard-" + std::to_string(shard) + ".exit");
}

std::string ReadOrEmpty(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct ToolResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a Slurm client program (sbatch, squeue) to its end, up to `timeout_s`; its output goes
// through a scratch file in OUT/slurm/. Throws std::runtime_error if it cannot start or hangs.
ToolResult RunTool(const std::vector<std::string>& args, const std::string& out_dir,
                   double timeout_s = 60) {
  const fs::path scratch = SlurmDir(out_dir) / (".tool-" + std::to_string(::getpid()) + ".out");
  ChildOptions options;
  options.log = scratch.string();
  options.truncate_log = true;
  Child child = Child::Spawn(args, options);
  if (!child.Wait(std::chrono::milliseconds(static_cast<int>(timeout_s * 1000)))) {
    child.Stop(std::chrono::seconds(2));
    throw std::runtime_error(args.front() + " did not answer within " + FormatDuration(timeout_s) +
                             ": " + Trim(ReadOrEmpty(scratch)));
  }
  ToolResult r{child.exit_code(), ReadOrEmpty(scratch)};
  std::error_code ec;
  fs::remove(scratch, ec);
  return r;
}

// Array task -> state (PENDING, RUNNING, ...) of `job` in the queue; empty once it has left.
std::map<int, std::string> QueueStates(const SlurmOptions& o, const std::string& job,
                                       const std::string& out_dir) {
  const ToolResult r = RunTool({o.squeue, "-h", "-r", "-j", job, "-o", "%K %T"}, out_dir);
  std::map<int, std::string> states;
  if (r.exit_code != 0) {
    // A job the controller has already forgotten (MinJobAge) is not an error: it left.
    if (r.output.find("Invalid job id") != std::string::npos) return states;
    throw std::runtime_error(o.squeue + " -j " + job + " failed (exit " +
                             std::to_string(r.exit_code) + "): " + Trim(r.output));
  }
  std::istringstream in(r.output);
  std::string task;
  std::string state;
  while (in >> task >> state) {
    try {
      states[std::stoi(task)] = state;
    } catch (const std::exception&) {
      // "N/A" for a job that is not an array: not ours
    }
  }
  return states;
}

struct Submission {
  json doc;  // OUT/slurm/submission.json
  int shards() const { return doc.value("shards", 0); }
  std::string last_job() const {
    const json& jobs = doc.value("submissions", json::array());
    return jobs.empty() ? "" : jobs.back().value("job_id", "");
  }
  std::set<int> last_array() const {
    std::set<int> out;
    const json& jobs = doc.value("submissions", json::array());
    if (!jobs.empty()) {
      for (int i : jobs.back().value("shards", std::vector<int>{})) out.insert(i);
    }
    return out;
  }
  double last_unix_s() const {
    const json& jobs = doc.value("submissions", json::array());
    return jobs.empty() ? 0.0 : jobs.back().value("unix_s", 0.0);
  }
  size_t complete_at_submission(int shard) const {
    const json& jobs = doc.value("submissions", json::array());
    if (jobs.empty()) return 0;
    const auto v = jobs.back().value("complete", std::vector<size_t>{});
    return static_cast<size_t>(shard) < v.size() ? v[static_cast<size_t>(shard)] : 0;
  }
  size_t total() const {
    size_t n = 0;
    for (size_t r : doc.value("runs_per_shard", std::vector<size_t>{})) n += r;
    return n;
  }
};

// True if `path` was modified after `unix_s` (seconds since the epoch).
bool Newer(const std::string& path, double unix_s) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  return static_cast<double>(st.st_mtim.tv_sec) + st.st_mtim.tv_nsec * 1e-9 > unix_s;
}

// OUT/slurm/submission.json; nullopt if there is none.
std::optional<Submission> ReadSubmission(const std::string& out) {
  if (!IsFile(SubmissionPath(out))) return std::nullopt;
  try {
    return Submission{json::parse(ReadFileOrThrow(SubmissionPath(out).string()))};
  } catch (const json::exception& e) {
    throw ConfigError(SubmissionPath(out).string(), 0, e.what());
  }
}

// Every shard's state: the runs its runs.csv counts, its exit file, its task in `queue`.
std::vector<ShardState> ReadShards(const std::string& out, const Submission& sub,
                                   const std::map<int, std::string>& queue) {
  const auto per_shard = sub.doc.value("runs_per_shard", std::vector<size_t>{});
  const std::set<int> submitted = sub.last_array();
  std::vector<ShardState> states;
  for (int i = 0; i < static_cast<int>(per_shard.size()); ++i) {
    ShardState s;
    s.index = i;
    s.runs = per_shard[static_cast<size_t>(i)];
    s.submitted = submitted.count(i) > 0;
    const std::string csv = ShardDir(out, i) + "/runs.csv";
    if (s.submitted && !Newer(csv, sub.last_unix_s())) {
      s.done = sub.complete_at_submission(i);  // the task has not rewritten runs.csv yet
    } else {
      for (const auto& [id, row] : ReadRunsCsv(csv)) {
        const auto status = metrics::ParseRunStatus(row.count("status") ? row.at("status") : "");
        if (status && metrics::IsSuccess(*status)) ++s.done;
        if (status == metrics::RunStatus::kFailed) ++s.failed;
      }
    }
    if (const auto it = queue.find(i); it != queue.end()) s.queue = it->second;
    const std::string code = Trim(ReadOrEmpty(ExitPath(out, i)));
    if (!code.empty()) s.exit_code = std::atoi(code.c_str());
    states.push_back(s);
  }
  return states;
}

// The complete runs of each shard in its folder (the records: runs.csv may be older).
std::vector<size_t> CompleteRuns(const Campaign& campaign, const std::string& out, int shards) {
  std::vector<size_t> complete;
  for (int i = 0; i < shards; ++i) {
    size_t n = 0;
    for (size_t idx : ShardIndices(campaign.runs.size(), {i, shards})) {
      const Run& run = campaign.runs[idx];
      n += CheckRun(ShardDir(out, i) + "/runs/" + run.id, run) == RunState::kComplete;
    }
    complete.push_back(n);
  }
  return complete;
}

// The shards with a run that is not complete.
std::vector<int> UnfinishedShards(const Campaign& campaign, const std::string& out, int shards,
                                  std::vector<size_t>* complete = nullptr) {
  const std::vector<size_t> done = CompleteRuns(campaign, out, shards);
  std::vector<int> unfinished;
  for (int i = 0; i < shards; ++i) {
    if (done[static_cast<size_t>(i)] < ShardIndices(campaign.runs.size(), {i, shards}).size()) {
      unfinished.push_back(i);
    }
  }
  if (complete != nullptr) *complete = done;
  return unfinished;
}

// The submission record for `campaign` in `out`, checked against an earlier one.
Submission PrepareSubmission(const Campaign& campaign, const RunnerOptions& r,
                             const SlurmOptions& o) {
  Submission sub;
  if (auto earlier = ReadSubmission(r.out_dir)) {
    if (earlier->shards() != o.shards) {
      throw UsageError("--shards " + std::to_string(o.shards) + ": " + r.out_dir +
                       " was submitted with " + std::to_string(earlier->shards()) +
                       " shards; resubmit with --shards " + std::to_string(earlier->shards()) +
                       " (or use another --out)");
    }
    sub = *earlier;
  }
  std::vector<size_t> per_shard;
  for (int i = 0; i < o.shards; ++i) {
    per_shard.push_back(ShardIndices(campaign.runs.size(), {i, o.shards}).size());
  }
  sub.doc["spec"] = fs::absolute(r.spec_path).string();
  sub.doc["shards"] = o.shards;
  sub.doc["jobs"] = r.jobs;
  sub.doc["first_domain"] = r.first_domain;
  sub.doc["runs_per_shard"] = per_shard;
  if (!sub.doc.contains("submissions")) sub.doc["submissions"] = json::array();
  return sub;
}

// sbatch; returns the job id. A refused partition or time limit is bad input (UsageError).
std::string Sbatch(const SlurmOptions& o, const std::string& out, const std::vector<int>& array) {
  std::vector<std::string> args = {o.sbatch, "--parsable", "--array=" + ArrayRange(array)};
  args.insert(args.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  args.push_back((SlurmDir(out) / "job.sh").string());
  ToolResult r;
  try {
    r = RunTool(args, out);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(
        std::string(e.what()) +
        " (--slurm needs the Slurm client programs, Debian slurm-client (scripts/deps "
        "slurm installs a one-node Slurm), "
        "and a cluster they reach)");
  }
  const std::string text = Trim(r.output);
  if (r.exit_code != 0) {
    if (text.find("partition") != std::string::npos && !o.partition.empty()) {
      throw UsageError("--partition " + o.partition + ": " + text);
    }
    if (text.find("time limit") != std::string::npos && !o.time.empty()) {
      throw UsageError("--time " + o.time + ": " + text);
    }
    std::string hint;
    if (text.find("configuration source") != std::string::npos ||
        text.find("Unable to contact") != std::string::npos) {
      hint = "\n(no cluster reached: sbatch reads it from SLURM_CONF or /etc/slurm/slurm.conf)";
    } else if (!o.sbatch_args.empty()) {
      std::string args;
      for (const std::string& a : o.sbatch_args) args += " " + a;
      hint = "\n(the job had --sbatch-arg" + args + ")";
    }
    throw std::runtime_error("sbatch refused the job (exit " + std::to_string(r.exit_code) +
                             "): " + text + hint);
  }
  // --parsable: "JOBID" or "JOBID;CLUSTER" on the last line (warnings may come first).
  const std::string last = text.substr(text.find_last_of('\n') + 1);
  const std::string id = last.substr(0, last.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error("sbatch gave no job id: " + text);
  }
  return id;
}

// Prints a line per shard whose task ended and the total when it changes, until the job has
// left the queue. Returns false if squeue kept failing for 5 minutes.
bool FollowJob(const std::string& out, const Submission& sub, const std::string& job,
               const SlurmOptions& o) {
  RemoteProgress progress(sub.total());
  std::map<int, std::string> told;  // shard -> the last line printed about it
  std::string last_counts;
  auto last_print = Clock::now();
  auto last_ok = Clock::now();
  for (;;) {
    std::map<int, std::string> queue;
    try {
      queue = QueueStates(o, job, out);
      last_ok = Clock::now();
    } catch (const std::exception& e) {
      spdlog::warn("{}", e.what());
      if (Clock::now() - last_ok > std::chrono::minutes(5)) return false;
      std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_s));
      continue;
    }
    size_t done = 0;
    size_t failed = 0;
    int running = 0;
    int pending = 0;
    for (const ShardState& s : ReadShards(out, sub, queue)) {
      done += s.done;
      failed += s.failed;
      running += s.queue == "RUNNING" || s.queue == "COMPLETING";
      pending += !s.queue.empty() && s.queue != "RUNNING" && s.queue != "COMPLETING";
      if (!s.submitted || !s.queue.empty()) continue;  // still queued: said in the total
      const std::string line = DescribeShard(s, out);
      if (told[s.index] == line) continue;
      told[s.index] = line;
      (s.exit_code == 0 ? spdlog::info("{}", line) : spdlog::warn("{}", line));
    }
    // A line when a count changes, else once a minute (the ETA alone changes every time).
    const std::string line = progress.Line(done, failed, running, pending);
    const std::string counts = line.substr(0, line.find("; ETA"));
    if (counts != last_counts || Clock::now() - last_print > std::chrono::minutes(1)) {
      spdlog::info("job {}: {}", job, line);
      last_counts = counts;
      last_print = Clock::now();
    }
    if (queue.empty()) return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_s));
  }
}

// 0 if every run of `campaign` is complete in its shard's folder, else 1 with the shards to redo.
int Outcome(const Campaign& campaign, const std::string& out, const Submission& sub) {
  const std::vector<int> unfinished = UnfinishedShards(campaign, out, sub.shards());
  if (unfinished.empty()) {
    spdlog::info("every run of the {} shards is complete; bioforage report {} merges them",
                 sub.shards(), out);
    return kExitOk;
  }
  const auto shards = ReadShards(out, sub, {});
  for (int i : unfinished) spdlog::error("{}", DescribeShard(shards[static_cast<size_t>(i)], out));
  spdlog::error(
      "{} of {} shards unfinished; submit the same command again to redo only their "
      "unfinished runs",
      unfinished.size(), sub.shards());
  return kExitFailure;
}

}  // namespace

int SubmitSlurmCampaign(const Campaign& campaign, const RunnerOptions& r, const SlurmOptions& o) {
  std::error_code ec;
  fs::create_directories(SlurmDir(r.out_dir), ec);
  if (ec) throw std::runtime_error("cannot create " + SlurmDir(r.out_dir).string());
  Submission sub = PrepareSubmission(campaign, r, o);
  if (const std::string job = sub.last_job(); !job.empty()) {
    if (!QueueStates(o, job, r.out_dir).empty()) {
      spdlog::error(
          "job {} of {} is still queued or running; follow it with bioforage campaign "
          "--slurm --status {}",
          job, r.out_dir, r.out_dir);
      return kExitFailure;
    }
  }
  WriteFileAtomically((fs::path(r.out_dir) / "campaign.textproto").string(),
                      ReadFileOrThrow(r.spec_path));
  BatchScriptInput in;
  in.job_name = "bioforage-" + (campaign.spec.name().empty() ? "campaign" : campaign.spec.name());
  in.exe = r.exe;
  in.spec = sub.doc["spec"];
  in.out_dir = fs::absolute(r.out_dir).string();
  in.shards = o.shards;
  in.jobs = r.jobs;
  in.first_domain = r.first_domain;
  in.partition = o.partition;
  in.time = o.time;
  WriteFileAtomically((SlurmDir(r.out_dir) / "job.sh").string(), BatchScript(in));
  std::vector<size_t> complete;
  const std::vector<int> todo = UnfinishedShards(campaign, r.out_dir, o.shards, &complete);
  if (todo.empty()) {
    WriteFileAtomically(SubmissionPath(r.out_dir).string(), sub.doc.dump(2) + "\n");
    spdlog::info("every run of {} is complete in {}: nothing to submit", campaign.runs.size(),
                 r.out_dir);
    return kExitOk;
  }
  for (int i : todo) fs::remove(ExitPath(r.out_dir, i), ec);  // from an earlier submission
  const double submitted_at = NowUnix();
  const std::string job = Sbatch(o, r.out_dir, todo);
  sub.doc["submissions"].push_back({{"job_id", job},
                                    {"shards", todo},
                                    {"array", ArrayRange(todo)},
                                    {"complete", complete},
                                    {"unix_s", submitted_at}});
  WriteFileAtomically(SubmissionPath(r.out_dir).string(), sub.doc.dump(2) + "\n");
  spdlog::info(
      "submitted job {}: {} of {} shards ({} runs in all, --jobs {} each), logs {}/shard-"
      "I.log",
      job, todo.size(), o.shards, campaign.runs.size(), r.jobs, SlurmDir(r.out_dir).string());
  if (!o.wait) {
    spdlog::info("follow it with: bioforage campaign --slurm --status {}", r.out_dir);
    return kExitOk;
  }
  if (!FollowJob(r.out_dir, sub, job, o)) {
    spdlog::error(
        "lost touch with Slurm; the job may still run: bioforage campaign --slurm "
        "--status {}",
        r.out_dir);
    return kExitFailure;
  }
  return Outcome(campaign, r.out_dir, sub);
}

int SlurmStatus(const std::string& out, const SlurmOptions& o) {
  const auto sub = ReadSubmission(out);
  if (!sub) {
    throw UsageError("--status " + out + ": not a Slurm campaign folder (no " +
                     SubmissionPath(out).string() + ")");
  }
  std::map<int, std::string> queue;
  std::string queue_note;
  if (const std::string job = sub->last_job(); !job.empty()) {
    try {
      queue = QueueStates(o, job, out);
    } catch (const std::exception& e) {
      queue_note = " (the queue is unknown: " + std::string(e.what()) + ")";
    }
  }
  size_t done = 0;
  size_t failed = 0;
  for (const ShardState& s : ReadShards(out, *sub, queue)) {
    std::printf("%s\n", DescribeShard(s, out).c_str());
    done += s.done;
    failed += s.failed;
  }
  std::printf("job %s: %zu/%zu runs done, %zu failed, %zu of %d shards queued%s\n",
              sub->last_job().c_str(), done, sub->total(), failed, queue.size(), sub->shards(),
              queue_note.c_str());
  std::fflush(stdout);
  return done == sub->total() ? kExitOk : kExitFailure;
}

}  // namespace bioforage::campaign
