#include "process/paths.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "process/flags.h"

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

void CreateOutputDir(const std::string& dir, const std::string& flag) {
  if (dir.empty()) throw UsageError(flag + ": an empty folder name");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UsageError(flag + " " + dir + ": cannot create " + dir + ": " + ec.message());
  // An existing folder may still refuse files (read-only): try one.
  const std::filesystem::path probe = std::filesystem::path(dir) / ".bioforage-write-test";
  if (FILE* f = std::fopen(probe.c_str(), "w")) {
    std::fclose(f);
    std::filesystem::remove(probe, ec);
  } else {
    throw UsageError(flag + " " + dir + ": cannot write into " + dir + ": " + std::strerror(errno));
  }
}

}  // namespace bioforage
