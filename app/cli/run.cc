// bioforage run: starts the world, the supervisor and one agent per robot as separate processes
// on one DDS domain, shows a live progress line, and stops everything cleanly on Ctrl-C.
//
// Reads (as an observer only): bioforage_TargetState, bioforage_Reward, bioforage_TargetContact,
//                              bioforage_WorldState (with --view / --snapshot-every)
// Writes: nothing on DDS.
#include <bioforage.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "app/cli/commands.h"
#include "app/cli/live_view.h"
#include "core/colours.h"
#include "core/config.h"
#include "transport/dds.h"
#include "process/process.h"
#include "transport/topics.h"

namespace bioforage::cli {
namespace {

constexpr char kUsage[] =
    "usage: bioforage run [--config FILE] [--robots N] [--cycles K] [--seed S] [--alpha A]\n"
    "                     [--sequence B-Y-R-V] [--out DIR] [--domain D] [--realtime] [--quiet]\n"
    "                     [--view] [--snapshot-every K] [--kill-agent ID@CYCLE]\n"
    "                     [--agent-state] [--max-sim-time S]\n"
    "Starts the world, the supervisor and N agents over DDS. Exit codes: 0 when K Rw cycles are\n"
    "done, 2 bad input, 3 stopped at --max-sim-time first, 130 interrupted, 1 a process failed.\n";

struct Child {
  std::string name;
  pid_t pid = 0;
  bool running = false;
  int exit_code = 0;
};

pid_t Spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Own process group, so the terminal's Ctrl-C reaches only the launcher, which then stops
    // the children in order.
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "cannot start %s: %s\n", exe.c_str(), std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

int ExitCodeOf(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

// Takes a DDS domain in 1..99 that no other bioforage run on this host holds (a lock file held
// for the life of this process).
int PickDomain() {
  std::random_device rd;
  const int start = static_cast<int>(rd() % 99);
  for (int i = 0; i < 99; ++i) {
    const int domain = 1 + (start + i) % 99;
    const std::string path = "/tmp/bioforage-domain-" + std::to_string(domain) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;
    close(fd);
  }
  throw std::runtime_error("no free DDS domain in 1..99");
}

std::string DefaultOutDir(uint64_t seed) {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return "runs/" + std::string(buf) + "-seed" + std::to_string(seed);
}

class Launcher {
 public:
  Launcher(config::Experiment cfg, const Flags& flags) : cfg_(std::move(cfg)), flags_(flags) {}

  int Run() {
    domain_ = flags_.Has("domain") ? DomainFlag(flags_) : PickDomain();
    out_ = flags_.Get("out", DefaultOutDir(cfg_.seed()));
    std::filesystem::create_directories(out_ + "/logs");
    const std::string config_path = out_ + "/config.textproto";
    {
      std::ofstream out(config_path, std::ios::trunc);
      out << "# The config of this run, every default filled in (written by bioforage run).\n"
          << ExperimentToText(cfg_);
      if (!out) throw std::runtime_error("cannot write " + config_path);
    }
    quiet_ = flags_.Has("quiet");
    tty_ = isatty(2) && !quiet_;
    ParseKillAgent();

    const std::string bin = ExecutableDir();
    const std::vector<std::string> common = {"--config", config_path, "--domain",
                                             std::to_string(domain_)};
    auto args = [&](std::vector<std::string> extra) {
      std::vector<std::string> a = common;
      a.insert(a.end(), extra.begin(), extra.end());
      return a;
    };
    // The observer joins first so it sees every event of the run.
    observer_ = std::make_unique<Observer>(domain_, cfg_, flags_, out_);
    std::vector<std::string> world_args;
    if (flags_.Has("realtime")) world_args.push_back("--realtime");
    StartChild("world", bin + "/world", args(world_args));
    StartChild("supervisor", bin + "/supervisor", args({"--out", out_}));
    for (int r = 0; r < cfg_.robots(); ++r) {
      std::vector<std::string> extra = {"--id", std::to_string(r)};
      if (flags_.Has("agent-state")) {
        extra.push_back("--state");
        extra.push_back(out_ + "/agent-" + std::to_string(r) + ".state");
      }
      StartChild("agent-" + std::to_string(r), bin + "/agent", args(extra));
    }
    WriteProcessList();
    Say("bioforage: %d robots, %d cycles, seed %llu, domain %d, output in %s\n", cfg_.robots(),
        cfg_.cycles(), static_cast<unsigned long long>(cfg_.seed()), domain_, out_.c_str());

    const double start = NowSeconds();
    int result = -1;
    while (result < 0) {
      if (StopRequested()) {
        Say("\nbioforage: interrupted; stopping the processes\n");
        StopAll();
        return 130;
      }
      observer_->Poll(std::chrono::milliseconds(100));
      MaybeKillAgent();
      ShowProgress(start, false);
      result = ReapChildren();
    }
    ShowProgress(start, true);
    // The supervisor is done: the world and the agents exit on their own; then make sure.
    WaitOthers(10.0);
    StopAll();
    const double wall = NowSeconds() - start;
    if (result == 0) {
      Say("bioforage: %d Rw cycles in %.1f s wall, start-up included (%.0f ticks/s); results in %s "
          "(summary.json, events.csv, run.pb, logs/)\n",
          observer_->cycle(), wall, observer_->tick() / std::max(1e-9, wall), out_.c_str());
      return 0;
    }
    return result;
  }

 private:
  void StartChild(const std::string& name, const std::string& exe,
                  const std::vector<std::string>& args) {
    Child c;
    c.name = name;
    c.pid = Spawn(exe, args, out_ + "/logs/" + name + ".log");
    c.running = true;
    children_.push_back(c);
  }

  void WriteProcessList() const {
    std::ofstream out(out_ + "/processes.txt", std::ios::trunc);
    for (const Child& c : children_) out << c.name << " " << c.pid << "\n";
  }

  // Returns -1 while the run goes on; otherwise the launcher's exit code.
  int ReapChildren() {
    for (Child& c : children_) {
      if (!c.running) continue;
      int status = 0;
      if (waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
      c.running = false;
      c.exit_code = ExitCodeOf(status);
      if (c.name == "supervisor") {
        if (c.exit_code == 0) return 0;
        if (c.exit_code == 3) {
          Say("\nbioforage: stopped at the max simulated time (%.0f s) after %d of %d cycles\n",
              cfg_.max_sim_time_s(), observer_->cycle(), cfg_.cycles());
          return 3;
        }
        Say("\nbioforage: the supervisor failed (exit %d); see %s/logs/supervisor.log\n",
            c.exit_code, out_.c_str());
        return 1;
      }
      if (c.name == "world") {
        if (c.exit_code != 0) {
          Say("\nbioforage: the world failed (exit %d); see %s/logs/world.log\n", c.exit_code,
              out_.c_str());
          return 1;
        }
        continue;  // finished: the supervisor follows
      }
      if (c.exit_code != 0) {
        Say("\nbioforage: %s exited (code %d); the run goes on without it\n", c.name.c_str(),
            c.exit_code);
      }
    }
    return -1;
  }

  void WaitOthers(double seconds) {
    const double start = NowSeconds();
    for (;;) {
      bool any = false;
      for (Child& c : children_) {
        if (!c.running) continue;
        int status = 0;
        if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
          c.running = false;
          c.exit_code = ExitCodeOf(status);
        } else {
          any = true;
        }
      }
      if (!any || NowSeconds() - start > seconds) return;
      usleep(20000);
    }
  }

  void StopAll() {
    for (Child& c : children_) {
      if (c.running) kill(c.pid, SIGTERM);
    }
    WaitOthers(5.0);
    for (Child& c : children_) {
      if (c.running) {
        kill(c.pid, SIGKILL);
        int status = 0;
        waitpid(c.pid, &status, 0);
        c.running = false;
      }
    }
  }

  void ParseKillAgent() {
    if (!flags_.Has("kill-agent")) return;
    const std::string v = flags_.Get("kill-agent");
    const size_t at = v.find('@');
    try {
      if (at == std::string::npos) throw std::invalid_argument("no @");
      kill_id_ = std::stoi(v.substr(0, at));
      kill_cycle_ = std::stoi(v.substr(at + 1));
    } catch (const std::exception&) {
      throw UsageError("--kill-agent wants ID@CYCLE, e.g. 1@2, got '" + v + "'");
    }
    if (kill_id_ < 0 || kill_id_ >= cfg_.robots() || kill_cycle_ < 0) {
      throw UsageError("--kill-agent " + v + ": no such robot or cycle");
    }
  }

  // Fault injection: SIGKILL one agent once the given number of Rw cycles is done.
  void MaybeKillAgent() {
    if (kill_id_ < 0 || killed_ || observer_->cycle() < kill_cycle_) return;
    for (Child& c : children_) {
      if (c.name == "agent-" + std::to_string(kill_id_) && c.running) {
        kill(c.pid, SIGKILL);
        Say("\nbioforage: killed agent %d (pid %d) after Rw %d (--kill-agent)\n", kill_id_, c.pid,
            observer_->cycle());
      }
    }
    killed_ = true;
  }

  void ShowProgress(double start, bool final) {
    const int cycle = observer_->cycle();
    const bool changed = cycle != shown_cycle_;
    if (quiet_ || (!tty_ && !changed && !final)) return;
    const double now = NowSeconds();
    if (tty_ && !final && !changed && now - last_shown_ < 0.2) return;
    last_shown_ = now;
    shown_cycle_ = cycle;
    std::string line = "cycle " + std::to_string(cycle) + " of " + std::to_string(cfg_.cycles());
    char buf[160];
    std::snprintf(buf, sizeof buf, " | tick %lld, %.0f ticks/s | last Rw %.1f s",
                  static_cast<long long>(observer_->tick()),
                  observer_->tick() / std::max(1e-9, now - start), observer_->last_rw_time());
    line += buf;
    if (!observer_->last_takers().empty()) line += " | " + observer_->last_takers();
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }

  template <typename... A>
  void Say(const char* fmt, A... a) {
    std::fprintf(stderr, fmt, a...);
    std::fflush(stderr);
  }

  config::Experiment cfg_;
  const Flags& flags_;
  int domain_ = 0;
  std::string out_;
  bool quiet_ = false;
  bool tty_ = false;
  std::vector<Child> children_;
  std::unique_ptr<Observer> observer_;
  int shown_cycle_ = -1;
  double last_shown_ = 0.0;
  int kill_id_ = -1;
  int kill_cycle_ = 0;
  bool killed_ = false;
};

}  // namespace

int RunMain(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  InstallStopHandlers();
  return GuardedMain("bioforage run", kUsage, [&] {
    const Flags flags(argc, argv,
                      {"config", "robots", "cycles", "seed", "alpha", "sequence", "out", "domain",
                       "snapshot-every", "kill-agent", "max-sim-time"},
                      {"realtime", "quiet", "view", "agent-state"});
    if (!flags.positional().empty()) {
      throw UsageError("unexpected argument '" + flags.positional().front() + "'");
    }
    config::Experiment cfg =
        flags.Has("config") ? LoadExperiment(flags.Get("config")) : DefaultExperiment();
    if (flags.Has("robots")) {
      cfg.set_robots(static_cast<int>(flags.GetInt("robots", 0)));
      // Explicit starts for robots that no longer exist would be invalid.
      auto* starts = cfg.mutable_start();
      for (int i = starts->size() - 1; i >= 0; --i) {
        if (starts->Get(i).id() >= cfg.robots()) starts->DeleteSubrange(i, 1);
      }
    }
    if (flags.Has("cycles")) cfg.set_cycles(static_cast<int>(flags.GetInt("cycles", 0)));
    if (flags.Has("seed")) {
      const long long seed = flags.GetInt("seed", 0);
      if (seed < 0) throw UsageError("--seed must be >= 0");
      cfg.set_seed(static_cast<uint64_t>(seed));
    }
    if (flags.Has("alpha")) cfg.mutable_brain()->set_alpha(flags.GetDouble("alpha", 1.0));
    if (flags.Has("sequence")) cfg.set_sequence(flags.Get("sequence"));
    if (flags.Has("max-sim-time")) cfg.set_max_sim_time_s(flags.GetDouble("max-sim-time", 0));
    ValidateExperiment(cfg, "command line");
    Launcher launcher(cfg, flags);
    return launcher.Run();
  });
}

}  // namespace bioforage::cli
