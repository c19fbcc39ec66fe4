// Logging for every process: spdlog (Debian libspdlog-dev) to stdout, with a timestamp, the
// level and the process name: "2026-12-13 04:01:02.345 info world: agent 2 joined at tick 0".
// Use spdlog::info / warn / error / debug directly after SetupLogging.
#ifndef BIOFORAGE_PROCESS_LOG_H_
#define BIOFORAGE_PROCESS_LOG_H_

#include <memory>
#include <string>

#include "core/util/notes.h"

namespace spdlog {
class logger;
}

namespace bioforage {

// Installs the default logger named `name` at `level` (trace, debug, info, warn, error, off).
// Throws UsageError for an unknown level. Messages are flushed at once (logs are read live and
// survive a killed process). Calling it again replaces the logger.
void SetupLogging(const std::string& name, const std::string& level);

// A logger named `name` that appends to the file `path` in the same pattern, flushed at once (the
// one-process executor gives each step the log file its process would have had). Throws
// std::runtime_error (spdlog's) if the file cannot be opened.
std::shared_ptr<spdlog::logger> FileLogger(const std::string& name, const std::string& path,
                                           const std::string& level = "info");

// Writes a step's notes (core/util/notes.h) to `logger` (the default logger if null).
void LogNotes(Notes& notes, spdlog::logger* logger = nullptr);

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_LOG_H_
