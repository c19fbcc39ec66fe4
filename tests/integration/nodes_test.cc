// The three node executables' command lines: --help and --version exit 0 and say what they
// should; a bad flag value exits 2 naming the flag. No DDS traffic: nothing here starts a run.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;

struct Node {
  std::string name;
  std::vector<std::string> flags;  // every flag the node takes, besides --help and --version
};

const std::vector<Node>& Nodes() {
  static const std::vector<Node> nodes = {
      {"world",
       {"--config", "--domain", "--realtime", "--camera-png-dir", "--camera-png-every",
        "--log-every", "--log-level", "--peers", "--interface"}},
      {"agent",
       {"--id", "--config", "--domain", "--state", "--log-level", "--peers", "--interface"}},
      {"supervisor", {"--config", "--domain", "--out", "--log-level", "--peers", "--interface"}},
  };
  return nodes;
}

// Runs BinDir()/command; returns the exit code and sets *output to stdout + stderr.
int RunNode(const std::string& command, std::string* output) {
  ScratchDir dir("nodes");
  const std::string log = dir.path() + "/out.log";
  const int rc = RunCommand(BinDir() + "/" + command, log);
  *output = ReadFile(log);
  return rc;
}

TEST(IntegrationNodesTest, HelpExitsZeroAndListsEveryFlag) {
  for (const Node& node : Nodes()) {
    std::string out;
    ASSERT_EQ(RunNode(node.name + " --help", &out), 0) << node.name << "\n" << out;
    EXPECT_NE(out.find("Usage: " + node.name), std::string::npos) << out;
    for (const std::string& flag : node.flags) {
      EXPECT_NE(out.find(flag), std::string::npos) << node.name << " --help lacks " << flag;
    }
    EXPECT_NE(out.find("--domain D:INT in [0 - 232]=0"), std::string::npos) << out;
  }
  // Defaults and units.
  std::string out;
  ASSERT_EQ(RunNode("world --help", &out), 0);
  EXPECT_NE(out.find("--log-every K:NONNEGATIVE=2000"), std::string::npos) << out;
  EXPECT_NE(out.find("--camera-png-every K:NONNEGATIVE=0"), std::string::npos) << out;
  EXPECT_NE(out.find("every K ticks"), std::string::npos) << out;
  ASSERT_EQ(RunNode("agent --help", &out), 0);
  EXPECT_NE(out.find("--id N REQUIRED"), std::string::npos) << out;
  ASSERT_EQ(RunNode("supervisor --help", &out), 0);
  EXPECT_NE(out.find("--out DIR REQUIRED"), std::string::npos) << out;
}

TEST(IntegrationNodesTest, VersionPrintsTheVersionAndTheCommit) {
  for (const Node& node : Nodes()) {
    std::string out;
    ASSERT_EQ(RunNode(node.name + " --version", &out), 0) << node.name << "\n" << out;
    EXPECT_TRUE(std::regex_search(
        out, std::regex("^" + node.name + " [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit [0-9a-z-]+\\)\n")))
        << out;
  }
}

TEST(IntegrationNodesTest, BadFlagValuesExitTwoNamingTheFlag) {
  struct Case {
    std::string command, flag;
  };
  const std::vector<Case> cases = {
      {"world --domain 999", "--domain"},
      {"world --log-every -1", "--log-every"},
      {"world --camera-png-every x", "--camera-png-every"},
      {"world --log-level loud", "--log-level"},
      {"world --bogus", "--bogus"},
      {"agent --id 99", "--id"},
      {"agent --id 0 --domain -1", "--domain"},
      {"agent", "--id"},
      {"supervisor --domain 5", "--out"},
      {"supervisor --out /tmp --domain 233", "--domain"},
      {"world --interface nosuchif0", "nosuchif0"},
      {"agent --id 0 --interface nosuchif0", "--interface"},
      {"supervisor --out /tmp --peers no-such-host.invalid", "no-such-host.invalid"},
      {"agent --id 0 --peers 127.0.0.1 --interface 192.0.2.1", "--interface"},
  };
  for (const Case& c : cases) {
    std::string out;
    EXPECT_EQ(RunNode(c.command, &out), 2) << c.command << "\n" << out;
    EXPECT_NE(out.find(c.flag), std::string::npos) << c.command << "\n" << out;
  }
  std::string out;
  ASSERT_EQ(RunNode("agent --id 99", &out), 2);
  EXPECT_NE(out.find("--id must be in 0..3"), std::string::npos) << out;
}

}  // namespace
}  // namespace bioforage
