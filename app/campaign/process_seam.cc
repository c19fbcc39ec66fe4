#include "app/campaign/process_seam.h"

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace bioforage::campaign {

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

pid_t SpawnChild(const std::vector<std::string>& args, const std::string& log_path,
                 bool stop_with_parent) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const char* log = log_path.c_str();
  const pid_t parent = getpid();
  // The child starts with SIGINT and SIGTERM blocked, so one sent before it has reset their
  // handlers to the default stays pending (and then ends it) instead of reaching the parent's
  // handler in the child's copy of the parent.
  sigset_t stop_signals;
  sigset_t old_mask;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, &old_mask);
  const pid_t pid = fork();
  if (pid != 0) pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  if (pid < 0) throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    if (stop_with_parent) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);  // the parent died (even by SIGKILL): stop
      if (getppid() != parent) _exit(1);
    }
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGINT, &dfl, nullptr);
    sigaction(SIGTERM, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, 0);
    const int out = ::open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) {
      dup2(out, 1);
      dup2(out, 2);
    }
    execv(argv[0], argv.data());
    const char msg[] = "cannot exec the program\n";
    (void)!write(2, msg, sizeof msg - 1);
    _exit(127);
  }
  setpgid(pid, pid);  // also in the parent, so the group exists before any kill
  return pid;
}

int ExitCodeFromStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

std::optional<int> PollChild(pid_t pid) {
  int status = 0;
  const pid_t r = waitpid(pid, &status, WNOHANG);
  if (r == pid) return ExitCodeFromStatus(status);
  if (r < 0 && errno == ECHILD) return 1;
  return std::nullopt;
}

std::optional<int> WaitChild(pid_t pid, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    if (const auto rc = PollChild(pid)) return rc;
    if (std::chrono::steady_clock::now() > deadline) {
      KillGroup(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void KillGroup(pid_t pid, int signal) {
  if (pid > 0) kill(-pid, signal);
}

int LockFile(const std::string& path, double wait_s, const std::function<bool()>& give_up,
             const std::function<void()>& on_wait) {
  const int fd = ::open(path.c_str(), O_CREAT | O_RDWR, 0644);  // no O_CLOEXEC: inherited
  if (fd < 0) return -1;
  const auto start = std::chrono::steady_clock::now();
  bool told = false;
  while (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (!told && on_wait) on_wait();
    told = true;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > wait_s ||
        (give_up && give_up())) {
      ::close(fd);
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return fd;
}

}  // namespace bioforage::campaign
