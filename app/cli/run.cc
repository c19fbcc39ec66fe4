// bioforage run: starts the world, the supervisor and one agent per robot as separate processes
// on one DDS domain, shows a live progress line, and stops everything cleanly on Ctrl-C. With
// --executor inproc it runs the same steps in this process instead (app/cli/inproc_run.h).
//
// Reads (as an observer only, app/cli/live_view.h): bioforage_TargetState, bioforage_Reward,
//   bioforage_TargetContact, bioforage_WorldState (with --view / --snapshot-every)
// Writes: nothing on DDS.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "agent/calibration_file.h"
#include "app/cli/closing_summary.h"
#include "app/cli/commands.h"
#include "app/cli/faults.h"
#include "app/cli/inproc_run.h"
#include "app/cli/live_view.h"
#include "app/cli/record_mcap.h"
#include "app/cli/run_flags.h"
#include "app/cli/run_parts.h"
#include "app/cli/supervision.h"
#include "core/config.h"
#include "core/controller_choice.h"
#include "core/util/atomic_file.h"
#include "core/util/clock.h"
#include "process/child.h"
#include "process/domain_lock.h"
#include "process/flags.h"
#include "process/network_flags.h"
#include "process/paths.h"
#include "process/security_flags.h"
#include "process/signals.h"
#include "transport/security.h"

namespace bioforage::cli {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// Domains `bioforage run` picks from when --domain is not given (tests use 150..229, campaigns
// their own first_domain).
constexpr int kFirstRunDomain = 1;
constexpr int kLastRunDomain = 99;

std::string DefaultOutDir(uint64_t seed) {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return "runs/" + std::string(buf) + "-seed" + std::to_string(seed);
}

class Launcher {
 public:
  Launcher(config::Experiment cfg, const RunFlags& flags)
      : cfg_(std::move(cfg)),
        flags_(flags),
        parts_(ResolveRunParts(flags.parts, cfg_.robots(), flags.domain_opt->count() > 0)) {}

  int Run() {
    if (flags_.executor == "inproc") return RunInproc();
    if (flags_.domain_opt->count() > 0) {
      domain_ = flags_.domain;
    } else {
      // Held (and inherited by the run's processes) until the run is over.
      lock_.emplace(DomainLock::TakeFree(kFirstRunDomain, kLastRunDomain));
      domain_ = lock_->first();
    }
    out_ = resuming() ? flags_.restart.resume
                      : (flags_.out.empty() ? DefaultOutDir(cfg_.seed()) : flags_.out);
    if (!resuming()) CreateOutputDir(out_, "--out");
    std::filesystem::create_directories(out_ + "/logs");
    const bool restarts = !flags_.restart.no_restart;
    if (restarts) crashes_.emplace(flags_.restart);
    // Restarting needs the executor's restart and the state each process saves for it.
    faults_ = FaultExecutor::FromFlags(flags_.faults, cfg_, out_, domain_, restarts || resuming());
    if (faults_) faults_->FitTiming(&cfg_);
    WriteRunConfig();
    CheckSecureCredentials();
    // The observer joins first so it sees every event of the run.
    observer_ =
        std::make_unique<Observer>(domain_, cfg_, flags_.view, out_, flags_.net, flags_.secure.dir);
    progress_ = observer_.get();
    follower_.emplace(parts_, flags_.net, domain_, cfg_.robots());
    StartProcesses();
    spdlog::info("{} robots, {} cycles, seed {}, domain {}, output in {}", cfg_.robots(),
                 cfg_.cycles(), cfg_.seed(), domain_, out_);
    follower_->LogStart();
    const double start = NowSeconds();
    const int result = FollowRun(start);
    if (interrupted_) return result;
    if (end_status_) {  // a process kept crashing, or refused its input: the others are stopped
      children_.StopAll(seconds(5));
      MarkRunEnded(out_, *end_status_, end_detail_);
      return result;
    }
    ShowProgress(start, true);
    // The supervisor is done: the world and the agents exit on their own; then make sure.
    if (faults_) faults_->ContinuePaused(children_);
    children_.WaitAll(seconds(10));
    children_.StopAll(seconds(5));
    return Conclude(result, NowSeconds() - start, parts_.supervisor);
  }

 private:
  // --executor inproc: the same steps in this process (app/cli/inproc_run.h).
  int RunInproc() {
    out_ = flags_.out.empty() ? DefaultOutDir(cfg_.seed()) : flags_.out;
    CreateOutputDir(out_, "--out");
    std::filesystem::create_directories(out_ + "/logs");
    WriteRunConfig();
    cfg_ = LoadConfigOrDefault(config_path_);  // as each process of a DDS run reads it
    InprocOptions options;
    options.realtime = flags_.realtime;
    options.agent_state = flags_.agent_state;
    options.stats = flags_.stats;
    options.view = flags_.view;
    InprocRun run(cfg_, out_, options);
    progress_ = &run.progress();
    spdlog::info("{} robots, {} cycles, seed {}, in this process (--executor inproc), output in {}",
                 cfg_.robots(), cfg_.cycles(), cfg_.seed(), out_);
    const double start = NowSeconds();
    const int result = run.Run([&] {
      if (StopRequested()) return false;
      ShowProgress(start, false);
      return true;
    });
    if (result < 0) {
      EndProgressLine();
      spdlog::warn("interrupted");
      return ExitCodeForSignal(StopSignal());
    }
    ShowProgress(start, true);
    if (result == kExitStalled || result == kExitMaxSimTime) {  // both 3: stall.json tells
      if (std::filesystem::exists(out_ + "/stall.json")) {
        WarnStalled();
      } else {
        WarnMaxSimTime();
      }
    }
    return Conclude(result, NowSeconds() - start, /*has_summary=*/true);
  }

  // OUT/config.textproto: the run's config with every default filled in; and whether the
  // progress line is drawn in place.
  void WriteRunConfig() {
    config_path_ = out_ + "/config.textproto";
    tty_ = isatty(1) && !flags_.quiet;
    if (resuming()) return;  // the run's own, as its processes read it before
    WriteFileAtomically(config_path_,
                        "# The config of this run, every default filled in (written by bioforage "
                        "run).\n" +
                            ExperimentToText(cfg_));
  }

  bool resuming() const { return flags_.restart.resume_opt->count() > 0; }

  // The run is over with `result`: its closing line, pictures and summary (when this host has
  // the supervisor's files).
  int Conclude(int result, double wall, bool has_summary) {
    if (result == kExitOk) {
      std::printf(
          "bioforage: %d Rw cycles in %.1f s wall, start-up included (%.0f ticks/s); results in "
          "%s (%s)\n",
          progress_->cycle(), wall, progress_->tick() / std::max(1e-9, wall), out_.c_str(),
          has_summary ? "summary.json, cycles.jsonl, events.csv, run.pb, logs/"
                      : "logs/, this host's part");
      std::fflush(stdout);
    }
    if (has_summary && (result == kExitOk || result == kExitMaxSimTime)) {  // kExitStalled is 3 too
      const RunPictures pictures =
          flags_.no_pictures ? RunPictures{{}, "--no-pictures"} : WriteRunPictures(out_);
      std::fputs(ClosingSummaryOf(out_, pictures).c_str(), stdout);
      std::fflush(stdout);
      if (flags_.mcap && !WriteMcap()) return kExitFailure;
    }
    return result;
  }

  // --mcap: OUT/run.mcap from OUT/run.pb; false (said why) if it cannot be written.
  bool WriteMcap() const {
    const std::string path = out_ + "/run.mcap";
    try {
      std::printf("bioforage: %s\n",
                  DescribeExport(path, ExportMcap(out_ + "/run.pb", path)).c_str());
      std::fflush(stdout);
      return true;
    } catch (const std::exception& e) {
      spdlog::error("--mcap: {}", e.what());
      return false;
    }
  }

  void WarnStalled() const {
    spdlog::warn(
        "{} after {} of {} cycles (see {}/stall.json)",
        nlohmann::json::parse(ReadFileOrThrow(out_ + "/stall.json")).value("message", "stalled"),
        progress_->cycle(), cfg_.cycles(), out_);
  }

  void WarnMaxSimTime() const {
    spdlog::warn("stopped at the max simulated time ({:.0f} s) after {} of {} cycles",
                 cfg_.max_sim_time_s(), progress_->cycle(), cfg_.cycles());
  }

  // With --secure: every process's credentials are there and signed by DIR's CA, before any
  // starts (a SecurityError, exit 2, names the file).
  void CheckSecureCredentials() const {
    if (!flags_.secure.enabled()) return;
    std::vector<std::string> names = {"observer", "world", "supervisor"};
    for (int r = 0; r < cfg_.robots(); ++r) names.push_back(dds::AgentIdentity(r));
    for (const std::string& n : names) dds::CheckCredentials(dds::FilesIn(flags_.secure.dir, n));
  }

  // Starts the process `name` ("world", "supervisor", "agent-N"); `restart`: it resumes what
  // the one before it saved (faults only).
  Child Spawn(const std::string& name, bool restart) {
    std::vector<std::string> args = {"", "--config", config_path_, "--domain",
                                     std::to_string(domain_)};
    std::string program;  // an agent's executable
    if (name == "world") {
      args[0] = "world";
      if (flags_.realtime) args.push_back("--realtime");
      if (faults_) args.insert(args.end(), {"--checkpoint", WorldCheckpointPath(out_)});
    } else if (name == "supervisor") {
      args[0] = "supervisor";
      args.insert(args.end(), {"--out", out_});
    } else {
      // The robot's controller's program (docs/controllers.md): `agent`, or one of the user's.
      args[0] = "agent";
      const std::string id = name.substr(name.find('-') + 1);
      program = AgentProgram(cfg_, std::stoi(id), ExecutableDir());
      args.insert(args.end(), {"--id", id, "--calibration", calibration_path_});
      // With faults, an agent saves its state at each Rw, so a restart resumes it.
      if (flags_.agent_state || faults_) {
        args.insert(args.end(), {"--state", AgentStatePath(out_, std::stoi(id))});
      }
    }
    const bool record = std::filesystem::exists(out_ + "/run.pb");
    if (restart && (args[0] == "world" || (args[0] == "supervisor" && record))) {
      args.push_back("--resume");
    }
    const std::vector<std::string> net = flags_.net.AsArgs();
    args.insert(args.end(), net.begin(), net.end());
    const std::vector<std::string> secure = SecureChildArgs(flags_.secure, name);
    args.insert(args.end(), secure.begin(), secure.end());
    if (flags_.stats) {
      std::filesystem::create_directories(out_ + "/stats");
      args.insert(args.end(), {"--stats", out_ + "/stats/" + name + ".json"});
    }
    args[0] = program.empty() ? ExecutableDir() + "/" + args[0] : program;
    ChildOptions options;
    options.log = out_ + "/logs/" + name + ".log";
    // A launcher killed outright (SIGKILL, a test's deadline) still stops its run.
    options.die_with_parent = true;
    return Child::Spawn(args, options);
  }

  // Resuming, every process resumes what the one before it saved.
  void StartProcesses() {
    for (int r : parts_.agents) {  // a user's controller program that is not there: exit 2
      const std::string program = AgentProgram(cfg_, r, ExecutableDir());
      if (access(program.c_str(), X_OK) != 0) {
        throw UsageError("robot " + std::to_string(r) + "'s controller program " + program +
                         " is not an executable (config controller.program; a bare name is "
                         "looked up beside bioforage)");
      }
    }
    const bool again = resuming();
    if (again) {
      const int cycles = RecordCycles(out_ + "/run.pb");
      spdlog::info("resuming the run in {} after Rw {}", out_, cycles);
      faults_->Note("resume", "launcher", cycles, -1, NowSeconds(), "--resume",
                    "the run's processes started again from what they saved");
    }
    if (parts_.world) children_.Add("world", Spawn("world", again));
    if (parts_.supervisor) children_.Add("supervisor", Spawn("supervisor", again));
    // Calibrated once here, while the world and the supervisor start, instead of in each agent.
    calibration_path_ = out_ + "/calibration.txt";
    if (!parts_.agents.empty()) agent::WriteCalibrationFile(cfg_, calibration_path_);
    for (int r : parts_.agents) {
      const std::string name = "agent-" + std::to_string(r);
      children_.Add(name, Spawn(name, again));
    }
    WriteProcessList(out_, children_);
  }

  // Follows the run until the supervisor ends it, a process fails or a stop signal arrives;
  // returns the launcher's exit code.
  int FollowRun(double start) {
    for (;;) {
      if (StopRequested()) {
        EndProgressLine();
        spdlog::warn("interrupted; stopping the processes");
        children_.StopAll(seconds(5));
        interrupted_ = true;
        return ExitCodeForSignal(StopSignal());
      }
      observer_->Poll(milliseconds(100));
      if (faults_) {
        faults_->Poll(children_, observer_->cycle(), observer_->tick(), NowSeconds(),
                      [&](const std::string& name) { return Spawn(name, true); });
      }
      RestartCrashed();
      follower_->PollWaiting(observer_->tick() > 0, NowSeconds());
      ShowProgress(start, false);
      for (int i; (i = children_.WaitAny(milliseconds(0))) >= 0;) {
        const int result = OnChildEnded(static_cast<size_t>(i));
        if (result >= 0) return result;
      }
    }
  }

  // Returns -1 while the run goes on; otherwise the launcher's exit code.
  int OnChildEnded(size_t i) {
    const std::string& name = children_.name(i);
    const int code = children_.at(i).exit_code();
    const std::string status = DescribeStatus(children_.at(i).status());
    if (faults_ && faults_->Expected(name)) return -1;  // a fault of the schedule
    if (crashes_ && CrashRestarts::IsCrash(children_.at(i).status())) {
      EndProgressLine();
      if (crashes_->OnCrash(*faults_, name, status, progress_->cycle(), progress_->tick(),
                            NowSeconds(), out_)) {
        return -1;  // started again after its back-off (RestartCrashed)
      }
      return EndRun(metrics::RunStatus::kCrashed, crashes_->Exhausted(name, status), kExitFailure);
    }
    if (code == kExitBadInput) {  // its credentials refused by DDS Security, a refused id, ...
      EndProgressLine();
      return EndRun(metrics::RunStatus::kFailed,
                    name + " refused to run (exit 2, bad input): " + LastErrorOf(name, out_),
                    kExitBadInput);
    }
    if (name == "supervisor") {
      if (code == kExitOk) return kExitOk;
      if (code == kExitWriteFailed) {  // summary.json's write_error names the file and errno
        return EndRun(metrics::RunStatus::kWriteFailed,
                      "the supervisor could not write: " + LastErrorOf(name, out_), kExitFailure);
      }
      EndProgressLine();
      if (code == kExitStalled && std::filesystem::exists(out_ + "/stall.json")) {
        WarnStalled();
        return kExitStalled;
      }
      if (code == kExitMaxSimTime) {
        WarnMaxSimTime();
        return kExitMaxSimTime;
      }
      spdlog::error("the supervisor failed ({}); see {}/logs/supervisor.log", status, out_);
      return kExitFailure;
    }
    if (name == "world") {
      if (code == kExitOk) return parts_.supervisor ? -1 : PartEnded(code);  // finished here
      EndProgressLine();
      spdlog::error("the world failed ({}); see {}/logs/world.log", status, out_);
      return kExitFailure;
    }
    if (code != kExitOk) {
      EndProgressLine();
      spdlog::warn("{} exited ({}); the run goes on without it", name, status);
    }
    if (!parts_.supervisor) return PartEnded(code);
    return -1;
  }

  // The crashed processes whose back-off is over, started again as a fault's restart is.
  void RestartCrashed() {
    if (!crashes_) return;
    for (const std::string& name : crashes_->TakeDue(NowSeconds())) {
      faults_->Restart(
          children_, name, progress_->cycle(), progress_->tick(), NowSeconds(),
          [&](const std::string& n) { return Spawn(n, true); }, "after its crash");
    }
  }

  // The run cannot go on: the others are stopped and summary.json says why (Run()).
  int EndRun(metrics::RunStatus status, const std::string& detail, int code) {
    end_status_ = status;
    end_detail_ = detail;
    spdlog::error("{}; the run ends", detail);
    return code;
  }

  // A part without the supervisor (--only): over once every process it started has ended.
  int PartEnded(int code) {
    const int result = follower_->OnEnded(code, children_.size());
    if (result >= 0) EndProgressLine();
    return result;
  }

  // A log line after a progress line drawn in place starts on a line of its own.
  void EndProgressLine() {
    if (tty_ && shown_cycle_ >= 0) std::fputs("\n", stdout);
  }

  void ShowProgress(double start, bool final) {
    const int cycle = progress_->cycle();
    const bool changed = cycle != shown_cycle_;
    if (flags_.quiet || (!tty_ && !changed && !final)) return;
    const double now = NowSeconds();
    if (tty_ && !final && !changed && now - last_shown_ < 0.2) return;
    last_shown_ = now;
    shown_cycle_ = cycle;
    std::string line = "cycle " + std::to_string(cycle) + " of " + std::to_string(cfg_.cycles());
    char buf[160];
    std::snprintf(buf, sizeof buf, " | tick %lld, %.0f ticks/s | last Rw %.1f s",
                  static_cast<long long>(progress_->tick()),
                  progress_->tick() / std::max(1e-9, now - start), progress_->last_rw_time());
    line += buf;
    // Who took what until the first Rw, then the solution forming (one line on a terminal).
    const std::string solution = progress_->solution_so_far();
    if (solution.empty() && !progress_->last_takers().empty()) {
      line += " | " + progress_->last_takers();
    } else if (!solution.empty()) {
      line += " | solution so far: " + solution + " (held " +
              std::to_string(progress_->solution_held()) + " of " +
              std::to_string(progress_->solution_window()) + " Rw)";
    }
    if (tty_) {
      std::printf("\r\033[K%s%s", line.c_str(), final ? "\n" : "");
    } else {
      std::printf("%s\n", line.c_str());
    }
    std::fflush(stdout);
  }

  config::Experiment cfg_;
  const RunFlags& flags_;
  RunParts parts_;                        // --only, --ids (app/cli/run_parts.h)
  std::optional<PartFollower> follower_;  // set once the domain is known
  std::optional<DomainLock> lock_;
  int domain_ = 0;
  std::string out_;
  std::string config_path_;
  std::string calibration_path_;
  bool tty_ = false;
  bool interrupted_ = false;
  ChildGroup children_;  // each reaped (its group killed) when the launcher goes
  std::unique_ptr<Observer> observer_;
  const RunProgress* progress_ = nullptr;  // the observer's, or the one-process run's
  std::unique_ptr<FaultExecutor> faults_;
  std::optional<CrashRestarts> crashes_;          // without --no-restart
  std::optional<metrics::RunStatus> end_status_;  // the run ends so, said in summary.json
  std::string end_detail_;
  int shown_cycle_ = -1;
  double last_shown_ = 0.0;
};

}  // namespace

int RunMain(int argc, char** argv) {
  flags::App app(
      "bioforage run: one experiment, the world, the supervisor and one agent per robot as "
      "separate processes over DDS, with a live progress line",
      "bioforage run");
  CommonFlags common;
  AddCommonFlags(app, "bioforage run", &common);
  RunFlags flags;
  AddRunFlags(app, &flags);
  InstallStopHandlers();
  // Past a file-size limit a write fails (EFBIG) instead of killing; the processes inherit it.
  std::signal(SIGXFSZ, SIG_IGN);
  return RunApp(app, common, argc, argv, [&] {
    if (flags.executor == "inproc") CheckInprocFlags(flags);
    Launcher launcher(ExperimentFromFlags(flags), flags);
    return launcher.Run();
  });
}

}  // namespace bioforage::cli
