// Helpers shared by the tests: paths, scratch folders, DDS domains, and child processes.
#ifndef BIOFORAGE_TESTS_TEST_UTIL_H_
#define BIOFORAGE_TESTS_TEST_UTIL_H_

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace bioforage::testing {

std::string SourceDir();  // the repository root
std::string BinDir();     // where world, agent, supervisor and bioforage were built

// A fresh empty folder under the system temp dir, removed when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag);
  ~ScratchDir();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A DDS domain id that no other test process is using (taken by a lock file), in 150..229.
int UniqueDomain();
// The first of `count` consecutive DDS domain ids in 150..229 that no other test process is
// using (each taken by its lock file until this process exits).
int UniqueDomains(int count);

std::string ReadFile(const std::string& path);
void WriteFile(const std::string& path, const std::string& text);

// Runs a command through /bin/sh and returns its exit code; output goes to `log` if given.
int RunCommand(const std::string& command, const std::string& log = "");

// A child process in its own process group, stdout and stderr to a log; the same calls as
// process/child.h's Child on main, which replaces this one at the merge. Leaves nothing behind:
// the destructor SIGKILLs its process group if it still runs, and reaps it.
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  Child(Child&& other) noexcept;
  Child& operator=(Child&&) = delete;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();
  // Waits up to `timeout` for the child to end; true if it has.
  bool Wait(std::chrono::milliseconds timeout);
  // Its exit code once it ended (128 + signal if a signal ended it).
  int exit_code() const { return exit_code_; }
  // SIGTERM to the group, up to `grace` for the child to end, then SIGKILL.
  void Stop(std::chrono::milliseconds grace);

 private:
  pid_t pid_ = -1;
  bool ended_ = false;
  int exit_code_ = 0;
};

// Starts `args` (args[0] a path) with stdout and stderr to `log` (truncated).
Child Start(const std::vector<std::string>& args, const std::string& log);

}  // namespace bioforage::testing

#endif  // BIOFORAGE_TESTS_TEST_UTIL_H_
