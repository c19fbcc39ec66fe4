// Mutated campaign specs through the built binary's check path, `bioforage campaign SPEC
// --dry-run`: sixty seeded mutations of the committed small specs (tests/util/
// text_mutation.h) each exit 0 (a valid spec: nothing started) or 2 (bad input, with a message
// naming a file), never another code, a crash or a hang; a dry run starts no process, so the
// campaign folder holds no run.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "tests/util/test_util.h"
#include "tests/util/text_mutation.h"

namespace bioforage {
namespace {

namespace fs = std::filesystem;

TEST(IntegrationSpecFuzzTest, MutatedSpecsExitZeroOrTwo) {
  // A dry run costs about a second here (the binary's start and the spec's load), so the
  // thousands of cases are the unit test's (tests/unit/app/config_fuzz_test.cc).
  constexpr int kCases = 60;
  const std::string specs = testing::SourceDir() + "/configs/campaigns/";
  std::vector<std::string> texts;
  for (const char* name : {"smoke", "faults", "sequence"}) {
    texts.push_back(testing::ReadFile(specs + name + ".textproto"));
  }
  testing::ScratchDir dir("spec-fuzz");
  std::mt19937_64 rng(1042);
  int ok = 0, bad = 0;
  for (int i = 0; i < kCases; ++i) {
    const std::string spec = dir.path() + "/fuzz.textproto";
    testing::WriteFile(spec, testing::MutateText(rng, texts[i % texts.size()]));
    const std::string log = dir.path() + "/log";
    const std::string out = dir.path() + "/c" + std::to_string(i);
    const int code = testing::RunCommand(
        testing::BinDir() + "/bioforage campaign " + spec + " --dry-run --out " + out, log, 60);
    if (code == kExitOk) {
      ++ok;
      EXPECT_FALSE(fs::exists(out + "/runs")) << "case " << i << ": a dry run started a run";
    } else {
      ++bad;
      EXPECT_EQ(code, kExitBadInput) << "case " << i << ":\n"
                                     << testing::ReadFile(spec) << "\n"
                                     << testing::ReadFile(log);
      EXPECT_NE(testing::ReadFile(log).find(".textproto"), std::string::npos)
          << testing::ReadFile(log);
    }
  }
  std::printf("%d specs through the binary: %d valid, %d refused\n", kCases, ok, bad);
  EXPECT_GT(ok, 0);
  EXPECT_GT(bad, 0);
}

}  // namespace
}  // namespace bioforage
