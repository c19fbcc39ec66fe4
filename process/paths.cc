#include "process/paths.h"

#include <cstdlib>
#include <filesystem>

namespace bioforage {

std::string ExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().string();
}

std::string DataDir() {
  if (const char* env = std::getenv("BIOFORAGE_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return (std::filesystem::path(ExecutableDir()) / BIOFORAGE_BIN_TO_DATA)
      .lexically_normal()
      .string();
}

std::string DefaultPython() { return BIOFORAGE_PYTHON; }

}  // namespace bioforage
