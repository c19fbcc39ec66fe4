// scripts/compose-demo end to end (docs/deploy.md "Containers"): the image built FROM
// scratch from this build, the world, the supervisor and four agents in containers on an
// internal compose network, agent-2 killed mid-run and started again. Checks the demo's exit,
// that the world saw agent 2 leave and rejoin, and the run's summary.json. The compose project
// and its network are removed by the script, even on failure; a dockerd the script had to start
// is stopped (--stop-engine). scripts/deps test installs docker.io and docker-compose, so
// ./scripts/test runs it on a clean machine; skipped with a message where no engine runs and none
// can be started (not root, docker.io or docker-compose missing, dockerd refused).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::ReadFile;
using bioforage::testing::RunCommand;

constexpr int kCycles = 60;  // 10-25 s of run here: room for the kill and the rejoin

TEST(IntegrationCompose, DemoRunsKillsAndRejoinsAgent2) {
  const bool engine_runs = RunCommand("docker info >/dev/null 2>&1", "", 30) == 0;
  if (!engine_runs) {
    if (::geteuid() != 0) GTEST_SKIP() << "no Docker engine runs and starting one needs root";
    if (RunCommand("command -v dockerd >/dev/null && command -v docker-compose >/dev/null") != 0) {
      GTEST_SKIP() << "docker.io or docker-compose is not installed (scripts/compose-demo "
                   << "installs them: apt-get install docker.io docker-compose)";
    }
  } else if (RunCommand("command -v docker-compose >/dev/null") != 0) {
    GTEST_SKIP() << "docker-compose is not installed (apt-get install docker-compose)";
  }
  bioforage::testing::ScratchDir dir("int-compose");
  const std::string out = dir.path() + "/run";
  const std::string log = dir.path() + "/demo.log";
  const std::string build = fs::path(bioforage::testing::BinDir()).parent_path().string();
  const int rc =
      RunCommand("BIOFORAGE_BUILD_DIR='" + build + "' '" + bioforage::testing::SourceDir() +
                     "/scripts/compose-demo' " + "--cycles " + std::to_string(kCycles) +
                     " --stop-engine --out '" + out + "'",
                 log, 480);
  const std::string text = ReadFile(log);
  if (rc != 0 && text.find("dockerd did not start") != std::string::npos) {
    GTEST_SKIP() << "a Docker engine cannot be started here:\n" << text;
  }
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("docker kill agent-2"), std::string::npos) << text;
  EXPECT_TRUE(text.find("agent 2 is gone") != std::string::npos ||
              text.find("agent 2 silent") != std::string::npos)
      << text;
  EXPECT_NE(text.find("docker start agent-2"), std::string::npos) << text;
  // Joined again mid-run (the first join of each agent is at tick -1, before the start).
  EXPECT_TRUE(std::regex_search(text, std::regex("agent 2 (joined|is back) at tick [1-9]")))
      << text;
  const auto summary = bioforage::testing::ReadJson(out + "/summary.json");
  EXPECT_EQ(summary.value("cycles_completed", -1), kCycles) << summary.dump(2);
  for (const char* f : {"events.csv", "run.pb", "logs/world.log", "logs/agent-2.log"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
}

}  // namespace
}  // namespace bioforage
