// Helpers shared by the tests: paths, scratch folders, DDS domains, and child processes.
#ifndef BIOFORAGE_TESTS_TEST_UTIL_H_
#define BIOFORAGE_TESTS_TEST_UTIL_H_

#include <sys/types.h>

#include <optional>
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

// A child process (argv[0] is the executable's path), in its own process group, its stdout and
// stderr appended to `log`. Leaves nothing behind: the destructor stops it if it still runs.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  // Waits up to `seconds` for it to exit: its exit code (128 + signal if killed), or nullopt.
  std::optional<int> Wait(double seconds);
  // SIGTERM, up to `seconds` to exit, then SIGKILL; returns the exit code.
  int Stop(double seconds = 5.0);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace bioforage::testing

#endif  // BIOFORAGE_TESTS_TEST_UTIL_H_
