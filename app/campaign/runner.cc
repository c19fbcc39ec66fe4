#include "app/campaign/runner.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/campaign/progress.h"
#include "app/campaign/run_state.h"
#include "app/campaign/runs_csv.h"
#include "app/runs/format.h"
#include "app/runs/records.h"
#include "core/config.h"
#include "core/exit_codes.h"
#include "core/util/atomic_file.h"
#include "process/child.h"
#include "process/domain_lock.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using metrics::RunStatus;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_stop_count = 0;

void OnStopSignal(int sig) {
  g_stop_signal = sig;
  g_stop_count = g_stop_count + 1;
}

// SIGINT/SIGTERM set a flag for the life of the object (the old handlers come back after): the
// runner stops its runs, and a second signal kills them. Unlike process/signals.h this is scoped,
// because tests run campaigns in-process.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    g_stop_count = 0;
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: sleeps end early
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

bool Stopped() { return g_stop_signal != 0; }

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Slot {
  Child child;     // the run's `bioforage run`, valid while the slot is taken
  size_t row = 0;  // index into rows
  Clock::time_point started;
};

// The run's variant and fault (Spec.variant, Spec.fault) beside its record, for the report.
void WriteRunAxes(const campaign::Run& run, const std::string& path) {
  nlohmann::ordered_json j;
  j["id"] = run.id;
  j["variant"] = run.variant;
  j["controller"] = run.controller;
  j["fault"] = run.fault_name;
  j["faults"] = run.faults;
  WriteFileAtomically(path, j.dump(2) + "\n");
}

// Fills a row's measures from the run's record, if there is one.
void LoadRowRecord(const std::string& run_dir, RunRow* row) {
  try {
    const RunRecord rec = ReadRunRecord((fs::path(run_dir) / "run.pb").string());
    row->metrics = AnalyseRun(rec);
    row->has_metrics = true;
    row->stalled = rec.end_status == metrics::RunStatus::kStalled;
    if (row->domain < 0 && rec.domain >= 0) row->domain = rec.domain;  // from an earlier session
    if (row->wall_time_s <= 0 && rec.wall_time_s > 0) row->wall_time_s = rec.wall_time_s;
  } catch (const std::exception&) {
    row->has_metrics = false;
  }
}

class Runner {
 public:
  Runner(const Campaign& campaign, const RunnerOptions& options)
      : campaign_(campaign), o_(options), progress_(0, options.jobs) {}
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  int Run() {
    if (o_.dry_run) return DryRun();
    if (const int rc = TakeLocks(); rc != kExitOk) return rc;
    WriteFileAtomically((fs::path(o_.out_dir) / "campaign.textproto").string(),
                        ReadFileOrThrow(o_.spec_path));
    LoadRows();
    WriteRunsCsv(o_.out_dir, rows_);
    progress_ = Progress(rows_.size(), o_.jobs);
    progress_.set_done(already_);
    slots_.resize(static_cast<size_t>(o_.jobs));
    Loop();
    if (Stopped()) return Stop();
    progress_.End();
    int ok = 0;
    int failed = 0;
    for (const RunRow& row : rows_) (metrics::IsSuccess(row.status) ? ok : failed)++;
    spdlog::info("{} ok, {} failed; {}", ok, failed, (fs::path(o_.out_dir) / "runs.csv").string());
    return any_failed_ || failed > 0 ? kExitFailure : kExitOk;
  }

 private:
  fs::path RunDir(const std::string& id) const { return fs::path(o_.out_dir) / "runs" / id; }

  // The folder's lock (another campaign, or the processes of a stopped one) and the domains'.
  int TakeLocks() {
    DomainLockOptions folder;
    folder.prefix = FolderLockPrefix(o_.out_dir);
    dir_lock_ = DomainLock::TryTake(0, 1, folder);
    if (!dir_lock_) {
      spdlog::warn(
          "{} is locked by another campaign or by the processes of a stopped one; "
          "waiting up to {:.0f} s",
          o_.out_dir, o_.dir_lock_wait_s);
      folder.wait_s = o_.dir_lock_wait_s;
      folder.stop = Stopped;
      dir_lock_ = DomainLock::TryTake(0, 1, folder);
    }
    if (!dir_lock_) {
      if (Stopped()) return kExitSigint;
      spdlog::error("{} is in use by another campaign", o_.out_dir);
      return kExitFailure;
    }
    int taken = -1;
    DomainLockOptions domains;
    domains.prefix = DomainLock::kRunPrefix;
    domains.wait_s = o_.domain_lock_wait_s;
    domains.stop = Stopped;
    domain_locks_ = DomainLock::TryTake(o_.first_domain, o_.jobs, domains, &taken);
    if (!domain_locks_) {
      if (Stopped()) return kExitSigint;
      spdlog::error(
          "DDS domain {} is in use by another bioforage process on this host ({}); "
          "choose other domains with --first-domain or first_domain",
          taken, DomainLock::LockPath(DomainLock::kRunPrefix, taken));
      return kExitFailure;
    }
    return kExitOk;
  }

  int DryRun() {
    LoadRows();
    long long all_rw = 0;
    long long to_run_rw = 0;
    for (const RunRow& row : rows_) all_rw += row.run->cycles;
    for (size_t i : pending_) to_run_rw += rows_[i].run->cycles;
    spdlog::info("dry run: {} runs of {} Rw in all; {} runs of {} Rw to run; nothing started",
                 rows_.size(), all_rw, pending_.size(), to_run_rw);
    return kExitOk;
  }

  // Spec.compact_records: a complete run's record without its poses and retrievals (a failure
  // to rewrite it leaves the full record, which reads the same).
  void CompactIfAsked(const std::string& run_dir) const {
    if (!campaign_.spec.compact_records()) return;
    try {
      CompactRecord((fs::path(run_dir) / "run.pb").string());
    } catch (const std::exception& e) {
      spdlog::warn("{}", e.what());
    }
  }

  // One row per run of the shard: complete ones keep what an earlier session measured.
  void LoadRows() {
    const std::vector<size_t> indices = ShardIndices(campaign_.runs.size(), o_.shard);
    const auto earlier = ReadRunsCsv((fs::path(o_.out_dir) / "runs.csv").string());
    for (size_t idx : indices) {
      RunRow row;
      row.run = &campaign_.runs[idx];
      const std::string run_dir = RunDir(row.run->id).string();
      if (CheckRun(run_dir, *row.run) == RunState::kComplete) {
        row.status = RunStatus::kOk;
        if (const auto it = earlier.find(row.run->id); it != earlier.end()) {
          row.domain = static_cast<int>(CsvNumber(it->second, "domain", -1));
          row.wall_time_s = CsvNumber(it->second, "wall_time_s", 0);
          row.exit_code = static_cast<int>(CsvNumber(it->second, "exit_code", -1));
          row.start_unix_s = CsvNumber(it->second, "start_unix_s", 0);
          row.end_unix_s = CsvNumber(it->second, "end_unix_s", 0);
        }
        CompactIfAsked(run_dir);
        LoadRowRecord(run_dir, &row);
        if (row.has_metrics && row.metrics.cycles < row.run->cycles) {
          row.status = row.stalled ? RunStatus::kStalled : RunStatus::kMaxSimTime;
        }
        ++already_;
      } else {
        pending_.push_back(rows_.size());
      }
      rows_.push_back(std::move(row));
    }
    const std::string shard = o_.shard.count > 1
                                  ? " (shard " + std::to_string(o_.shard.index) + "/" +
                                        std::to_string(o_.shard.count) + " of " +
                                        std::to_string(campaign_.runs.size()) + ")"
                                  : "";
    spdlog::info(
        "{}: {} runs{}, {} already complete, {} to run, {} at a time on DDS domains "
        "{}..{}, into {}",
        campaign_.spec.name().empty() ? o_.spec_path : campaign_.spec.name(), rows_.size(), shard,
        already_, pending_.size(), o_.jobs, o_.first_domain, o_.first_domain + o_.jobs - 1,
        o_.out_dir);
  }

  void SaveCsv() {
    try {
      WriteRunsCsv(o_.out_dir, rows_);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }

  void FailToStart(RunRow& row, const std::string& why) {
    row.status = RunStatus::kFailed;
    any_failed_ = true;
    progress_.Finished(row.run->id + " failed: " + why, false, 0.0);
  }

  void Start(size_t slot_index, size_t row_index) {
    RunRow& row = rows_[row_index];
    const campaign::Run& run = *row.run;
    const fs::path run_dir = RunDir(run.id);
    std::error_code err;
    fs::remove_all(run_dir, err);  // a partial run is redone from scratch
    fs::create_directories(run_dir, err);
    row.domain = o_.first_domain + static_cast<int>(slot_index);
    row.start_unix_s = NowUnix();
    row.has_metrics = false;
    const std::string input = (run_dir / "input.textproto").string();
    Slot& slot = slots_[slot_index];
    ChildOptions options;
    options.log = (run_dir / "launcher.log").string();
    options.truncate_log = true;
    options.die_with_parent = true;  // the campaign died (even by SIGKILL): stop the run
    try {
      WriteFileAtomically(input, "# Run " + run.id + " of campaign " + campaign_.spec_file +
                                     " (arena " + run.arena_file + ")\n" +
                                     ExperimentToText(run.experiment));
      std::vector<std::string> args = {
          o_.exe,           "run",     "--config",     input, "--out",
          run_dir.string(), "--quiet", "--no-pictures"};  // the campaign's report
      if (campaign_.spec.executor() == "inproc") {
        args.insert(args.end(), {"--executor", "inproc"});
      } else {
        args.insert(args.end(), {"--domain", std::to_string(row.domain)});
      }
      if (!run.faults.empty()) {
        args.push_back("--faults");
        args.push_back(run.faults);
      }
      WriteRunAxes(run, (run_dir / "axes.json").string());
      slot.child = Child::Spawn(args, options);
    } catch (const std::exception& e) {
      FailToStart(row, e.what());
      return;
    }
    slot.row = row_index;
    slot.started = Clock::now();
    row.status = RunStatus::kRunning;
    ++running_;
    progress_.set_running(running_);
  }

  void Finish(Slot& slot) {
    RunRow& row = rows_[slot.row];
    const double seconds = SecondsSince(slot.started);
    row.end_unix_s = NowUnix();
    row.exit_code = slot.child.exit_code();
    const std::string run_dir = RunDir(row.run->id).string();
    const RunState state = CheckRun(run_dir, *row.run);
    LoadRowRecord(run_dir, &row);
    row.wall_time_s = seconds;
    // `bioforage run` exits 3 when max_sim_time_s or the stall detector stopped the run: a
    // complete run too.
    const bool by_time =
        state == RunState::kComplete && row.has_metrics && row.metrics.cycles < row.run->cycles;
    const bool ok =
        state == RunState::kComplete &&
        (row.exit_code == kExitOk ||
         ((row.exit_code == kExitMaxSimTime || row.exit_code == kExitStalled) && by_time));
    const RunStatus early = row.stalled ? RunStatus::kStalled : RunStatus::kMaxSimTime;
    row.status = ok ? (by_time ? early : RunStatus::kOk) : RunStatus::kFailed;
    if (ok) CompactIfAsked(run_dir);
    if (!ok) any_failed_ = true;
    slot.child = Child();  // reaps it and whatever is left of its group
    --running_;
    progress_.set_running(running_);
    std::string line = row.run->id + " " + metrics::RunStatusName(row.status) + " in " +
                       FormatDuration(seconds) + " (domain " + std::to_string(row.domain) +
                       ", cycles " + (row.has_metrics ? std::to_string(row.metrics.cycles) : "0") +
                       "/" + std::to_string(row.run->cycles);
    if (!ok) {
      line += ", exit " + std::to_string(row.exit_code) + "; see " + run_dir + "/launcher.log";
    }
    progress_.Finished(line + ")", ok, seconds);
    SaveCsv();
  }

  // The running children (for WaitForAny).
  std::vector<Child*> Running() {
    std::vector<Child*> out;
    for (Slot& slot : slots_) {
      if (slot.child.valid()) out.push_back(&slot.child);
    }
    return out;
  }

  void Loop() {
    while ((!pending_.empty() || running_ > 0) && !Stopped()) {
      bool changed = false;
      for (size_t s = 0; s < slots_.size() && !pending_.empty() && !Stopped(); ++s) {
        if (slots_[s].child.valid()) continue;
        const size_t row_index = pending_.front();
        pending_.pop_front();
        Start(s, row_index);
        changed = true;
      }
      if (changed) SaveCsv();
      // Until a run ends, a signal arrives or the progress bar is due.
      if (const auto children = Running(); !children.empty()) {
        WaitForAny(children, std::chrono::milliseconds(250));
      }
      double elapsed = 0.0;
      for (Slot& slot : slots_) {
        if (!slot.child.valid()) continue;
        if (slot.child.Running()) {
          elapsed += SecondsSince(slot.started);
        } else {
          Finish(slot);
        }
      }
      progress_.set_running_elapsed(elapsed);
      progress_.Draw();
    }
  }

  // SIGTERM to every run's group, SIGKILL after 30 s or a second signal; rows interrupted.
  int Stop() {
    progress_.End();
    spdlog::warn("{}: stopping {} running run(s)", strsignal(g_stop_signal), running_);
    for (Child* child : Running()) child->Signal(SIGTERM);
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    const int count_at_stop = g_stop_count;
    while (running_ > 0) {
      WaitForAny(Running(), std::chrono::milliseconds(100));
      for (Slot& slot : slots_) {
        if (!slot.child.valid() || slot.child.Running()) continue;
        RunRow& row = rows_[slot.row];
        row.status = RunStatus::kInterrupted;
        row.exit_code = slot.child.exit_code();
        row.end_unix_s = NowUnix();
        row.wall_time_s = SecondsSince(slot.started);
        slot.child = Child();
        --running_;
      }
      if (running_ > 0 && (Clock::now() > deadline || g_stop_count > count_at_stop)) {
        for (Child* child : Running()) child->Signal(SIGKILL);  // too slow, or a second Ctrl-C
      }
    }
    SaveCsv();
    spdlog::warn("interrupted; run it again to resume");
    return kExitSigint;  // 130 for SIGTERM too: the campaign was stopped, not killed
  }

  const Campaign& campaign_;
  const RunnerOptions& o_;
  StopSignals signals_;
  std::optional<DomainLock> dir_lock_;      // held (and inherited by the runs) until the end
  std::optional<DomainLock> domain_locks_;  // first_domain .. first_domain + jobs - 1
  std::vector<RunRow> rows_;
  std::deque<size_t> pending_;  // indices into rows_
  std::vector<Slot> slots_;
  Progress progress_;
  size_t already_ = 0;
  int running_ = 0;
  bool any_failed_ = false;
};

}  // namespace

std::string FolderLockPrefix(const std::string& out_dir) {
  return (fs::path(out_dir) / ".campaign-").string();
}

int RunCampaign(const Campaign& campaign, const RunnerOptions& options) {
  std::error_code ec;
  if (!options.dry_run) fs::create_directories(fs::path(options.out_dir) / "runs", ec);
  if (ec) {
    spdlog::error("cannot create {}/runs: {}", options.out_dir, ec.message());
    return kExitFailure;
  }
  Runner runner(campaign, options);
  return runner.Run();
}

}  // namespace bioforage::campaign
