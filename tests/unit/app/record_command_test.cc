// `bioforage record` in process (app/cli/commands.h): an entry with nothing set or of an unknown
// kind, checksummed, is skipped with a warning (exit 0, never a signal); a record holding only its
// header says so (exit 0); an empty file or one with no whole entry is no record (exit 2).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "core/exit_codes.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

std::string HeaderFrame() {
  record::RecordEntry e;
  e.mutable_header()->set_format("bioforage-record/1");
  e.mutable_header()->mutable_config()->set_robots(3);
  return FrameEntry(e);
}

struct Result {
  int code;
  std::string out, err;
};

Result Record(const std::string& path) {
  std::vector<std::string> args = {"record", path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = cli::RecordMain(static_cast<int>(argv.size()), argv.data());
  Result r{code, ::testing::internal::GetCapturedStdout(), ""};
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

TEST(RecordCommandTest, AnEmptyOrUnknownEntryIsSkippedWithAWarning) {
  testing::ScratchDir dir("record_command");
  const std::string path = dir.path() + "/run.pb";
  record::RecordEntry cycle;
  cycle.mutable_cycle()->set_cycle(1);
  // Field 15, length-delimited: a kind of a newer release.
  for (const std::string& payload : {std::string(), std::string("\x7a\x02hi", 4)}) {
    testing::WriteFile(path, HeaderFrame() + testing::RecordFrame(payload) + FrameEntry(cycle));
    const Result r = Record(path);
    EXPECT_EQ(r.code, kExitOk) << r.err;
    EXPECT_NE(r.out.find("header {"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("cycle { cycle: 1 }"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("1 entry(ies) of no kind this build knows"), std::string::npos) << r.err;
  }
}

TEST(RecordCommandTest, AHeaderAndOneEmptyEntryExitsZero) {
  testing::ScratchDir dir("record_command");
  const std::string path = dir.path() + "/run.pb";
  testing::WriteFile(path, HeaderFrame() + testing::RecordFrame(""));
  const Result r = Record(path);
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.err.find("holds only its header"), std::string::npos) << r.err;
}

TEST(RecordCommandTest, EmptyRecordsSaySo) {
  testing::ScratchDir dir("record_command");
  const std::string path = dir.path() + "/run.pb";
  testing::WriteFile(path, HeaderFrame());
  Result r = Record(path);
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.err.find("holds only its header: no entries recorded"), std::string::npos) << r.err;
  testing::WriteFile(path, "");
  r = Record(path);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("is not a record: it is empty (0 bytes)"), std::string::npos) << r.err;
  testing::WriteFile(path, HeaderFrame().substr(0, 20));  // the run died writing its header
  r = Record(path);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("holds no whole entry"), std::string::npos) << r.err;
  testing::WriteFile(path, testing::RecordFrame(""));  // an empty entry first: no header
  r = Record(path);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("no header first"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace bioforage
