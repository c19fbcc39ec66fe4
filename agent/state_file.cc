#include "agent/state_file.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <filesystem>

#include "core/config.h"
#include "core/util/atomic_file.h"

namespace bioforage::agent {

bool SaveStateFile(const AgentStep& step, const std::string& path) {
  try {
    WriteFileAtomically(path, step.SaveState());
    return true;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return false;
  }
}

bool LoadStateFile(AgentStep& step, const std::string& path) {
  if (!std::filesystem::exists(path)) return false;
  step.LoadState(ReadFileOrThrow(path), path);
  return true;
}

}  // namespace bioforage::agent
