// The pure half of app/campaign/slurm.h: the batch script, the folder layout, shard states in
// words. The half that talks to Slurm is slurm_job.cc.
#include "app/campaign/slurm.h"

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>

#include "app/runs/format.h"

namespace bioforage::campaign {

namespace fs = std::filesystem;

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string ArrayRange(const std::vector<int>& indices) {
  const std::set<int> sorted(indices.begin(), indices.end());
  std::string out;
  for (auto it = sorted.begin(); it != sorted.end();) {
    const int lo = *it;
    int hi = lo;
    for (++it; it != sorted.end() && *it == hi + 1; ++it) hi = *it;
    if (!out.empty()) out += ",";
    out += std::to_string(lo);
    if (hi > lo) out += "-" + std::to_string(hi);
  }
  return out;
}

bool IsSlurmTime(const std::string& text) {
  static const std::regex kTime(R"(\d+(:\d+){0,2}|\d+-\d+(:\d+){0,2})");
  return std::regex_match(text, kTime);
}

std::string ShardDir(const std::string& out_dir, int shard) {
  return (fs::path(out_dir) / "shards" / std::to_string(shard)).string();
}

std::string ShardLog(const std::string& out_dir, int shard) {
  return (fs::path(out_dir) / "slurm" / ("shard-" + std::to_string(shard) + ".log")).string();
}

std::string BatchScript(const BatchScriptInput& in) {
  // Domains first_domain .. 232 in blocks of `jobs`: task I takes block I % blocks, so the tasks
  // of one array that share a node never share a domain (for up to `blocks` tasks a node).
  const int span =
      std::max(1, (kMaxDomain + 1 - in.first_domain) / std::max(1, in.jobs)) * std::max(1, in.jobs);
  const std::string out = in.out_dir;
  const std::string slurm = (fs::path(out) / "slurm").string();
  std::string s;
  s += "#!/bin/sh\n";
  s += "# Written by `bioforage campaign SPEC --slurm`: one array task a shard. Task I runs\n";
  s += "# `bioforage campaign SPEC --shard I/" + std::to_string(in.shards) +
       "` into OUT/shards/I (complete runs are kept, so a\n";
  s += "# resubmitted task redoes only its unfinished runs) and writes its exit code to\n";
  s += "# OUT/slurm/shard-I.exit. Resubmit some shards by hand: sbatch --array=1,3 " +
       (fs::path(slurm) / "job.sh").string() + "\n";
  s += "#SBATCH --job-name=" + in.job_name + "\n";
  s += "#SBATCH --array=0-" + std::to_string(in.shards - 1) + "\n";
  s += "#SBATCH --output=" + slurm + "/shard-%a.log\n";
  s += "#SBATCH --open-mode=append\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(in.jobs) + "\n";
  if (!in.partition.empty()) s += "#SBATCH --partition=" + in.partition + "\n";
  if (!in.time.empty()) s += "#SBATCH --time=" + in.time + "\n";
  s += "i=${SLURM_ARRAY_TASK_ID:?run this script with sbatch (a job array)}\n";
  s += "first=$((" + std::to_string(in.first_domain) + " + (i * " + std::to_string(in.jobs) +
       ") % " + std::to_string(span) + "))\n";
  s += "echo \"bioforage shard $i/" + std::to_string(in.shards) +
       ": job ${SLURM_ARRAY_JOB_ID}_$i on $(hostname), DDS domains from $first, $(date)\"\n";
  s += ShellQuote(in.exe) + " campaign " + ShellQuote(in.spec) + " --shard \"$i/" +
       std::to_string(in.shards) + "\" --out " + ShellQuote(out) + "/shards/\"$i\" --jobs " +
       std::to_string(in.jobs) + " --first-domain \"$first\"\n";
  s += "rc=$?\n";
  s += "exit_file=" + ShellQuote(slurm) + "/shard-\"$i\".exit\n";
  s += "echo \"$rc\" > \"$exit_file.tmp\" && mv -f \"$exit_file.tmp\" \"$exit_file\"\n";
  s += "exit \"$rc\"\n";
  return s;
}

std::string DescribeShard(const ShardState& s, const std::string& out_dir) {
  std::string line = "shard " + std::to_string(s.index) + ": " + std::to_string(s.done) + "/" +
                     std::to_string(s.runs) + " runs done";
  if (s.failed > 0) line += ", " + std::to_string(s.failed) + " failed";
  const std::string log = ShardLog(out_dir, s.index);
  if (!s.queue.empty()) return line + ", " + s.queue;
  if (s.exit_code == 0) return line + ", finished (exit 0)";
  if (s.exit_code > 0) {
    return line + ", failed (exit " + std::to_string(s.exit_code) + "); see " + log;
  }
  if (s.done == s.runs) return line;
  if (s.submitted) {
    return line + ", ended without finishing (cancelled, pre-empted, out of time or a node " +
           "failure); see " + log;
  }
  return line + ", not submitted";
}

}  // namespace bioforage::campaign
