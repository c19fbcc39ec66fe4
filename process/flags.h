// One way to read a command line, for every executable: CLI11 (Debian libcli11-dev).
//
//   flags::App app("world: owns the Bullet world ...", "world");
//   CommonFlags common;
//   AddCommonFlags(app, "world", &common);         // --version, --log-level
//   std::string config; int domain = 0;
//   AddConfigFlag(app, &config);
//   AddDomainFlag(app, &domain);
//   app.add_option("--stats", stats, "...")->type_name("FILE");
//   return RunApp(app, common, argc, argv, [&] { ...; return kExitOk; });
//
// --help prints every flag with its unit and default and exits 0; --version prints
// "NAME 0.2.0 (commit 1a2b3c4d5e6f)" and exits 0; a bad command line prints what is wrong and
// exits kExitBadInput (2).
//
// flags::App is CLI11's App behind a narrow wall, with CLI11's own method names (add_option,
// check, type_name, ...): CLI11 2.1.2 is header-only, and every unit that included it spent
// about 6 s of its compile parsing, instantiating and optimising the same parser; now only
// flags.cc includes <CLI/CLI.hpp>, and the rest see the declarations below. A tool that needs
// more of CLI11 than this includes <CLI/CLI.hpp> itself and reaches the parser with native().
#ifndef BIOFORAGE_PROCESS_FLAGS_H_
#define BIOFORAGE_PROCESS_FLAGS_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "core/proto/config.pb.h"

namespace CLI {
class App;
class Option;
class Validator;
}  // namespace CLI

namespace bioforage {

namespace flags {

// A bad command line, as App::parse reports it (the message names the flag).
class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A flag whose value is refused after parsing (in a parse_complete_callback): "FLAG: why".
class ValidationError : public ParseError {
 public:
  ValidationError(const std::string& flag, const std::string& why)
      : ParseError(flag + ": " + why) {}
};

// A check on a flag's value (CLI::Validator).
class Validator {
 public:
  explicit Validator(std::shared_ptr<const CLI::Validator> impl) : impl_(std::move(impl)) {}
  const CLI::Validator& native() const { return *impl_; }

 private:
  std::shared_ptr<const CLI::Validator> impl_;
};

Validator Range(int min, int max);  // min <= value <= max
Validator Range(double min, double max);
Validator IsMember(std::vector<std::string> values);
extern const Validator PositiveNumber;     // > 0
extern const Validator NonNegativeNumber;  // >= 0
extern const Validator NonEmpty;           // not ""
extern const Validator ExistingFile;
extern const Validator ExistingDirectory;

// One flag or positional argument (CLI::Option); every setter returns the option, for chaining.
class Option {
 public:
  explicit Option(CLI::Option* impl) : impl_(impl) {}
  Option* check(const Validator& validator);
  Option* type_name(const std::string& name);
  Option* default_str(const std::string& text);
  Option* capture_default_str();
  Option* required();
  Option* excludes(Option* other);
  Option* needs(Option* other);
  Option* delimiter(char c);
  Option* allow_extra_args(bool allow);
  // How many times it was given.
  size_t count() const;
  CLI::Option& native() { return *impl_; }

 private:
  CLI::Option* impl_;
};

// A command line (CLI::App), or a subcommand of one.
class App {
 public:
  App(const std::string& description, const std::string& name);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  Option* add_option(const std::string& name, int& value, const std::string& help = "");
  Option* add_option(const std::string& name, int64_t& value, const std::string& help = "");
  Option* add_option(const std::string& name, long long& value, const std::string& help = "");
  Option* add_option(const std::string& name, uint64_t& value, const std::string& help = "");
  Option* add_option(const std::string& name, double& value, const std::string& help = "");
  Option* add_option(const std::string& name, std::string& value, const std::string& help = "");
  Option* add_option(const std::string& name, std::vector<int>& value,
                     const std::string& help = "");
  Option* add_option(const std::string& name, std::vector<std::string>& value,
                     const std::string& help = "");
  Option* add_flag(const std::string& name, bool& value, const std::string& help = "");
  App* add_subcommand(const std::string& name, const std::string& help);
  void require_subcommand(int n);
  void footer(const std::string& text);
  // Runs after the whole command line is parsed, before RunApp's body; may throw
  // ValidationError.
  void parse_complete_callback(std::function<void()> callback);

  // Throws ParseError (help and version requests included: RunApp handles those).
  void parse(int argc, char** argv);
  // How many times the flag `name` was given; whether this subcommand was.
  size_t count(const std::string& name) const;
  bool parsed() const;
  std::string get_name() const;
  CLI::App& native() { return *impl_; }

 private:
  explicit App(CLI::App* sub);
  Option* Keep(CLI::Option* option);

  std::unique_ptr<CLI::App> owned_;  // the root's parser; a subcommand's belongs to its root
  CLI::App* impl_;
  std::vector<std::unique_ptr<Option>> options_;
  std::vector<std::unique_ptr<App>> subcommands_;
};

}  // namespace flags

// A bad command line found after parsing (a combination of flags the parser cannot check); RunApp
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
void AddCommonFlags(flags::App& app, const std::string& name, CommonFlags* common);
// --config FILE (the experiment; default: the embedded default experiment).
void AddConfigFlag(flags::App& app, std::string* path);
// --domain D, the DDS domain id, 0..232 (Cyclone's range for the default port mapping).
flags::Option* AddDomainFlag(flags::App& app, int* domain, const std::string& default_text = "0");

// The experiment at `path` (validated), or the embedded default when `path` is empty.
config::Experiment LoadConfigOrDefault(const std::string& path);

// Parses the command line, sets up logging (process/log.h), then runs body. Exit codes:
// --help / --version 0; a parse error or UsageError kExitBadInput with the message; a
// ConfigError kExitBadInput with "file:line: message"; any other exception kExitFailure with
// its message; otherwise what body returns.
int RunApp(flags::App& app, const CommonFlags& common, int argc, char** argv,
           const std::function<int()>& body);

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_FLAGS_H_
