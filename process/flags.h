// One way to read a command line, for every executable: CLI11 (Debian libcli11-dev).
//
//   CLI::App app("world: owns the Bullet world ...", "world");
//   CommonFlags common;
//   AddCommonFlags(app, "world", &common);         // --version, --log-level
//   std::string config; int domain = 0;
//   AddConfigFlag(app, &config);
//   AddDomainFlag(app, &domain);
//   return RunApp(app, common, argc, argv, [&] { ...; return kExitOk; });
//
// --help prints every flag with its unit and default and exits 0; --version prints
// "NAME 0.2.0 (commit 1a2b3c4d5e6f)" and exits 0; a bad command line prints what is wrong and
// exits kExitBadInput (2).
#ifndef BIOFORAGE_PROCESS_FLAGS_H_
#define BIOFORAGE_PROCESS_FLAGS_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "core/exit_codes.h"
#include "core/proto/config.pb.h"

namespace bioforage {

// A bad command line found after parsing (a combination of flags CLI11 cannot check); RunApp
// prints it and exits kExitBadInput.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "NAME 0.2.0 (commit 1a2b3c4d5e6f)": the CMake project version and the git commit built.
std::string VersionLine(const std::string& name);

struct CommonFlags {
  std::string name;                // the executable's name in messages and logs
  std::string log_level = "info";  // trace, debug, info, warn, error, off
};

// --version and --log-level LEVEL.
void AddCommonFlags(CLI::App& app, const std::string& name, CommonFlags* common);
// --config FILE (the experiment; default: the embedded default experiment).
void AddConfigFlag(CLI::App& app, std::string* path);
// --domain D, the DDS domain id, 0..232 (Cyclone's range for the default port mapping).
CLI::Option* AddDomainFlag(CLI::App& app, int* domain, const std::string& default_text = "0");

// The experiment at `path` (validated), or the embedded default when `path` is empty.
config::Experiment LoadConfigOrDefault(const std::string& path);

// Parses the command line, sets up logging (process/log.h), then runs body. Exit codes:
// --help / --version 0; a parse error or UsageError kExitBadInput with the message; a
// ConfigError kExitBadInput with "file:line: message"; any other exception kExitFailure with
// its message; otherwise what body returns.
int RunApp(CLI::App& app, const CommonFlags& common, int argc, char** argv,
           const std::function<int()>& body);

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_FLAGS_H_
