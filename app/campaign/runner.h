// The campaign runner: every run of a campaign (or of one shard) not yet complete in OUT_DIR,
// J at a time, each as `bioforage run` in its own process group on its own DDS domain
// (first_domain .. first_domain + J - 1, each held by its process/domain_lock.h lock), with the
// progress on stderr and OUT_DIR/runs.csv rewritten at every change. SIGINT or SIGTERM stops the
// running runs (a second one, or 30 s, kills them) and exits 130; a new session resumes.
#ifndef BIOFORAGE_APP_CAMPAIGN_RUNNER_H_
#define BIOFORAGE_APP_CAMPAIGN_RUNNER_H_

#include <string>

#include "app/campaign/spec.h"
#include "app/runs/runs.h"

namespace bioforage::campaign {

struct RunnerOptions {
  std::string spec_path;  // copied to OUT_DIR/campaign.textproto
  std::string out_dir;
  int jobs = 1;
  Shard shard;
  int first_domain = 0;
  std::string exe;                // the bioforage binary: `exe run --config ... --out ...`
  double dir_lock_wait_s = 60.0;  // for another campaign's processes to leave OUT_DIR
  double domain_lock_wait_s = 2.0;
  // Only say what would run (runs and Rw, those already complete in OUT_DIR) and exit 0: no
  // lock taken, nothing written or started.
  bool dry_run = false;
};

// Exit: 0 every run succeeded (ok or max_sim_time), 1 some failed or the folder or a domain is
// in use, 130 stopped by SIGINT or SIGTERM.
int RunCampaign(const Campaign& campaign, const RunnerOptions& options);

// The campaign folder's lock, DomainLock::LockPath(FolderLockPrefix(dir), 0): held by the
// campaign and inherited by every process of its runs, so a second campaign in DIR waits until
// the first one's processes are all gone. (The domains' locks: DomainLock::kRunPrefix.)
std::string FolderLockPrefix(const std::string& out_dir);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_RUNNER_H_
