// CreateOutputDir (process/paths.h): an output folder that cannot be made or written into is bad
// input (UsageError, exit 2) naming the flag, the folder and the system's reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "process/flags.h"
#include "process/paths.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

std::string ErrorOf(const std::string& dir) {
  try {
    CreateOutputDir(dir, "--out");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputDirTest, CreatesTheFolderAndItsParents) {
  testing::ScratchDir scratch("outdir");
  const std::string dir = scratch.path() + "/a/b";
  CreateOutputDir(dir, "--out");
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  CreateOutputDir(dir, "--out");  // it exists: nothing to do
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(OutputDirTest, AnEmptyOrUncreatableFolderNamesTheFlagAndTheReason) {
  EXPECT_EQ(ErrorOf(""), "--out: an empty folder name");
  const std::string under_file = ErrorOf("/dev/null/x");
  EXPECT_EQ(under_file.rfind("--out /dev/null/x: cannot create /dev/null/x: ", 0), 0u)
      << under_file;
  EXPECT_NE(under_file.find("Not a directory"), std::string::npos) << under_file;
  const std::string read_only = ErrorOf("/proc/bioforage-out");
  EXPECT_EQ(read_only.rfind("--out /proc/bioforage-out: cannot create", 0), 0u) << read_only;
}

}  // namespace
}  // namespace bioforage
