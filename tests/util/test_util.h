// Helpers shared by the tests: paths, scratch folders, DDS domains, and child processes.
#ifndef BIOFORAGE_TESTS_TEST_UTIL_H_
#define BIOFORAGE_TESTS_TEST_UTIL_H_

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

}  // namespace bioforage::testing

#endif  // BIOFORAGE_TESTS_TEST_UTIL_H_
