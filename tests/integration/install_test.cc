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
  for (const char* f :
       {"bin/bioforage", "bin/world", "bin/agent", "bin/supervisor",
        "share/bioforage/campaigns/smoke.textproto", "share/bioforage/arenas/A1.textproto",
        "share/bioforage/idl/bioforage.idl", "share/bioforage/scripts/report_plots.py"}) {
    EXPECT_TRUE(fs::exists(prefix + "/" + f)) << f;
  }

  // Everything below runs with the checkout (SourceDir(), build/ included) hidden.
  const std::string work = scratch.path() + "/elsewhere";
  fs::create_directories(work);
  // The installed smoke campaign is checked whole (--dry-run: every run's config, its arenas
  // from share/bioforage) and run with 2 Rw cycles a run, not 12: its 8 runs (both arenas, 3
  // and 4 robots, both alphas) start from the installed tree all the same, in a quarter of the
  // time. The 12-cycle campaign itself is integration_campaign_test's.
  const std::string smoke = prefix + "/share/bioforage/campaigns/smoke.textproto";
  WriteFile(work + "/smoke-2.textproto",
            ReplaceOnce(ReadFile(smoke), "\ncycles: 12\n", "\ncycles: 2\n"));
  const int domains = UniqueDomains(3);
  const std::string bin = prefix + "/bin/bioforage";
  const std::string script =
      "set -e; mount -t tmpfs none " + Quote(SourceDir()) + "; cd " + Quote(work) + "; test ! -e " +
      Quote(SourceDir() + "/configs") + "; unset BIOFORAGE_DATA_DIR; " + bin +
      " run --robots 3 --cycles 2 --quiet --domain " + std::to_string(domains) + " --out run1; " +
      bin + " campaign " + smoke + " --dry-run --out dry; " + bin +
      " campaign smoke-2.textproto --jobs 2 --first-domain " + std::to_string(domains + 1) +
      " --out camp; " + bin + " report camp";
  const std::string log = scratch.path() + "/hidden.log";
  const int rc = RunCommand("unshare --mount sh -c " + Quote(script), log);
  ASSERT_EQ(rc, 0) << ReadFile(log);

  const nlohmann::json summary = nlohmann::json::parse(ReadFile(work + "/run1/summary.json"));
  EXPECT_EQ(summary.at("cycles_completed").get<int>(), 2);
  EXPECT_TRUE(fs::exists(work + "/camp/report.md"));
  EXPECT_TRUE(fs::exists(work + "/camp/runs.csv"));
  const std::string report = ReadFile(work + "/camp/report.md");
  EXPECT_NE(report.find("Table 1"), std::string::npos);
  EXPECT_NE(report.find("Runs: 8 complete; 0 incomplete"), std::string::npos) << report;
  EXPECT_NE(ReadFile(log).find("dry run: 8 runs of 96 Rw"), std::string::npos) << ReadFile(log);
}

}  // namespace
}  // namespace bioforage::testing
