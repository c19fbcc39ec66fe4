#include "app/campaign/command.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <stdexcept>

#include "app/campaign/runner.h"
#include "app/campaign/slurm.h"
#include "app/campaign/spec.h"
#include "app/report/report.h"
#include "app/report/report_command.h"
#include "core/config.h"
#include "core/metrics.h"
#include "process/flags.h"

namespace bioforage::campaign {
namespace {

// --slurm and the flags that go with it (app/campaign/slurm.h).
struct SlurmFlags {
  bool slurm = false;
  std::string status;
  bool no_wait = false;
  SlurmOptions options;
};

void AddSlurmFlags(flags::App& app, SlurmFlags* f) {
  app.add_flag("--slurm", f->slurm,
               "Submit the campaign to Slurm as a job array (one task a shard, each running "
               "`bioforage campaign --shard I/N` into DIR/shards/I) and follow it; submitting "
               "again redoes only the unfinished runs");
  app.add_option("--shards", f->options.shards, "With --slurm: the number of shards (array tasks)")
      ->type_name("N")
      ->check(flags::PositiveNumber)
      ->capture_default_str();
  app.add_option("--partition", f->options.partition, "With --slurm: the Slurm partition")
      ->type_name("P")
      ->default_str("the cluster's default");
  app.add_option("--time", f->options.time,
                 "With --slurm: each task's time limit (Slurm's M, H:M:S or D-H:M:S)")
      ->type_name("T")
      ->default_str("the partition's default");
  app.add_option("--sbatch-arg", f->options.sbatch_args,
                 "With --slurm: an extra sbatch option, e.g. --sbatch-arg=--mem=4G (repeatable)")
      ->type_name("ARG")
      ->allow_extra_args(false);
  app.add_flag("--no-wait", f->no_wait, "With --slurm: return once the job is submitted");
  app.add_option("--status", f->status,
                 "With --slurm: show where the Slurm campaign in DIR stands (SPEC and --out "
                 "not needed); exit 0 if every run is complete, else 1")
      ->type_name("DIR");
}

// The checks of the Slurm flags CLI11 cannot make.
void CheckSlurmFlags(const flags::App& app, const SlurmFlags& f, size_t runs, bool report) {
  if (!f.slurm) {
    for (const char* flag :
         {"--shards", "--partition", "--time", "--sbatch-arg", "--no-wait", "--status"}) {
      if (app.count(flag) > 0) throw UsageError(std::string(flag) + " needs --slurm");
    }
    return;
  }
  if (static_cast<size_t>(f.options.shards) > runs) {
    throw UsageError("--shards " + std::to_string(f.options.shards) + ": more than the " +
                     std::to_string(runs) + " runs of the campaign");
  }
  if (!f.options.time.empty() && !IsSlurmTime(f.options.time)) {
    throw UsageError("--time " + f.options.time +
                     ": not a Slurm time limit (M, M:S, H:M:S, D-H, D-H:M or D-H:M:S)");
  }
  if (report && f.no_wait) throw UsageError("--report needs the campaign to end: drop --no-wait");
}

}  // namespace

int CampaignCommand(int argc, char** argv, const CommandEnv& env) {
  flags::App app(
      "Runs every combination of SPEC (arenas x robots x sequences x alphas x seeds), J at a "
      "time, each as `bioforage run` on its own DDS domain (first_domain .. first_domain + J - 1). "
      "DIR/runs/<id>/ holds each run; DIR/runs.csv lists them. Runs already complete in DIR are "
      "skipped, so a stopped campaign resumes. With --slurm, a Slurm job array runs the shards "
      "into DIR/shards/I (bioforage report DIR merges them). Arenas named in SPEC are found "
      "beside SPEC, then in DATA_DIR/arenas (" +
          env.data_dir +
          "). Exit: 0 all runs succeeded, 1 some failed, 2 "
          "bad input, 130 interrupted (SIGINT or SIGTERM).",
      "bioforage campaign");
  CommonFlags common;
  AddCommonFlags(app, "bioforage campaign", &common);
  RunnerOptions o;
  o.exe = env.exe;
  std::string shard = "0/1";
  int first_domain = -1;
  bool report = false;
  std::string python = env.python;
  SlurmFlags slurm;
  int cycles = 0;
  app.add_option("spec", o.spec_path, "The campaign spec (core/proto/campaign.proto, text)")
      ->type_name("SPEC");
  app.add_option("--out", o.out_dir, "The campaign folder (created; resumed if it exists)")
      ->type_name("DIR");
  app.add_option("-j,--jobs", o.jobs,
                 "Runs at a time (one DDS domain each; with --slurm, in "
                 "each task)")
      ->type_name("J")
      ->check(flags::PositiveNumber)
      ->capture_default_str();
  app.add_option("--shard", shard, "Run only the runs with index % n == i, 0 <= i < n")
      ->type_name("i/n")
      ->capture_default_str();
  app.add_option("--first-domain", first_domain, "The first DDS domain id, 0..232")
      ->type_name("D")
      ->check(flags::Range(0, kMaxDomain))
      ->default_str("the spec's first_domain");
  app.add_flag("--report", report,
               "Write DIR/report.md (bioforage report DIR) when every run "
               "succeeded");
  app.add_option("--cycles", cycles,
                 "Rw cycles of every run instead of the spec's, to try a spec small (such "
                 "records are redone when the folder is resumed at the spec's length)")
      ->type_name("N")
      ->check(flags::PositiveNumber)
      ->default_str("the spec's cycles");
  app.add_flag("--dry-run", o.dry_run,
               "Say how many runs and Rw the campaign has and how many of them are still to run "
               "in DIR, then exit 0 without starting any");
  AddPythonFlag(app, &python, env);
  AddSlurmFlags(app, &slurm);
  return RunNamedCommand(app, common, argc, argv, [&]() -> int {
    if (!slurm.status.empty()) {
      if (!slurm.slurm) CheckSlurmFlags(app, slurm, 0, false);  // exit 2: needs --slurm
      return SlurmStatus(slurm.status, slurm.options);
    }
    if (o.spec_path.empty()) throw UsageError("SPEC is required");
    if (o.out_dir.empty()) throw UsageError("--out is required");
    try {
      o.shard = ParseShard(shard);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    Campaign campaign = LoadCampaign(o.spec_path, env.data_dir);  // ConfigError: exit 2
    if (cycles > 0) OverrideCycles(cycles, &campaign);
    if (o.dry_run && (slurm.slurm || report))
      throw UsageError(
          "--dry-run starts nothing: drop "
          "--slurm and --report");
    CheckSlurmFlags(app, slurm, campaign.runs.size(), report);
    if (slurm.slurm && o.shard.count > 1)
      throw UsageError("--shard " + shard +
                       " with --slurm: "
                       "use --shards N");
    o.first_domain = first_domain >= 0 ? first_domain : campaign.spec.first_domain();
    if (o.first_domain + o.jobs - 1 > kMaxDomain) {
      throw UsageError("DDS domains " + std::to_string(o.first_domain) + ".." +
                       std::to_string(o.first_domain + o.jobs - 1) + " do not fit in 0.." +
                       std::to_string(kMaxDomain) + " (first_domain, --jobs)");
    }
    if (o.exe.empty() || ::access(o.exe.c_str(), X_OK) != 0) {
      spdlog::error("cannot run the bioforage binary \"{}\"", o.exe);
      return kExitFailure;
    }
    slurm.options.wait = !slurm.no_wait;
    const int rc =
        slurm.slurm ? SubmitSlurmCampaign(campaign, o, slurm.options) : RunCampaign(campaign, o);
    if (rc != kExitOk || !report) return rc;
    return MakeReport({o.out_dir}, o.out_dir, metrics::kSolutionWindow, python, env.data_dir);
  });
}

}  // namespace bioforage::campaign
