// bioforage run --only / --ids: which parts a host starts, bad values refused naming the flag,
// the command line printed for the other hosts, and when a part without the supervisor is over.
#include "app/cli/run_parts.h"

#include <gtest/gtest.h>

#include "core/exit_codes.h"
#include "process/flags.h"

namespace bioforage::cli {
namespace {

RunParts Parse(std::vector<std::string> args, int robots = 4, bool domain = true) {
  flags::App app("t", "t");
  RunPartFlags flags;
  AddRunPartFlags(app, &flags);
  std::vector<const char*> argv = {"t"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  return ResolveRunParts(flags, robots, domain);
}

// The message of the UsageError Parse throws, or "".
std::string Refusal(std::vector<std::string> args, bool domain = true) {
  try {
    Parse(std::move(args), 4, domain);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(RunPartsTest, WithoutOnlyTheWholeRunAndWithOnlyThePartsNamed) {
  const RunParts whole = Parse({}, 3, false);
  EXPECT_TRUE(whole.whole && whole.world && whole.supervisor);
  EXPECT_EQ(whole.agents, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(whole.Describe(), "the whole run");
  const RunParts ws = Parse({"--only", "world,supervisor"}, 4, false);
  EXPECT_TRUE(ws.world && ws.supervisor && !ws.whole);
  EXPECT_TRUE(ws.agents.empty());
  EXPECT_EQ(ws.Describe(), "world, supervisor");
  const RunParts agents = Parse({"--only", "agents", "--ids", "3,2"});
  EXPECT_FALSE(agents.world || agents.supervisor);
  EXPECT_EQ(agents.agents, (std::vector<int>{2, 3}));
  EXPECT_EQ(agents.Describe(), "agents 2, 3");
  NetworkFlags net;
  net.resolved.own_address = "10.1.0.1";
  net.resolved.peers = {"10.1.0.2"};
  EXPECT_EQ(OtherHostsHint(ws, 4, 7, net),
            "bioforage run --only agents --ids 0,1,2,3 --domain 7 --peers 10.1.0.1,...");
  EXPECT_EQ(OtherHostsHint(whole, 4, 7, net), "");
}

TEST(RunPartsTest, BadValuesNameTheFlag) {
  EXPECT_NE(Refusal({"--only", "worlds"}).find("--only worlds: no part 'worlds'"),
            std::string::npos);
  EXPECT_NE(Refusal({"--only", "agents", "--ids", "4"}).find("--ids 4"), std::string::npos);
  EXPECT_NE(Refusal({"--only", "agents", "--ids", "x"}).find("'x'"), std::string::npos);
  EXPECT_NE(Refusal({"--only", "world", "--ids", "1"}).find("needs --only agents"),
            std::string::npos);
  EXPECT_NE(Refusal({"--only", "agents"}, false).find("needs --domain"), std::string::npos);
}

TEST(RunPartsTest, APartWithoutTheSupervisorEndsWithItsLastProcess) {
  NetworkFlags net;
  PartFollower ok(Parse({"--only", "agents", "--ids", "0,1"}), net, 7, 4);
  EXPECT_EQ(ok.OnEnded(kExitOk, 2), -1);
  EXPECT_EQ(ok.OnEnded(kExitOk, 2), kExitOk);
  PartFollower failed(Parse({"--only", "agents", "--ids", "0,1"}), net, 7, 4);
  EXPECT_EQ(failed.OnEnded(kExitFailure, 2), -1);
  EXPECT_EQ(failed.OnEnded(kExitOk, 2), kExitFailure);
  PartFollower refused(Parse({"--only", "agents", "--ids", "0,1"}), net, 7, 4);
  EXPECT_EQ(refused.OnEnded(kExitFailure, 2), -1);
  EXPECT_EQ(refused.OnEnded(kExitBadInput, 2), kExitBadInput);
}

}  // namespace
}  // namespace bioforage::cli
