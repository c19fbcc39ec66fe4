// The demo's promise: the embedded default, run with --until-stable, ends "stable" before its
// cap, its closing summary names a solution in the paper's notation, and summary.json and the
// record say when that solution emerged. One real run (60 Rw cycles, 20 s here).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "core/exit_codes.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

namespace t = bioforage::testing;

constexpr int kWindow = 20;
constexpr int kCap = 150;

TEST(DemoTest, UntilStableEndsStableBeforeTheCapWithTheSolutionAndItsEmergence) {
  t::ScratchDir dir("demo");
  const std::string out = dir.path() + "/run";
  const std::string log = dir.path() + "/launcher.log";
  const int code = t::RunCommand(
      t::BinDir() + "/bioforage run --until-stable " + std::to_string(kWindow) + " --cycles " +
          std::to_string(kCap) + " --out " + out + " --domain " + std::to_string(t::UniqueDomain()),
      log, 400);
  const std::string printed = t::ReadFile(log);
  ASSERT_EQ(code, kExitOk) << printed;

  const nlohmann::json s = t::ReadJson(out + "/summary.json");
  EXPECT_EQ(s["end_reason"], "stable");
  const int cycles = s["cycles_completed"];
  EXPECT_LT(cycles, kCap);
  EXPECT_GE(cycles, kWindow);
  EXPECT_EQ(s["until_stable_cycles"], kWindow);
  const nlohmann::json& stable = s["stable"];
  EXPECT_TRUE(stable["stable"].get<bool>());
  EXPECT_EQ(stable["window"], kWindow);
  const int since = stable["since_cycle"];
  EXPECT_EQ(since, cycles - kWindow + 1);  // the stretch that ended the run is exactly W long
  EXPECT_EQ(stable["length_cycles"], kWindow);

  // The paper's notation: R_X or R_{X,Y,...} per robot, joined by " - ".
  const std::string solution = stable["solution"];
  const std::regex notation(R"(R_(\w|\{\w(,\w)+\})( - R_(\w|\{\w(,\w)+\}))*)");
  EXPECT_TRUE(std::regex_match(solution, notation)) << solution;
  EXPECT_NE(printed.find("run ended: stable, after " + std::to_string(cycles) + " of " +
                         std::to_string(kCap) + " Rw cycles"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("solution: " + solution + ", emerged at cycle " + std::to_string(since)),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("final thresholds"), std::string::npos) << printed;
  EXPECT_NE(printed.find("solution so far: "), std::string::npos) << printed;

  // The pictures and the page, drawn at the end of the run, all in C++ (no Python).
  for (const char* f : {"thresholds.png", "rw_time.png", "topdown.png", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f << "\n" << printed;
  }

  // The record's end says the same.
  record::End end;
  ReadRecord(out + "/run.pb", [&](const record::RecordEntry& e) {
    if (e.has_end()) end = e.end();
  });
  EXPECT_EQ(end.reason(), "stable");
  EXPECT_EQ(end.stable_window(), kWindow);
  EXPECT_EQ(end.stable_since_cycle(), since);
  EXPECT_EQ(end.cycles_completed(), cycles);
}

}  // namespace
}  // namespace bioforage
