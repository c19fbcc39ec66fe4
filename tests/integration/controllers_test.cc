// Teams of mixed controllers (docs/controllers.md): two spiking and two response-threshold robots
// over DDS, each robot's controller in summary.json, and the same events with the one-process
// executor; the example controller of examples/ run as its own program for one robot; the
// one-process executor refusing a program; a campaign with a controller axis of two values
// reported side by side. Every wait is RunCommand's, with a deadline.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using testing::BinDir;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;
using testing::SourceDir;
using testing::UniqueDomain;

std::string Config(const std::string& name) { return SourceDir() + "/configs/" + name; }

// `bioforage run ARGS --out OUT` (DDS on a fresh domain unless `inproc`); its exit code.
int RunBioforage(const std::string& args, const std::string& out, bool inproc = false) {
  const std::string executor =
      inproc ? " --executor inproc" : " --domain " + std::to_string(UniqueDomain());
  return RunCommand(BinDir() + "/bioforage run " + args + executor + " --quiet --out " + out,
                    out + ".log", 240);
}

nlohmann::json Summary(const std::string& out) {
  return nlohmann::json::parse(ReadFile(out + "/summary.json"));
}

std::vector<std::string> Controllers(const nlohmann::json& summary) {
  std::vector<std::string> names;
  for (const auto& r : summary["robots"]) names.push_back(r.value("controller", ""));
  return names;
}

TEST(IntegrationControllers, MixedTeamNamesEachControllerAndBothExecutorsAgree) {
  ScratchDir dir("controllers-mixed");
  const std::string dds = dir.path() + "/dds", inproc = dir.path() + "/inproc";
  const std::string args = "--config " + Config("mixed-team.textproto") + " --cycles 3";
  ASSERT_EQ(RunBioforage(args, dds), kExitOk) << ReadFile(dds + ".log");
  const nlohmann::json s = Summary(dds);
  EXPECT_EQ(s.value("cycles_completed", 0), 3);
  EXPECT_EQ(Controllers(s), (std::vector<std::string>{"spiking", "spiking", "response-threshold",
                                                      "response-threshold"}));
  EXPECT_EQ(s.value("team", ""), "spiking x2, response-threshold x2");
  EXPECT_NE(ReadFile(dds + ".log").find("controllers: spiking x2, response-threshold x2"),
            std::string::npos)
      << ReadFile(dds + ".log");
  ASSERT_EQ(RunBioforage(args, inproc, /*inproc=*/true), kExitOk) << ReadFile(inproc + ".log");
  EXPECT_EQ(ReadFile(inproc + "/events.csv"), ReadFile(dds + "/events.csv"));
}

TEST(IntegrationControllers, TheExampleControllerDrivesARobotAsItsOwnProgram) {
  ScratchDir dir("controllers-example");
  const std::string out = dir.path() + "/out";
  ASSERT_EQ(RunBioforage("--config " + Config("random-forager.textproto") + " --cycles 2", out),
            kExitOk)
      << ReadFile(out + ".log");
  const nlohmann::json s = Summary(out);
  EXPECT_EQ(s.value("cycles_completed", 0), 2);
  EXPECT_EQ(Controllers(s),
            (std::vector<std::string>{"spiking", "spiking", "spiking", "random_forager"}));
  // The launcher started the example's program for robot 3, and `agent` for the others.
  const std::string log3 = ReadFile(out + "/logs/agent-3.log");
  EXPECT_NE(log3.find("random_forager: robot 3"), std::string::npos) << log3;
  EXPECT_NE(log3.find("the run is finished"), std::string::npos) << log3;
  EXPECT_EQ(ReadFile(out + "/logs/agent-2.log").find("random_forager"), std::string::npos);
}

TEST(IntegrationControllers, TheOneProcessExecutorRefusesAProgram) {
  ScratchDir dir("controllers-refuse");
  const std::string out = dir.path() + "/out";
  EXPECT_EQ(
      RunBioforage("--config " + Config("random-forager.textproto") + " --cycles 1", out, true),
      kExitBadInput);
  const std::string log = ReadFile(out + ".log");
  EXPECT_NE(log.find("random_forager"), std::string::npos) << log;
  EXPECT_NE(log.find("--executor dds"), std::string::npos) << log;
}

TEST(IntegrationControllers, ACampaignComparesTwoControllersSideBySide) {
  ScratchDir dir("controllers-campaign");
  const std::string spec = dir.path() + "/spec.textproto", out = dir.path() + "/campaign";
  std::ofstream(spec) << "name: \"controllers\"\narena: \"A1\"\nrobots: [3]\n"
                         "sequence: \"B-Y-R-V\"\nalpha: [1.0]\nseed: [1, 2]\ncycles: 4\n"
                         "executor: \"inproc\"\n"
                         "controller { name: \"spiking\" }\n"
                         "controller { name: \"rt\" controller { kind: "
                         "CONTROLLER_RESPONSE_THRESHOLD } }\n";
  ASSERT_EQ(RunCommand(BinDir() + "/bioforage campaign " + spec + " --jobs 1 --out " + out,
                       out + ".log", 300),
            kExitOk)
      << ReadFile(out + ".log");
  ASSERT_EQ(RunCommand(BinDir() + "/bioforage report " + out, out + "-report.log", 200), kExitOk)
      << ReadFile(out + "-report.log");
  const std::string md = ReadFile(out + "/report.md");
  const size_t section = md.find("## Controllers");
  ASSERT_NE(section, std::string::npos) << md.substr(0, 800);
  EXPECT_NE(md.find("| spiking | 3 | 2 |", section), std::string::npos) << md.substr(section);
  EXPECT_NE(md.find("| rt | 3 | 2 |", section), std::string::npos) << md.substr(section);
  // The run ids carry the controller.
  EXPECT_NE(ReadFile(out + "/runs.csv").find("-rt"), std::string::npos);
}

}  // namespace
}  // namespace bioforage
