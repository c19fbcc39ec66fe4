#include "process/signals.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

#include "core/exit_codes.h"

namespace bioforage {
namespace {

std::atomic<int> g_stop_signal{0};
std::atomic<pid_t> g_parent{0};  // the parent at InstallStopHandlers

void OnStopSignal(int sig, siginfo_t* info, void*) {
  // The parent's death signal (PR_SET_PDEATHSIG) comes again each time the child is handed to
  // another of the dying parent's threads: a repeat from the parent is the same request.
  const bool from_parent = info != nullptr && info->si_code == SI_USER && info->si_pid > 1 &&
                           info->si_pid == g_parent.load();
  const int before = g_stop_signal.exchange(sig);
  if (before != 0 && !(from_parent && before == sig)) _exit(ExitCodeForSignal(sig));
}

}  // namespace

void InstallStopHandlers() {
  g_parent = getppid();
  struct sigaction sa = {};
  sa.sa_sigaction = OnStopSignal;
  sa.sa_flags = SA_SIGINFO;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool StopRequested() { return g_stop_signal.load() != 0; }
int StopSignal() { return g_stop_signal.load(); }

}  // namespace bioforage
