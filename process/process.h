// LEGACY, being removed by the house issue: the hand-written Flags parser and GuardedMain.
// New code uses process/flags.h (CLI11), process/signals.h, process/paths.h, core/util/clock.h.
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
#include "core/util/clock.h"
#include "process/flags.h"
#include "process/paths.h"
#include "process/signals.h"

namespace bioforage {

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

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_H_
