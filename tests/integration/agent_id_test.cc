// Two agents started with one id: the second is refused (exit 2) with a message naming
// both, the first keeps its robot. No world is needed: the agents see each other's DDS
// participants (agent/agent_claim.h). Each test on its own domain; every process is a Child.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "core/exit_codes.h"
#include "process/child.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

TEST(IntegrationAgentIdTest, ASecondAgentWithALiveIdIsRefusedNamingBoth) {
  testing::ScratchDir dir("agent_id");
  const std::string d = std::to_string(testing::UniqueDomain());
  const std::string bin = testing::BinDir() + "/agent";
  Child first = testing::Start({bin, "--id", "1", "--domain", d}, dir.path() + "/first.log");
  ASSERT_TRUE(testing::WaitForText(dir.path() + "/first.log", "waiting for the world", 20, &first))
      << testing::ReadFile(dir.path() + "/first.log");
  Child second = testing::Start({bin, "--id", "1", "--domain", d}, dir.path() + "/second.log");
  // Refused once the first has been seen for agent_timeout_s + 3 s (6 s by default).
  ASSERT_TRUE(second.Wait(std::chrono::seconds(30)))
      << testing::ReadFile(dir.path() + "/second.log");
  EXPECT_EQ(second.exit_code(), kExitBadInput);
  const std::string pid1 = std::to_string(first.pid()), pid2 = std::to_string(second.pid());
  const std::string said = testing::ReadFile(dir.path() + "/second.log");
  EXPECT_NE(said.find("refused: agent 1 already runs on host"), std::string::npos) << said;
  EXPECT_NE(said.find("pid " + pid1), std::string::npos) << said;
  EXPECT_NE(said.find("pid " + pid2), std::string::npos) << said;
  EXPECT_TRUE(first.Running());
  EXPECT_TRUE(testing::WaitForText(dir.path() + "/first.log", "a second agent 1", 10, &first))
      << testing::ReadFile(dir.path() + "/first.log");
}

}  // namespace
}  // namespace bioforage
