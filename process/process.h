// Small helpers every process main uses: a command-line flag parser that reports bad input with
// exit code 2, stop signals, and a monotonic clock.
#ifndef BIOFORAGE_PROCESS_H_
#define BIOFORAGE_PROCESS_H_

#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.h"

namespace bioforage {

// A bad command line; mains print it with the usage and exit with kExitBadInput.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --name VALUE, --name=VALUE and --switch; positional arguments kept in order.
class Flags {
 public:
  // value_flags take a value, switches do not; anything else is a UsageError.
  Flags(int argc, char** argv, const std::set<std::string>& value_flags,
        const std::set<std::string>& switches);
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  // Parsed numbers; a value that is not one is a UsageError naming the flag.
  long long GetInt(const std::string& name, long long fallback) const;
  double GetDouble(const std::string& name, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

// The DDS domain of --domain (0 .. 232, Cyclone's range for the default port mapping), default 0.
int DomainFlag(const Flags& flags);

// Runs a process main's body and turns what it throws into a message on stderr and an exit
// code: a bad command line (UsageError, with the usage) or a bad config (ConfigError, with file
// and line) exit kExitBadInput; anything else exits 1.
template <typename F>
int GuardedMain(const char* name, const char* usage, F&& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n%s", name, e.what(), usage);
    return kExitBadInput;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
}

// SIGINT and SIGTERM set a flag that loops poll; a second signal exits at once.
void InstallStopHandlers();
bool StopRequested();
int StopSignal();  // the signal that asked to stop, 0 if none

// Seconds on a monotonic clock.
double NowSeconds();

// The folder of the running executable (from /proc/self/exe).
std::string ExecutableDir();

// The data folder (arenas/, campaigns/, default.textproto, cyclonedds.xml, idl/, scripts/):
// $BIOFORAGE_DATA_DIR if set, else share/bioforage beside the executable's bin/ (the build tree
// mirrors the installed layout).
std::string DataDir();

// The Python interpreter for plots found at configure time (BIOFORAGE_PYTHON).
std::string DefaultPython();

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_H_
