#include "process/child.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "core/exit_codes.h"
#include "core/util/clock.h"

extern char** environ;

namespace bioforage {

std::optional<std::string> FindProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  size_t begin = 0;
  while (begin <= dirs.size()) {
    size_t end = dirs.find(':', begin);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = end > begin ? dirs.substr(begin, end - begin) : ".";
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    begin = end + 1;
  }
  return std::nullopt;
}

namespace {

std::string Errno() { return std::strerror(errno); }

// args[0] itself if it names a path, else the first executable of that name in PATH.
std::string ResolveProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  return FindProgram(name).value_or(name);  // if none, exec fails with ENOENT and Spawn says so
}

// This process's environment with `extra` set over it.
std::vector<std::string> Environment(
    const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& [name, value] : extra) replaced |= entry.rfind(name + "=", 0) == 0;
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [name, value] : extra) env.push_back(name + "=" + value);
  return env;
}

std::vector<char*> Pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

int PidfdOpen(pid_t pid) { return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)); }

// The wait(2) status a siginfo from waitid describes.
int StatusFromSiginfo(const siginfo_t& info) {
  switch (info.si_code) {
    case CLD_EXITED:
      return W_EXITCODE(info.si_status, 0);
    case CLD_KILLED:
      return W_EXITCODE(0, info.si_status);
    case CLD_DUMPED:
      return W_EXITCODE(0, info.si_status) | WCOREFLAG;
    default:
      return W_EXITCODE(kExitFailure, 0);
  }
}

// In the forked child: only async-signal-safe calls until exec. Reports errno on `report`.
[[noreturn]] void ExecChild(const char* program, char** argv, char** envp, int log_fd,
                            bool die_with_parent, pid_t parent, int report) {
  setpgid(0, 0);
  if (die_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(kExitFailure);
  }
  struct sigaction dfl = {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGPIPE, SIGHUP, SIGQUIT, SIGCHLD})
    sigaction(sig, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  const int in = ::open("/dev/null", O_RDONLY);
  if (in >= 0 && in != 0) {
    dup2(in, 0);
    close(in);
  }
  if (log_fd >= 0) {
    dup2(log_fd, 1);
    dup2(log_fd, 2);
  }
  execve(program, argv, envp);
  const int err = errno;
  (void)!write(report, &err, sizeof err);
  _exit(127);
}

}  // namespace

int ExitCodeFromStatus(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return ExitCodeForSignal(WTERMSIG(wait_status));
  return kExitFailure;
}

std::string DescribeStatus(int wait_status) {
  if (WIFEXITED(wait_status)) return "exit " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    return "killed by signal " + std::to_string(WTERMSIG(wait_status)) +
           (WCOREDUMP(wait_status) ? " (core dumped)" : "");
  }
  return "wait status " + std::to_string(wait_status);
}

Child Child::Spawn(const std::vector<std::string>& args, const ChildOptions& options) {
  if (args.empty()) throw std::invalid_argument("Child::Spawn: no program given");
  // Everything the child needs is built before fork: after it, a multi-threaded parent's child
  // may only make async-signal-safe calls.
  const std::string program = ResolveProgram(args[0]);
  std::vector<std::string> argv_strings = args;
  std::vector<std::string> env_strings = Environment(options.env);
  std::vector<char*> argv = Pointers(argv_strings);
  std::vector<char*> envp = Pointers(env_strings);
  int log_fd = -1;
  if (!options.log.empty()) {
    const int mode = options.truncate_log ? O_TRUNC : O_APPEND;
    log_fd = ::open(options.log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | mode, 0644);
    if (log_fd < 0) throw std::runtime_error("cannot open the log " + options.log + ": " + Errno());
  }
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) {
    if (log_fd >= 0) close(log_fd);
    throw std::runtime_error("cannot start " + program + ": pipe: " + Errno());
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    ExecChild(program.c_str(), argv.data(), envp.data(), log_fd, options.die_with_parent, parent,
              report[1]);
  }
  const int fork_errno = errno;
  close(report[1]);
  if (log_fd >= 0) close(log_fd);
  if (pid < 0) {
    close(report[0]);
    throw std::runtime_error("cannot start " + program + ": fork: " + std::strerror(fork_errno));
  }
  setpgid(pid, pid);  // in the parent too, so the group exists before any signal to it
  Child child;
  child.pid_ = pid;
  child.pidfd_ = PidfdOpen(pid);
  int exec_errno = 0;
  ssize_t n;
  do {
    n = read(report[0], &exec_errno, sizeof exec_errno);
  } while (n < 0 && errno == EINTR);
  close(report[0]);
  if (child.pidfd_ < 0) {
    const std::string err = Errno();
    throw std::runtime_error("cannot watch " + program + " (pidfd_open, Linux 5.3+): " + err);
  }
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    throw std::runtime_error("cannot start " + program + ": " + std::strerror(exec_errno));
  }
  return child;
}

Child::Child(Child&& other) noexcept { *this = std::move(other); }

Child& Child::operator=(Child&& other) noexcept {
  if (this != &other) {
    Reset();
    pid_ = std::exchange(other.pid_, -1);
    pidfd_ = std::exchange(other.pidfd_, -1);
    ended_ = std::exchange(other.ended_, false);
    status_ = std::exchange(other.status_, 0);
  }
  return *this;
}

Child::~Child() { Reset(); }

void Child::Reset() {
  if (pid_ > 0) {
    // The child is not reaped yet, so its pid (and process group id) cannot have been reused:
    // this reaches only the child's own group, the child and whatever it started.
    kill(-pid_, SIGKILL);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (pidfd_ >= 0) close(pidfd_);
  pid_ = -1;
  pidfd_ = -1;
  ended_ = false;
  status_ = 0;
}

bool Child::Poll() {
  if (ended_ || pid_ <= 0) return true;
  siginfo_t info = {};
  if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0) {
    return false;
  }
  if (info.si_pid != pid_) return false;
  ended_ = true;
  status_ = StatusFromSiginfo(info);
  return true;
}

bool Child::Running() { return !Poll(); }

bool Child::Wait(std::chrono::milliseconds timeout) {
  const double deadline = NowSeconds() + timeout.count() / 1000.0;
  while (!Poll()) {
    int wait_ms = -1;
    if (timeout.count() >= 0) {
      const double left = deadline - NowSeconds();
      if (left <= 0) return false;
      wait_ms = static_cast<int>(left * 1000.0) + 1;
    }
    pollfd p = {pidfd_, POLLIN, 0};
    if (poll(&p, 1, wait_ms) < 0 && errno != EINTR) {
      throw std::runtime_error("cannot wait for pid " + std::to_string(pid_) + ": " + Errno());
    }
  }
  return true;
}

void Child::Signal(int sig) {
  if (pid_ > 0) kill(-pid_, sig);
}

int Child::Stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return status_;
  if (Running()) {
    Signal(SIGTERM);
    if (!Wait(grace)) {
      Signal(SIGKILL);
      Wait(std::chrono::milliseconds(-1));
    }
  }
  return status_;
}

int WaitForAny(const std::vector<Child*>& children, std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  std::vector<int> index;
  for (size_t i = 0; i < children.size(); ++i) {
    Child* c = children[i];
    if (c == nullptr || !c->valid() || c->ended_) continue;
    fds.push_back({c->pidfd_, POLLIN, 0});
    index.push_back(static_cast<int>(i));
  }
  if (fds.empty()) return -1;
  const auto first_ended = [&]() {
    for (size_t k = 0; k < index.size(); ++k) {
      if (children[index[k]]->Poll()) return index[k];
    }
    return -1;
  };
  if (const int i = first_ended(); i >= 0) return i;
  const int wait_ms = timeout.count() < 0 ? -1 : static_cast<int>(timeout.count());
  if (poll(fds.data(), fds.size(), wait_ms) < 0) {
    if (errno == EINTR) return -1;
    throw std::runtime_error("cannot wait for the child processes: " + Errno());
  }
  return first_ended();
}

Child& ChildGroup::Add(std::string name, Child child) {
  children_.push_back({std::move(name), std::move(child)});
  return children_.back().child;
}

int ChildGroup::WaitAny(std::chrono::milliseconds timeout) {
  std::vector<Child*> all;
  for (Named& n : children_) all.push_back(&n.child);
  return WaitForAny(all, timeout);
}

bool ChildGroup::WaitAll(std::chrono::milliseconds timeout) {
  if (timeout.count() < 0) {
    for (Named& n : children_) n.child.Wait(timeout);
    return true;
  }
  const double deadline = NowSeconds() + timeout.count() / 1000.0;
  for (Named& n : children_) {
    const double left_ms = (deadline - NowSeconds()) * 1000.0;
    if (!n.child.Wait(std::chrono::milliseconds(static_cast<long long>(std::max(0.0, left_ms))))) {
      return false;
    }
  }
  return true;
}

void ChildGroup::StopAll(std::chrono::milliseconds grace) {
  for (Named& n : children_) {
    if (n.child.Running()) n.child.Signal(SIGTERM);
  }
  WaitAll(grace);
  for (Named& n : children_) {
    if (n.child.Running()) {
      n.child.Signal(SIGKILL);
      n.child.Wait(std::chrono::milliseconds(-1));
    }
  }
}

}  // namespace bioforage
