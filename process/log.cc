#include "process/log.h"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "process/flags.h"

namespace bioforage {

void SetupLogging(const std::string& name, const std::string& level) {
  const spdlog::level::level_enum lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw UsageError("--log-level: unknown level '" + level + "'");
  }
  // A tool that runs a command twice in one process (tests call RenderMain in-process) sets up
  // the same logger again: the new one replaces the old.
  spdlog::drop(name);
  auto logger = spdlog::stdout_logger_mt(name);
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %l %n: %v");
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(logger);
}

}  // namespace bioforage
