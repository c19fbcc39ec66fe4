// WriteFileAtomically (core/util/atomic_file.h): the whole text or the old file, never a
// leftover temporary file; failures name the path.
#include "core/util/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

TEST(AtomicFileTest, ReplacesTheFileAndLeavesNoTemporary) {
  testing::ScratchDir dir("atomic");
  const std::string path = dir.path() + "/summary.json";
  WriteFileAtomically(path, "first\n");
  EXPECT_EQ(testing::ReadFile(path), "first\n");
  WriteFileAtomically(path, "second, longer\n");
  EXPECT_EQ(testing::ReadFile(path), "second, longer\n");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(e.path().filename(), "summary.json");
  }
  EXPECT_EQ(files, 1);
}

TEST(AtomicFileTest, AMissingFolderThrowsWithThePath) {
  testing::ScratchDir dir("atomic");
  const std::string path = dir.path() + "/no/such/folder/out.txt";
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path() + "/no/such/folder/out.txt"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bioforage
