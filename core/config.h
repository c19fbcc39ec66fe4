// Loading and validating experiment configs (bioforage.config.Experiment, Protobuf text format).
// Validation happens once, here; everything downstream trusts the config it is given.
#ifndef BIOFORAGE_CONFIG_H_
#define BIOFORAGE_CONFIG_H_

#include <stdexcept>
#include <string>

#include "core/exit_codes.h"
#include "core/proto/config.pb.h"

namespace bioforage {

// A config that cannot be used. Processes print it as "file:line: message" and exit with code 2.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when no line applies
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

// Parses and validates text; `name` is used in errors as the file name.
config::Experiment ParseExperiment(const std::string& text, const std::string& name);
// Reads, parses and validates a file.
config::Experiment LoadExperiment(const std::string& path);
// The embedded default experiment (configs/default.textproto, compiled in).
config::Experiment DefaultExperiment();
const std::string& DefaultExperimentText();

// Validates a config that did not come from text (e.g. after command-line overrides); errors
// name `origin` with line 0.
void ValidateExperiment(const config::Experiment& experiment, const std::string& origin);

// Text format of a config with every field, defaults included, so a run's folder shows all.
std::string ExperimentToText(const config::Experiment& experiment);
// The config with every field's default written out, as a record's header keeps it: a record
// then says the model it ran even after a default changes (a proto2 field left unset reads as
// whatever default the reader's build has).
config::Experiment WithDefaultsWritten(const config::Experiment& experiment);

// Reads a whole file; throws ConfigError(path, 0, ...) if it cannot.
std::string ReadFileOrThrow(const std::string& path);

}  // namespace bioforage

#endif  // BIOFORAGE_CONFIG_H_
