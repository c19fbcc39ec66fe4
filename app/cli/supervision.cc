#include "app/cli/supervision.h"

#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/config.h"
#include "core/exit_codes.h"
#include "core/record_io.h"
#include "core/util/atomic_file.h"
#include "process/child.h"

namespace bioforage::cli {

void AddRestartFlags(flags::App& app, RestartFlags* f) {
  app.add_flag("--no-restart", f->no_restart,
               "No restart of a process that dies unasked: a dead world or supervisor ends the "
               "run (exit 1), a dead agent's robot stops (the launcher of before)");
  app.add_option("--restart-limit", f->limit,
                 "Restarts of one crashed process within --restart-window; one more crash ends "
                 "the run, status crashed")
      ->type_name("N")
      ->check(flags::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--restart-window", f->window_s,
                 "The window (s) over which --restart-limit counts a process's crashes")
      ->type_name("S")
      ->check(flags::PositiveNumber)
      ->capture_default_str();
  f->resume_opt = app.add_option("--resume", f->resume,
                                 "Go on with the run in DIR whose launcher was killed: its "
                                 "config, the world's checkpoint, the record, the agents' states")
                      ->type_name("DIR");
}

CrashRestarts::CrashRestarts(const RestartFlags& flags) {
  policy_.limit = flags.limit;
  policy_.window_s = flags.window_s;
}

bool CrashRestarts::IsCrash(int wait_status) {
  if (WIFSIGNALED(wait_status)) return true;
  const int code = ExitCodeFromStatus(wait_status);
  return code != kExitOk && code != kExitBadInput && code != kExitStalled &&
         code != kExitWriteFailed;
}

bool CrashRestarts::OnCrash(FaultExecutor& faults, const std::string& name,
                            const std::string& status, int cycle, long long tick, double now_s,
                            const std::string& out_dir) {
  faults.Note("crash", name, cycle, tick, now_s, "unplanned", status);
  auto [it, added] = budgets_.try_emplace(name, policy_);
  const std::optional<double> delay = it->second.OnCrash(now_s);
  if (!delay) return false;
  delays_[name] = *delay;
  due_[name] = now_s + *delay;
  spdlog::warn("{} crashed ({}); starting it again in {:.1f} s (see {}/logs/{}.log)", name, status,
               *delay, out_dir, name);
  return true;
}

double CrashRestarts::delay_s(const std::string& name) const {
  const auto it = delays_.find(name);
  return it == delays_.end() ? 0.0 : it->second;
}

std::vector<std::string> CrashRestarts::TakeDue(double now_s) {
  std::vector<std::string> due;
  for (auto it = due_.begin(); it != due_.end();) {
    if (now_s < it->second) {
      ++it;
      continue;
    }
    due.push_back(it->first);
    it = due_.erase(it);
  }
  return due;
}

std::string CrashRestarts::Exhausted(const std::string& name, const std::string& status) const {
  const auto it = budgets_.find(name);
  const int crashes = it == budgets_.end() ? 0 : it->second.crashes_in_window();
  std::ostringstream s;
  s << name << " crashed " << crashes << " times within " << policy_.window_s
    << " s (last: " << status << "); the restart budget is " << policy_.limit;
  return s.str();
}

int RecordCycles(const std::string& path) {
  int cycles = 0;
  if (!std::filesystem::exists(path)) return 0;
  try {
    ReadRecord(path, [&](const record::RecordEntry& e) {
      if (e.has_cycle()) cycles = std::max(cycles, e.cycle().cycle());
    });
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }
  return cycles;
}

namespace {

// True if `pid` runs a process of the run whose config is `config` (its command line names it).
bool RunsWith(long pid, const std::string& config) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline");
  const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return !cmdline.empty() && cmdline.find(config) != std::string::npos;
}

}  // namespace

void MarkRunEnded(const std::string& out_dir, metrics::RunStatus status,
                  const std::string& detail) {
  const std::string path = out_dir + "/summary.json";
  try {
    nlohmann::ordered_json summary = nlohmann::ordered_json::parse(ReadFileOrThrow(path));
    summary["finished"] = true;
    summary["end_reason"] = metrics::RunStatusReason(status);
    summary["end_detail"] = detail;
    const int recorded = RecordCycles(out_dir + "/run.pb");
    if (recorded > summary.value("cycles_completed", 0)) summary["cycles_completed"] = recorded;
    WriteFileAtomically(path, summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    spdlog::error("cannot say in {} that the run ended ({}: {}): {}", path,
                  metrics::RunStatusReason(status), detail, e.what());
  }
}

config::Experiment ResumedExperiment(const std::string& dir, bool other_flags) {
  auto refuse = [&](const std::string& why) { throw UsageError("--resume " + dir + ": " + why); };
  if (other_flags) {
    refuse(
        "the run goes on as it was started: no --config, --out, --executor nor any of the "
        "experiment's flags (--robots, --cycles, --seed, ...)");
  }
  const std::string config = dir + "/config.textproto";
  if (!std::filesystem::exists(config)) refuse("no config.textproto: not a run's folder");
  if (!std::filesystem::exists(dir + "/run.pb")) refuse("no run.pb: the run never started");
  std::ifstream processes(dir + "/processes.txt");
  std::string name;
  for (long pid = 0; processes >> name >> pid;) {
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == 0 && RunsWith(pid, config)) {
      refuse("its " + name + " (pid " + std::to_string(pid) + ") still runs: the run goes on");
    }
  }
  try {
    const nlohmann::json summary = nlohmann::json::parse(ReadFileOrThrow(dir + "/summary.json"));
    const std::optional<metrics::RunStatus> status =
        metrics::ParseRunStatus(summary.value("end_reason", ""));
    if (summary.value("finished", false) && status && metrics::IsSuccess(*status)) {
      refuse("the run is over (" + summary.value("end_reason", "") + ", " +
             std::to_string(summary.value("cycles_completed", 0)) + " Rw cycles)");
    }
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception&) {
    // No summary (or a torn one): the record says where the run was.
  }
  return LoadConfigOrDefault(config);
}

std::string LastErrorOf(const std::string& name, const std::string& out_dir) {
  std::ifstream in(out_dir + "/logs/" + name + ".log");
  std::string last, error;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    last = line;
    if (const size_t at = line.find(" error "); at != std::string::npos) {
      error = line.substr(at + 7);  // after the log line's time and level
    } else if (line.find("error") != std::string::npos ||
               line.find("refused") != std::string::npos) {
      error = line;
    }
  }
  return error.empty() ? (last.empty() ? "see its log" : last) : error;
}

}  // namespace bioforage::cli
