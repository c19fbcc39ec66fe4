// Child processes, one way for every tool and test: fork/exec in the child's own process group,
// stdout and stderr to a log file, waiting without sleep-polling (a pidfd per child, poll(2)),
// signals to the whole group, and an RAII destructor that leaves nothing behind.
//
//   Child world = Child::Spawn({bin + "/world", "--domain", "7"}, {.log = out + "/world.log"});
//   if (!world.Wait(std::chrono::seconds(10))) world.Stop(std::chrono::seconds(5));
//   std::printf("world: %s\n", DescribeStatus(world.status()).c_str());
//
// The child stays a zombie (reserved pid and process group id) until the Child object goes, so a
// signal to its group can never reach an unrelated process that reused the id. Linux 5.3+
// (pidfd_open).
#ifndef BIOFORAGE_PROCESS_CHILD_H_
#define BIOFORAGE_PROCESS_CHILD_H_

#include <sys/types.h>

#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bioforage {

// The exit code of a wait(2) status: the code of a normal exit, 128 + signal for a process
// ended by a signal (the shell's convention), kExitFailure for anything else.
int ExitCodeFromStatus(int wait_status);
// "exit 1", "killed by signal 9", "killed by signal 11 (core dumped)".
std::string DescribeStatus(int wait_status);

// The first executable called `name` in PATH ("/usr/bin:/bin" if PATH is unset), or nothing.
std::optional<std::string> FindProgram(const std::string& name);

struct ChildOptions {
  std::string log;            // stdout and stderr go here; empty: inherited from this process
  bool truncate_log = false;  // truncate the log first; default: append
  // Extra environment variables (NAME, VALUE), set over this process's environment.
  std::vector<std::pair<std::string, std::string>> env;
  bool die_with_parent = false;  // the child gets SIGTERM when this process dies (even by SIGKILL)
};

class Child {
 public:
  // Starts args[0] (a path, or a name looked up in PATH) with args[1..] in a new process group
  // whose id is the child's pid. stdin is /dev/null; signal dispositions and the signal mask
  // are reset to the defaults. Throws std::runtime_error naming the program if it cannot start
  // (no such file, not executable) or naming the log if that cannot be opened.
  static Child Spawn(const std::vector<std::string>& args, const ChildOptions& options = {});

  Child() = default;
  Child(Child&& other) noexcept;
  Child& operator=(Child&& other) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  // If the child still runs, SIGKILLs its process group; in any case kills what is left of the
  // group and reaps the child.
  ~Child();

  pid_t pid() const { return pid_; }
  int pidfd() const { return pidfd_; }
  bool valid() const { return pid_ > 0; }
  // True while the child has not ended (checks without blocking).
  bool Running();
  // Waits up to `timeout` (negative: forever) for the child to end; true if it has. Retries
  // after a signal handler ran (EINTR) with the time left.
  bool Wait(std::chrono::milliseconds timeout);
  // The wait status once the child ended (ExitCodeFromStatus, DescribeStatus); 0 before.
  int status() const { return status_; }
  int exit_code() const { return ExitCodeFromStatus(status_); }
  // Sends `sig` to the child's process group (nothing once the whole group is gone).
  void Signal(int sig);
  // SIGTERM to the group, up to `grace` for the child to end, then SIGKILL; returns the status.
  int Stop(std::chrono::milliseconds grace);

 private:
  friend int WaitForAny(const std::vector<Child*>& children, std::chrono::milliseconds timeout);
  // Records the exit if the child has ended (without reaping it); returns whether it has.
  bool Poll();
  void Reset();

  pid_t pid_ = -1;
  int pidfd_ = -1;
  bool ended_ = false;
  int status_ = 0;
};

// Waits up to `timeout` (negative: forever) for the first of `children` that was running on
// entry to end; returns its index (the lowest if several ended), or -1 if none ended in time.
// Children that had ended before the call are not waited for, so calling again returns the
// next one. A signal handler running (EINTR) also returns -1, so a caller can check its stop flag.
int WaitForAny(const std::vector<Child*>& children, std::chrono::milliseconds timeout);

// Named children started together (the launcher's world, supervisor and agents; a campaign's
// runs): waits for the first to end, stops them all. Each Child is reaped when the group goes.
class ChildGroup {
 public:
  Child& Add(std::string name, Child child);
  size_t size() const { return children_.size(); }
  Child& at(size_t i) { return children_.at(i).child; }
  const std::string& name(size_t i) const { return children_.at(i).name; }
  // The index of the next child to end (as WaitForAny), or -1 after `timeout`.
  int WaitAny(std::chrono::milliseconds timeout);
  // Waits up to `timeout` for every child to end; true if all have.
  bool WaitAll(std::chrono::milliseconds timeout);
  // SIGTERM to every running child's group, up to `grace` for all to end, then SIGKILL.
  void StopAll(std::chrono::milliseconds grace);

 private:
  struct Named {
    std::string name;
    Child child;
  };
  std::deque<Named> children_;  // a deque: Add keeps earlier references valid
};

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_CHILD_H_
