// The installed tree works alone: `cmake --install` into an empty prefix, then, with the checkout
// (and the build folder inside it) hidden, `P/bin/bioforage run`, `campaign` and `report` work from
// another folder. The checkout is hidden by mounting an empty tmpfs over it in a private mount
// namespace (unshare --mount), which is what renaming it away would do, without disturbing the
// other tests that are running from it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/util/test_util.h"

namespace bioforage::testing {
namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

TEST(InstallTest, InstalledTreeRunsCampaignsAndReportsWithTheCheckoutHidden) {
  if (geteuid() != 0) GTEST_SKIP() << "hiding the checkout needs root (unshare --mount)";
  if (RunCommand("unshare --mount true") != 0) {
    GTEST_SKIP() << "unshare --mount is not available here";
  }
  ScratchDir scratch("install");
  const std::string prefix = scratch.path() + "/prefix";
  const std::string build = fs::path(BinDir()).parent_path().string();
  ASSERT_EQ(RunCommand("cmake --install " + Quote(build) + " --prefix " + Quote(prefix),
                       scratch.path() + "/install.log"),
            0)
      << ReadFile(scratch.path() + "/install.log");
  for (const char* f : {"bin/bioforage", "bin/world", "bin/agent", "bin/supervisor",
                        "share/bioforage/campaigns/smoke.textproto",
                        "share/bioforage/arenas/A1.textproto", "share/bioforage/idl/bioforage.idl",
                        "share/bioforage/scripts/report_plots.py"}) {
    EXPECT_TRUE(fs::exists(prefix + "/" + f)) << f;
  }

  // Everything below runs with the checkout (SourceDir(), build/ included) hidden.
  const std::string work = scratch.path() + "/elsewhere";
  fs::create_directories(work);
  const int domains = UniqueDomains(3);
  const std::string bin = prefix + "/bin/bioforage";
  const std::string script =
      "set -e; mount -t tmpfs none " + Quote(SourceDir()) + "; cd " + Quote(work) +
      "; test ! -e " + Quote(SourceDir() + "/configs") + "; unset BIOFORAGE_DATA_DIR; " + bin +
      " run --robots 3 --cycles 2 --quiet --domain " + std::to_string(domains) +
      " --out run1; " + bin + " campaign " + prefix +
      "/share/bioforage/campaigns/smoke.textproto --jobs 2 --first-domain " +
      std::to_string(domains + 1) + " --out camp; " + bin + " report camp";
  const std::string log = scratch.path() + "/hidden.log";
  const int rc = RunCommand("unshare --mount sh -c " + Quote(script), log);
  ASSERT_EQ(rc, 0) << ReadFile(log);

  const nlohmann::json summary = nlohmann::json::parse(ReadFile(work + "/run1/summary.json"));
  EXPECT_EQ(summary.at("cycles_completed").get<int>(), 2);
  EXPECT_TRUE(fs::exists(work + "/camp/report.md"));
  EXPECT_TRUE(fs::exists(work + "/camp/runs.csv"));
  const std::string report = ReadFile(work + "/camp/report.md");
  EXPECT_NE(report.find("Table 1"), std::string::npos);
}

}  // namespace
}  // namespace bioforage::testing
