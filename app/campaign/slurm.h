// Campaigns on a Slurm cluster: `bioforage campaign SPEC --slurm --shards N --out OUT` writes a
// batch script (a job array, one task a shard), submits it with sbatch and follows it with
// squeue; `--slurm --status OUT` shows where it stands; `bioforage report OUT` merges the shards.
// The folder it writes (docs/deploy.md "Clusters"):
//
//   OUT/campaign.textproto       the spec, as submitted
//   OUT/slurm/job.sh             the batch script (sbatch --array=1,3 OUT/slurm/job.sh by hand)
//   OUT/slurm/submission.json    shards, runs per shard, the job ids submitted
//   OUT/slurm/shard-I.log        task I's output (sbatch --output)
//   OUT/slurm/shard-I.exit       task I's exit code, written when its shard's campaign ends
//   OUT/shards/I/                shard I: a campaign folder (runs/, runs.csv) of the runs with
//                                index % N == I (bioforage campaign SPEC --shard I/N)
//
// A task only runs `bioforage campaign --shard`, which keeps the complete runs of its folder, so
// submitting again (the same command) redoes only the unfinished runs, and only the shards that
// have some.
#ifndef BIOFORAGE_APP_CAMPAIGN_SLURM_H_
#define BIOFORAGE_APP_CAMPAIGN_SLURM_H_

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "app/campaign/runner.h"
#include "app/campaign/spec.h"

namespace bioforage::campaign {

struct SlurmOptions {
  int shards = 2;
  std::string partition;                 // "": the cluster's default partition
  std::string time;                      // "": the partition's default time limit
  std::vector<std::string> sbatch_args;  // passed to sbatch before the script
  bool wait = true;                      // follow the job until every task has left the queue
  double poll_s = 3.0;                   // how often squeue is asked while waiting
  std::string sbatch = "sbatch";         // the Slurm client programs (names in PATH, or paths)
  std::string squeue = "squeue";
};

// What the batch script needs; every path absolute.
struct BatchScriptInput {
  std::string job_name;
  std::string exe;      // the bioforage binary
  std::string spec;     // the spec (arenas are found beside it)
  std::string out_dir;  // OUT
  int shards = 1;
  int jobs = 1;          // runs at a time in each task (--jobs), and its --cpus-per-task
  int first_domain = 0;  // task I uses first_domain + (I * jobs) % span, span fitting in 0..232
  std::string partition;
  std::string time;
};
// The text of OUT/slurm/job.sh (a POSIX sh script with #SBATCH lines for the whole array).
std::string BatchScript(const BatchScriptInput& input);
// "0-3,5,7-8" for {0,1,2,3,5,7,8} (sorted, distinct).
std::string ArrayRange(const std::vector<int>& indices);
// True for Slurm's time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S (digits).
bool IsSlurmTime(const std::string& text);
// 'text' quoted for sh.
std::string ShellQuote(const std::string& text);

std::string ShardDir(const std::string& out_dir, int shard);  // OUT/shards/I
std::string ShardLog(const std::string& out_dir, int shard);  // OUT/slurm/shard-I.log

// Where one shard stands, from its folder, its exit file and the queue.
struct ShardState {
  int index = 0;
  size_t runs = 0;         // runs of the shard
  size_t done = 0;         // complete (ok, max_sim_time or stable in its runs.csv)
  size_t failed = 0;       // failed in its runs.csv
  std::string queue;       // its task's state in squeue (PENDING, RUNNING, ...); "" if not queued
  int exit_code = -1;      // from OUT/slurm/shard-I.exit; -1 if the task has not written it
  bool submitted = false;  // a task of the last submission
};
// "shard 1: 3/4 runs done, RUNNING" or "... failed (exit 1); see OUT/slurm/shard-1.log".
std::string DescribeShard(const ShardState& s, const std::string& out_dir);

// Submits `campaign` (spec, exe, jobs, first domain from `runner`) as a job array into
// runner.out_dir and, with options.wait, follows it until every task has left the queue.
// Returns 0 when every run of the campaign is complete (also: nothing left to submit), 1 when
// some are not (the message lists the shards and their logs), 2 for bad input (--shards that
// differ from the folder's, --partition or --time that sbatch refuses).
int SubmitSlurmCampaign(const Campaign& campaign, const RunnerOptions& runner,
                        const SlurmOptions& options);

// `--slurm --status OUT`: one line per shard and a total on stdout. Returns 0 if every run is
// complete, 1 if not (queued, running or unfinished), 2 if OUT is not a Slurm campaign folder.
int SlurmStatus(const std::string& out_dir, const SlurmOptions& options);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_SLURM_H_
