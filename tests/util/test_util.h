// Helpers shared by the tests: paths, scratch folders, DDS domains, child processes, waiting for
// a state with a deadline, and exact text edits.
#ifndef BIOFORAGE_TESTS_TEST_UTIL_H_
#define BIOFORAGE_TESTS_TEST_UTIL_H_

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process/child.h"

namespace bioforage::testing {

// LEGACY: the checkout, found through the build tree's links into it (for the tests that still
// read it); new tests use DataDir().
std::string SourceDir();
std::string BinDir();   // where world, agent, supervisor and bioforage were built
std::string DataDir();  // share/bioforage beside BinDir(): configs, arenas, campaigns, scripts

// A fresh empty folder under the system temp dir, removed when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag);
  ~ScratchDir();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A DDS domain id that no other test process is using (process/domain_lock.h, test prefix), in
// 150..229, held until this process exits.
int UniqueDomain();
// The first of `count` consecutive DDS domain ids in 150..229 that no other test process is
// using, held until this process exits.
int UniqueDomains(int count);

std::string ReadFile(const std::string& path);
void WriteFile(const std::string& path, const std::string& text);
// `text` with its one occurrence of `from` replaced by `to`; throws std::runtime_error if `from`
// is absent or occurs more than once (a test edit that silently matched nothing passes wrongly).
std::string ReplaceOnce(const std::string& text, const std::string& from, const std::string& to);
// A record frame (core/record_io.h) with a valid checksum around any payload, a RecordEntry's or
// not: an empty entry, one of an unknown kind.
std::string RecordFrame(const std::string& payload);

// The exit code RunCommand returns for a command it had to kill at its deadline.
inline constexpr int kTimedOut = -2;

// Runs `command` through /bin/sh in its own process group and returns its exit code (128 +
// signal if a signal ended it); output goes to `log` (truncated) if given. After `timeout_s` the
// whole group is killed and kTimedOut returned (the log then ends with a line saying so). The
// group is killed on return in any case, so nothing the command started outlives it; if the test
// itself is killed (its ctest timeout), the command gets SIGTERM.
int RunCommand(const std::string& command, const std::string& log = "", double timeout_s = 300);

// Starts `args` (args[0] a path) with stdout and stderr to `log` (truncated): a child that is
// killed with its process group when the returned object goes, and gets SIGTERM if the test
// process dies first.
Child Start(const std::vector<std::string>& args, const std::string& log);

// Waits until `done()` holds, up to `timeout_s`; false at the deadline, or at once if `watch`
// (when given) ends first and `done()` still does not hold. Checks whenever `watch` may have
// changed state, at least every 20 ms.
bool WaitUntil(const std::function<bool()>& done, double timeout_s, Child* watch = nullptr);

// WaitUntil `path` contains `text`.
bool WaitForText(const std::string& path, const std::string& text, double timeout_s,
                 Child* watch = nullptr);

// The JSON file at `path` (summary.json, report data), parsed; throws with the path if it is not.
nlohmann::json ReadJson(const std::string& path);

// The lines of `text` that start with `prefix`.
int CountLines(const std::string& text, const std::string& prefix);
// The number of lines of `text` that contain `part` anywhere (log lines carry a timestamp).
int CountLinesContaining(const std::string& text, const std::string& part);

}  // namespace bioforage::testing

#endif  // BIOFORAGE_TESTS_TEST_UTIL_H_
