// --peers / --interface: names resolved at start, bad values refused naming the flag. Uses only
// this host's loopback interface (no packet is sent: a UDP connect only picks a route).
#include "process/network_flags.h"

#include <gtest/gtest.h>

#include "process/flags.h"

namespace bioforage {
namespace {

int Parse(std::vector<std::string> args, NetworkFlags* net, std::string* error) {
  flags::App app("t", "t");
  AddNetworkFlags(app, net);
  std::vector<const char*> argv = {"t"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const flags::ParseError& e) {
    *error = e.what();
    return kExitBadInput;
  }
  return kExitOk;
}

TEST(NetworkFlagsTest, WithoutFlagsEverythingStaysEmpty) {
  NetworkFlags net;
  std::string error;
  ASSERT_EQ(Parse({}, &net, &error), kExitOk) << error;
  EXPECT_FALSE(net.given());
  EXPECT_TRUE(net.resolved.peers.empty());
  EXPECT_TRUE(net.resolved.own_address.empty());
  EXPECT_EQ(net.Describe(), "loopback");
  EXPECT_TRUE(net.AsArgs().empty());
}

TEST(NetworkFlagsTest, PeersAreResolvedAndTheInterfaceTowardThemFound) {
  NetworkFlags net;
  std::string error;
  ASSERT_EQ(Parse({"--peers", "localhost,127.0.0.1"}, &net, &error), kExitOk) << error;
  EXPECT_EQ(net.resolved.peers, (std::vector<std::string>{"127.0.0.1", "127.0.0.1"}));
  EXPECT_EQ(net.resolved.own_address, "127.0.0.1");
  EXPECT_EQ(net.resolved.interface, "127.0.0.1");
  EXPECT_FALSE(net.interface_name.empty());
  EXPECT_EQ(net.AsArgs(), (std::vector<std::string>{"--peers", "localhost,127.0.0.1"}));
}

TEST(NetworkFlagsTest, AnInterfaceByNameGivesItsAddress) {
  NetworkFlags net;
  std::string error;
  ASSERT_EQ(Parse({"--interface", "lo"}, &net, &error), kExitOk) << error;
  EXPECT_EQ(net.resolved.interface, "127.0.0.1");
  EXPECT_EQ(net.resolved.own_address, "127.0.0.1");
  EXPECT_EQ(net.interface_name, "lo");
}

TEST(NetworkFlagsTest, BadValuesNameTheFlagAndTheValue) {
  std::string error;
  NetworkFlags a;
  EXPECT_EQ(Parse({"--peers", "no-such-host.invalid"}, &a, &error), kExitBadInput);
  EXPECT_NE(error.find("--peers"), std::string::npos) << error;
  EXPECT_NE(error.find("no-such-host.invalid"), std::string::npos) << error;
  NetworkFlags b;
  EXPECT_EQ(Parse({"--interface", "nosuchif0"}, &b, &error), kExitBadInput);
  EXPECT_NE(error.find("--interface"), std::string::npos) << error;
  EXPECT_NE(error.find("nosuchif0"), std::string::npos) << error;
  EXPECT_NE(error.find("lo 127.0.0.1"), std::string::npos) << error;  // what the host has
}

// An empty host is refused naming --peers, and --peers takes one word: it never swallows the
// flag after it.
TEST(NetworkFlagsTest, AnEmptyHostIsRefusedAndTheNextFlagKept) {
  for (const char* peers : {",,", "a,", ",localhost", "localhost,,localhost", " "}) {
    NetworkFlags net;
    std::string error;
    bool quiet = false;
    flags::App app("t", "t");
    AddNetworkFlags(app, &net);
    app.add_flag("--quiet", quiet, "");
    std::vector<const char*> argv = {"t", "--peers", peers, "--quiet"};
    try {
      app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
      ADD_FAILURE() << "accepted --peers '" << peers << "'";
    } catch (const flags::ParseError& e) {
      error = e.what();
    }
    EXPECT_NE(error.find("--peers"), std::string::npos) << peers << ": " << error;
    EXPECT_NE(error.find("empty host"), std::string::npos) << peers << ": " << error;
  }
  NetworkFlags net;
  std::string error;
  EXPECT_EQ(Parse({"--peers", ""}, &net, &error), kExitBadInput);
  EXPECT_NE(error.find("--peers"), std::string::npos) << error;
}

}  // namespace
}  // namespace bioforage
