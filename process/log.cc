#include "process/log.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "process/flags.h"

namespace bioforage {
namespace {

constexpr const char* kPattern = "%Y-%m-%d %H:%M:%S.%e %l %n: %v";

}  // namespace

void SetupLogging(const std::string& name, const std::string& level) {
  const spdlog::level::level_enum lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw UsageError("--log-level: unknown level '" + level + "'");
  }
  // A tool that runs a command twice in one process (tests call RenderMain in-process) sets up
  // the same logger again: the new one replaces the old.
  spdlog::drop(name);
  auto logger = spdlog::stdout_logger_mt(name);
  logger->set_pattern(kPattern);
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(logger);
}

std::shared_ptr<spdlog::logger> FileLogger(const std::string& name, const std::string& path,
                                           const std::string& level) {
  auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path);
  auto logger = std::make_shared<spdlog::logger>(name, sink);
  logger->set_pattern(kPattern);
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::trace);
  return logger;
}

void LogNotes(Notes& notes, spdlog::logger* logger) {
  if (notes.empty()) return;
  spdlog::logger& out = logger != nullptr ? *logger : *spdlog::default_logger_raw();
  for (const Note& n : notes.Take()) {
    switch (n.level) {
      case Note::Level::kInfo:
        out.info("{}", n.text);
        break;
      case Note::Level::kWarn:
        out.warn("{}", n.text);
        break;
      case Note::Level::kError:
        out.error("{}", n.text);
        break;
    }
  }
}

}  // namespace bioforage
