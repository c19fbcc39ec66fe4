// Campaign specs (errors with file and line, exit 2), the enumeration of runs and their ids,
// shards, and runs.csv written and read back (resume detection: campaign_records_test.cc). No
// process is started here: the runner is tested in tests/integration/campaign_runner_test.cc.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "app/campaign/command.h"
#include "app/campaign/runs_csv.h"
#include "app/campaign/spec.h"
#include "app/runs/records.h"
#include "app/runs/runs.h"
#include "core/config.h"
#include "core/record_io.h"
#include "tests/unit/app/campaign_fixtures.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;
using bioforage::testing::WriteFile;
using fixtures::WriteArena;
using fixtures::WriteRecord;

int Command(const std::vector<std::string>& args, const CommandEnv& env,
            int (*command)(int, char**, const CommandEnv&) = CampaignCommand) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return command(static_cast<int>(args.size()), argv.data(), env);
}

// Runs the campaign command on a spec text and returns its exit code and stderr.
std::pair<int, std::string> RunSpec(const ScratchDir& dir, const std::string& text) {
  const std::string spec = dir.path() + "/spec.textproto";
  WriteFile(spec, text);
  CommandEnv env;
  env.data_dir = dir.path();
  ::testing::internal::CaptureStderr();
  const int rc = Command({"campaign", spec, "--jobs", "2", "--out", dir.path() + "/out"}, env);
  return {rc, ::testing::internal::GetCapturedStderr()};
}

class SpecErrors : public ::testing::Test {
 protected:
  void SetUp() override { WriteArena(dir_.path(), "T1.textproto", "T1"); }
  std::string Spec() const { return dir_.path() + "/spec.textproto"; }
  ScratchDir dir_{"campaign-spec"};
};

TEST_F(SpecErrors, UnknownArenaExitsTwoWithFileAndLine) {
  const auto [rc, err] = RunSpec(dir_,
                                 "name: \"x\"\n"
                                 "arena: \"T1\"\n"
                                 "arena: \"A9\"\n"
                                 "robots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":3: unknown arena \"A9\""), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_.path() + "/out")) << "nothing is written for a bad spec";
}

TEST_F(SpecErrors, EmptySetExitsTwoWithFileAndLine) {
  // A set written as an empty list: its own line.
  auto [rc, err] = RunSpec(dir_,
                           "arena: \"T1\"\n"
                           "robots: 3\n"
                           "sequence: \"B-Y-R-V\"\n"
                           "alpha: 1\n"
                           "seed: []\n"
                           "cycles: 5\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":5: the spec lists no seed"), std::string::npos) << err;
  // A set left out: the end of the file, where it would go.
  std::tie(rc, err) = RunSpec(dir_, "robots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":4: the spec lists no arena"), std::string::npos) << err;
  std::tie(rc, err) = RunSpec(dir_, "arena: \"T1\"\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":4: the spec lists no group size"), std::string::npos) << err;
}

TEST_F(SpecErrors, BadValuesNameTheirLine) {
  const std::string base = "arena: \"T1\"\nsequence: \"B-Y-R-V\"\nseed: 1\n";  // lines 1-3
  struct Case {
    std::string tail;  // lines 4..
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"robots: 3\nrobots: 0\nalpha: 1\n", ":5: robots must be at least 1, got 0"},
      {"robots: 3\nalpha: 1\nalpha: 1.5\n", ":6: alpha must be in [0, 1], got 1.5"},
      {"robots: 3\nalpha: 1\nsequence: \"B-X-R\"\n", ":6: 'X' in sequence"},
      {"robots: 3\nalpha: 1\nsequence: \"B-Y-R-G\"\n",
       ":6: sequence B-Y-R-G names green (G) but arena T1"},
      {"robots: 3\nalpha: 1\nsequence: \"B-Y-B\"\n", ":6: sequence \"B-Y-B\" names B twice"},
      {"robots: 3\nrobots: 3\nalpha: 1\n", ":5: group size 3 is listed twice"},
      {"robots: 3\nalpha: 1\ncycles: 0\n", ":6: cycles must be at least 1"},
      {"robots: 3\nalpha: 1\nbogus: 2\n", ":6:"},
      {"robots: 300\nalpha: 1\n", ":4: run T1-r300-BYRV-a1.0-s1"},
  };
  for (const Case& c : cases) {
    const auto [rc, err] = RunSpec(dir_, base + c.tail);
    EXPECT_EQ(rc, kExitBadInput) << c.tail;
    EXPECT_NE(err.find(Spec() + c.expect), std::string::npos) << c.tail << "\n" << err;
  }
}

TEST_F(SpecErrors, BadCommandLineExitsTwo) {
  WriteFile(Spec(), "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  CommandEnv env;
  env.data_dir = dir_.path();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Command({"campaign", Spec(), "--jobs", "0", "--out", dir_.path()}, env), kExitBadInput);
  EXPECT_EQ(Command({"campaign", Spec(), "--jobs", "2"}, env), kExitBadInput);  // no --out
  EXPECT_EQ(Command({"campaign", Spec(), "--out", "x", "--shard", "2/2"}, env), kExitBadInput);
  EXPECT_EQ(Command({"campaign", "--out", "x"}, env), kExitBadInput);  // no spec
  EXPECT_EQ(Command({"campaign", dir_.path() + "/none.textproto", "--out", "x"}, env),
            kExitBadInput);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("--shard wants i/n"), std::string::npos) << err;
  EXPECT_NE(err.find("none.textproto: cannot read the file"), std::string::npos) << err;
}

TEST(Campaign, EnumerationOrderIdsAndOverrides) {
  ScratchDir dir("campaign-enum");
  WriteArena(dir.path() + "/specs", "T1.textproto", "T1", "asymmetric", /*with_starts=*/true);
  WriteArena(dir.path() + "/arenas", "T2.textproto", "T2", "symmetric");  // the data folder
  const std::string spec = dir.path() + "/specs/spec.textproto";
  WriteFile(spec,
            "name: \"enum\"\n"
            "arena: \"T1.textproto\"\narena: \"T2\"\n"
            "robots: [3, 4]\n"
            "sequence: \"B-Y-R-V\"\nsequence: \"b, v, y, r\"\n"
            "alpha: [1, 0.5]\n"
            "seed: [1, 2]\n"
            "cycles: 7\nmax_sim_time_s: 900\nrecord_pose_every: 10\n");
  const Campaign c = LoadCampaign(spec, dir.path());
  ASSERT_EQ(c.runs.size(), 32u);
  // arena x robots x sequence x alpha x seed, the seed varying fastest.
  const std::vector<std::string> first = {
      "T1-r3-BYRV-a1.0-s1", "T1-r3-BYRV-a1.0-s2", "T1-r3-BYRV-a0.5-s1",
      "T1-r3-BYRV-a0.5-s2", "T1-r3-BVYR-a1.0-s1", "T1-r3-BVYR-a1.0-s2",
      "T1-r3-BVYR-a0.5-s1", "T1-r3-BVYR-a0.5-s2", "T1-r4-BYRV-a1.0-s1"};
  for (size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(c.runs[i].id, first[i]);
    EXPECT_EQ(c.runs[i].index, i);
  }
  EXPECT_EQ(c.runs[16].id, "T2-r3-BYRV-a1.0-s1");
  EXPECT_EQ(c.runs[31].id, "T2-r4-BVYR-a0.5-s2");
  std::set<std::string> ids;
  for (const campaign::Run& r : c.runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), 32u);

  const campaign::Run& r = c.runs[6];  // T1, 3 robots, B-V-Y-R, alpha 0.5, seed 1
  EXPECT_EQ(r.arena, "T1");
  EXPECT_EQ(r.arena_class, "asymmetric");
  EXPECT_EQ(r.arena_file, fs::path(dir.path() + "/specs/T1.textproto").lexically_normal());
  EXPECT_EQ(r.sequence, "B-V-Y-R");
  EXPECT_EQ(r.experiment.robots(), 3);
  EXPECT_EQ(r.experiment.sequence(), "B-V-Y-R");
  EXPECT_DOUBLE_EQ(r.experiment.brain().alpha(), 0.5);
  EXPECT_EQ(r.experiment.seed(), 1u);
  EXPECT_EQ(r.experiment.cycles(), 7);
  EXPECT_DOUBLE_EQ(r.experiment.max_sim_time_s(), 900);
  EXPECT_EQ(r.experiment.timing().record_pose_every(), 10);
  EXPECT_EQ(r.experiment.start_size(), 0) << "seeds draw the start positions";
  EXPECT_EQ(c.runs[16].arena_class, "symmetric");
  EXPECT_EQ(c.runs[16].arena_file,
            fs::path(dir.path() + "/arenas/T2.textproto").lexically_normal());

  // keep_start_poses keeps the arena's starts that fit the group.
  WriteFile(spec,
            "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n"
            "keep_start_poses: true\n");
  const Campaign kept = LoadCampaign(spec, dir.path());
  ASSERT_EQ(kept.runs.size(), 1u);
  EXPECT_EQ(kept.runs[0].experiment.start_size(), 3);
  EXPECT_EQ(kept.runs[0].cycles, 150);  // the spec's default
}

TEST(Campaign, VariantAndFaultAxes) {
  ScratchDir dir("campaign-axes");
  WriteArena(dir.path(), "T1.textproto", "T1");
  const Campaign c = ParseCampaign(
      "arena: \"T1\"\nrobots: [3, 4]\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: [1, 2]\n"
      "stall_time_s: 300\n"
      "variant { name: \"\" }\n"
      "variant { name: \"hunger\" brain { hunger_after_s: 60 hunger_rate_per_s: 0.5 } }\n"
      "variant { name: \"noise\" brain { search_turn_spread_deg: 7.5 }"
      " robot { wheel_speed_noise: 0.1 } }\n"
      "fault { name: \"none\" }\n"
      "fault { name: \"kill2\" faults: \"kill agent-2 @cycle 40\" }\n"
      "fault { name: \"killrnd\" faults: \"kill agent-random @cycle 30\" }\n",
      "spec.textproto", dir.path(), dir.path());
  // 2 group sizes x 3 variants x 3 faults x 2 seeds, seed varying fastest.
  ASSERT_EQ(c.runs.size(), 36u);
  EXPECT_EQ(c.runs[0].id, "T1-r3-BYRV-a1.0-s1-none");
  EXPECT_EQ(c.runs[2].id, "T1-r3-BYRV-a1.0-s1-kill2");
  EXPECT_EQ(c.runs[2].faults, "kill agent-2 @cycle 40");
  // One syntax: the schedule's agent-random, drawn from the run's seed when the fault fires.
  EXPECT_EQ(c.runs[4].faults, "kill agent-random @cycle 30");
  EXPECT_EQ(c.runs[6].id, "T1-r3-BYRV-a1.0-s1-hunger-none");
  EXPECT_EQ(c.runs[6].experiment.brain().hunger_after_s(), 60);
  EXPECT_EQ(c.runs[0].experiment.brain().hunger_after_s(), 0);
  // Noise as an axis: the search rotation's spread and the wheel slip, the rest of the body kept.
  EXPECT_EQ(c.runs[12].id, "T1-r3-BYRV-a1.0-s1-noise-none");
  EXPECT_EQ(c.runs[12].experiment.brain().search_turn_spread_deg(), 7.5);
  EXPECT_EQ(c.runs[12].experiment.robot().wheel_speed_noise(), 0.1);
  EXPECT_EQ(c.runs[12].experiment.robot().wheel_base_m(), 0.2);
  EXPECT_EQ(c.runs[0].experiment.robot().wheel_speed_noise(), 0.1);  // the default's
  EXPECT_EQ(c.runs[0].experiment.stall_time_s(), 300);
  EXPECT_TRUE(c.runs[0].faults.empty());
  for (const std::string& bad :
       {std::string("fault { name: \"k\" kill_agent: \"2@40\" }"),
        std::string("fault { name: \"k\" kill_agent: \"x@40\" }"),
        std::string("fault { name: \"k\" kill_agent: \"random@40\" }"),
        std::string("fault { name: \"k\" faults: \"kill agent-3 @cycle 4\" }"),
        std::string("fault { name: \"\" }"), std::string("variant { name: \"a-b\" }")}) {
    try {
      ParseCampaign(
          "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n" + bad + "\n",
          "spec.textproto", dir.path(), dir.path());
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("spec.textproto:6:"), std::string::npos)
          << bad << ": " << e.what();
    }
  }
}

TEST(Campaign, LtmReadingAxisOnlyWhereAlphaIsBelowOne) {
  ScratchDir dir("campaign-ltm");
  WriteArena(dir.path(), "T1.textproto", "T1");
  const Campaign c = ParseCampaign(
      "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: [1.0, 0.5]\nseed: [1, 2]\n"
      "ltm_mode: [LTM_LOSS_HISTORY, LTM_RAMP, LTM_LOSS_COUNT]\n",
      "spec.textproto", dir.path(), dir.path());
  // alpha 1 once, alpha 0.5 once per reading: (1 + 3) x 2 seeds.
  ASSERT_EQ(c.runs.size(), 8u);
  EXPECT_EQ(c.runs[0].id, "T1-r3-BYRV-a1.0-s1");
  EXPECT_EQ(c.runs[0].ltm_mode, -1);
  EXPECT_EQ(c.runs[2].id, "T1-r3-BYRV-a0.5-s1");
  EXPECT_EQ(c.runs[2].experiment.brain().ltm_mode(), config::Brain::LTM_LOSS_HISTORY);
  EXPECT_EQ(c.runs[4].id, "T1-r3-BYRV-a0.5-s1-ramp");
  EXPECT_EQ(c.runs[4].experiment.brain().ltm_mode(), config::Brain::LTM_RAMP);
  EXPECT_EQ(c.runs[5].id, "T1-r3-BYRV-a0.5-s2-ramp");
  EXPECT_EQ(c.runs[6].id, "T1-r3-BYRV-a0.5-s1-count");
  EXPECT_EQ(c.runs[6].experiment.brain().ltm_mode(), config::Brain::LTM_LOSS_COUNT);
  EXPECT_EQ(c.runs[7].id, "T1-r3-BYRV-a0.5-s2-count");
  EXPECT_EQ(LtmSuffix(config::Brain::LTM_OFF), "-ltmoff");
  EXPECT_EQ(LtmSuffix(config::Brain::LTM_LOSS_HISTORY), "");
  EXPECT_EQ(LtmSuffix(-1), "");
  EXPECT_EQ(LtmReadingName(config::Brain::LTM_LOSS_COUNT), "count");
  const std::string base = "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nseed: 1\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"alpha: 0.5\nltm_mode: [LTM_RAMP, LTM_RAMP]\n",
       "spec.textproto:6: ltm_mode LTM_RAMP is listed twice"},
      {"alpha: 1\nltm_mode: LTM_RAMP\n",
       "spec.textproto:6: ltm_mode LTM_RAMP is listed but no alpha is below 1"},
      {"alpha: 0.5\nltm_mode: LTM_SQUARE\n",
       "spec.textproto:7: column 1: Unknown enumeration value"},
  };
  for (const auto& [tail, expect] : bad) {
    try {
      ParseCampaign(base + tail, "spec.textproto", dir.path(), dir.path());
      ADD_FAILURE() << "accepted " << tail;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << tail << ": " << e.what();
    }
  }
}

TEST(Campaign, PairedDesignRunsEachSeedWithOneSequence) {
  ScratchDir dir("campaign-paired");
  WriteArena(dir.path(), "T1.textproto", "T1");
  const std::string base =
      "arena: \"T1\"\nrobots: 3\nsequence: [\"B-Y-R-V\", \"B-V-Y-R\"]\nalpha: 1\n";
  // Crossed (the default): 2 sequences x 4 seeds.
  EXPECT_EQ(ParseCampaign(base + "seed: [1, 2, 3, 4]\n", "spec.textproto", dir.path(), dir.path())
                .runs.size(),
            8u);
  // Paired: seed i (0-based) with sequence i mod 2.
  const Campaign c = ParseCampaign(base + "seed: [1, 2, 3, 4]\nsequence_per_seed: true\n",
                                   "spec.textproto", dir.path(), dir.path());
  std::vector<std::string> ids;
  for (const campaign::Run& r : c.runs) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"T1-r3-BYRV-a1.0-s1", "T1-r3-BYRV-a1.0-s3",
                                           "T1-r3-BVYR-a1.0-s2", "T1-r3-BVYR-a1.0-s4"}));
  EXPECT_EQ(c.runs[2].experiment.seed(), 2u);
  try {
    ParseCampaign(base + "seed: 1\nsequence_per_seed: true\n", "spec.textproto", dir.path(),
                  dir.path());
    ADD_FAILURE() << "accepted one seed for two sequences";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("spec.textproto:6: sequence_per_seed pairs the i-th seed "
                                         "with sequence i mod 2, so it needs at least 2 seeds"),
              std::string::npos)
        << e.what();
  }
}

TEST(Campaign, DryRunCountsRunsAndRwAndStartsNothing) {
  ScratchDir dir("campaign-dry");
  WriteArena(dir.path(), "T1.textproto", "T1");
  const std::string spec = dir.path() + "/spec.textproto";
  WriteFile(spec, "arena: \"T1\"\nrobots: [3, 4]\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  CommandEnv env;
  env.data_dir = dir.path();
  env.exe = "/bin/false";  // never started
  const std::string out = dir.path() + "/out";
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Command({"campaign", spec, "--out", out, "--dry-run", "--cycles", "3"}, env), 0);
  EXPECT_EQ(Command({"campaign", spec, "--out", out, "--dry-run", "--cycles", "0"}, env),
            kExitBadInput);
  std::string log = ::testing::internal::GetCapturedStderr();
  log += ::testing::internal::GetCapturedStdout();
  EXPECT_NE(log.find("dry run: 2 runs of 6 Rw in all; 2 runs of 6 Rw to run"), std::string::npos)
      << log;
  EXPECT_NE(log.find("--cycles"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out)) << "a dry run writes nothing";
  // --cycles sets every run's length and its experiment's.
  Campaign c = LoadCampaign(spec, dir.path());
  OverrideCycles(3, &c);
  for (const campaign::Run& r : c.runs) {
    EXPECT_EQ(r.cycles, 3);
    EXPECT_EQ(r.experiment.cycles(), 3);
  }
}

// A variant's only_* lists name values of the spec's axes; anything else is refused at the
// variant's line.
TEST(Campaign, VariantScopeOutsideTheSpecIsRefused) {
  ScratchDir dir("campaign-scope");
  WriteArena(dir.path(), "T1.textproto", "T1");
  WriteArena(dir.path(), "T2.textproto", "T2");
  const std::string base =
      "arena: \"T1\"\narena: \"T2\"\nrobots: [3]\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n";
  const Campaign ok =
      ParseCampaign(base + "variant { name: \"\" }\nvariant { name: \"x\" only_arena: \"T2\" }\n",
                    "spec.textproto", dir.path(), dir.path());
  ASSERT_EQ(ok.runs.size(), 3u);  // T1 plain; T2 plain and x
  EXPECT_EQ(ok.runs[2].id, "T2-r3-BYRV-a1.0-s1-x");
  for (const char* scope : {"only_arena: \"T5\"", "only_robots: 4", "only_alpha: 0.5"}) {
    try {
      ParseCampaign(base + "variant {\n  name: \"x\"\n  " + scope + "\n}\n", "spec.textproto",
                    dir.path(), dir.path());
      ADD_FAILURE() << scope << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("spec.textproto:7:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("variant \"x\""), std::string::npos) << e.what();
    }
  }
}

TEST(Campaign, TheShippedSpecsLoad) {
  // configs/ is laid out as the data folder (share/bioforage): campaigns/, arenas/.
  const std::string data = bioforage::testing::SourceDir() + "/configs";
  const Campaign paper = LoadCampaign(data + "/campaigns/paper.textproto", data);
  // 6 arenas x 2 group sizes x 10 (seed, sequence) pairs x (alpha 1 + alpha 0.5 in three LTM
  // readings) plain runs, and 5 sweep variants on A1, A3, A5 (alpha 1 + the loss-history LTM),
  // 300 Rw each.
  ASSERT_EQ(paper.runs.size(), 480u + 5u * 3u * 2u * 10u * 2u);
  EXPECT_EQ(paper.runs.front().id, "A1-r3-BYRV-a1.0-s1");
  EXPECT_EQ(paper.runs[1].id, "A1-r3-BYRV-a1.0-s6");
  EXPECT_EQ(paper.runs[2].id, "A1-r3-BYRV-a1.0-s1-leave0");
  EXPECT_EQ(paper.runs.back().id, "A6-r4-BYVR-a0.5-s10-count");
  EXPECT_EQ(paper.runs.front().cycles, 300);
  std::map<std::string, int> classes;
  std::map<std::string, int> variants;
  for (const campaign::Run& r : paper.runs) {
    classes[r.arena_class]++;
    variants[r.variant]++;
    if (!r.variant.empty()) {
      EXPECT_TRUE(r.arena == "A1" || r.arena == "A3" || r.arena == "A5") << r.id;
      EXPECT_TRUE(r.alpha == 1.0 || r.ltm_mode == 0) << r.id;  // 0: LTM_LOSS_HISTORY
    }
  }
  EXPECT_EQ(classes["asymmetric"], 360);
  EXPECT_EQ(classes["competitive"], 360);
  EXPECT_EQ(classes["symmetric"], 360);
  EXPECT_EQ(variants[""], 480);
  EXPECT_EQ(variants["noiseoff"], 120);
  const campaign::Run* leave0 = nullptr;
  for (const campaign::Run& r : paper.runs) {
    if (r.id == "A3-r4-BVYR-a1.0-s2-leave0") leave0 = &r;
  }
  ASSERT_NE(leave0, nullptr);
  EXPECT_EQ(leave0->experiment.retrieval().leave_m(), 0.0);
  EXPECT_EQ(leave0->experiment.brain().search_turn_spread_deg(), 7.5);  // the default's noise
  // The crossed subset of the sequence claim.
  const Campaign sequence = LoadCampaign(data + "/campaigns/sequence.textproto", data);
  EXPECT_EQ(sequence.runs.size(), 90u);
  // The same crossed: every sequence from every seed.
  const Campaign crossed = LoadCampaign(data + "/campaigns/paper-crossed.textproto", data);
  EXPECT_EQ(crossed.runs.size(), 2400u);
  EXPECT_EQ(crossed.runs.back().id, "A6-r4-BYVR-a0.5-s10-count");
  const Campaign results = LoadCampaign(data + "/campaigns/results.textproto", data);
  EXPECT_EQ(results.runs.size(), 36u);  // 6 arenas x 2 group sizes x 3 memories, one seed
  const Campaign smoke = LoadCampaign(data + "/campaigns/smoke.textproto", data);
  EXPECT_EQ(smoke.runs.size(), 8u);
  const Campaign faults = LoadCampaign(data + "/campaigns/faults.textproto", data);
  EXPECT_EQ(faults.runs.size(), 96u);  // 2 group sizes x 2 alphas x 3 variants x 2 faults x 4 seeds
  EXPECT_EQ(faults.runs[4].id, "A1-r3-BYRV-a1.0-s1-kill2");
  EXPECT_EQ(faults.runs[4].faults, "kill agent-2 @cycle 40");
  // The plateau campaign runs the default retrieval: on the disc, the search on the spot.
  const Campaign plateau = LoadCampaign(data + "/campaigns/plateau.textproto", data);
  ASSERT_EQ(plateau.runs.size(), 15u);  // 3 group sizes x 5 seeds
  EXPECT_EQ(plateau.runs[0].id, "A1-r3-BYRV-a1.0-s1");
  EXPECT_EQ(plateau.runs[0].experiment.retrieval().rule(), config::Retrieval::RETRIEVAL_ON_DISC);
  EXPECT_DOUBLE_EQ(plateau.runs[0].experiment.retrieval().search_forward_m(), 0.0);
}

TEST(Campaign, RunIdAndAlphaFormat) {
  EXPECT_EQ(RunId("A1", 3, "B-Y-R-V", 1.0, 1), "A1-r3-BYRV-a1.0-s1");
  EXPECT_EQ(RunId("my arena/2", 4, "B-V-R-Y", 0.5, 12), "my_arena_2-r4-BVRY-a0.5-s12");
  EXPECT_EQ(FormatAlpha(0.0), "0.0");
  EXPECT_EQ(FormatAlpha(0.25), "0.25");
  EXPECT_EQ(FormatAlpha(1.0 / 3.0), "0.3333333333333333");
}

TEST(Campaign, ShardsCoverEveryRunExactlyOnce) {
  for (size_t total : {0u, 1u, 7u, 32u, 1200u}) {
    for (int n : {1, 2, 3, 5, 64}) {
      std::vector<int> seen(total, 0);
      for (int i = 0; i < n; ++i) {
        for (size_t idx :
             ShardIndices(total, ParseShard(std::to_string(i) + "/" + std::to_string(n)))) {
          ASSERT_LT(idx, total);
          EXPECT_EQ(idx % static_cast<size_t>(n), static_cast<size_t>(i));
          ++seen[idx];
        }
      }
      for (size_t k = 0; k < total; ++k) EXPECT_EQ(seen[k], 1) << total << " " << n << " " << k;
    }
  }
  EXPECT_EQ(ParseShard("1/3").index, 1);
  EXPECT_EQ(ParseShard("1/3").count, 3);
  for (const char* bad : {"3/3", "-1/2", "1", "a/b", "1/0", "1/2x", ""}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
}

TEST(Campaign, RunsCsvReadsBackWhatItWrites) {
  ScratchDir dir("campaign-csv");
  WriteArena(dir.path(), "T1.textproto", "T1");
  const std::string spec = dir.path() + "/spec.textproto";
  WriteFile(spec, "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: [1, 0.5]\nseed: 1\n");
  const Campaign c = LoadCampaign(spec, dir.path());
  ASSERT_EQ(c.runs.size(), 2u);
  std::vector<RunRow> rows(2);
  rows[0].run = &c.runs[0];
  rows[0].domain = 12;
  rows[0].status = metrics::RunStatus::kMaxSimTime;
  rows[0].exit_code = 3;
  rows[0].has_metrics = true;
  rows[0].metrics.cycles = 7;
  rows[0].metrics.solution_string = "R_{B,V} - R_Y, \"quoted\"";  // a comma and quotes
  rows[0].metrics.rw_time_first = 51.25;
  rows[0].wall_time_s = 9.5;
  rows[0].start_unix_s = 1000.125;
  rows[1].run = &c.runs[1];
  WriteRunsCsv(dir.path(), rows);
  EXPECT_EQ(ReadFile(dir.path() + "/runs.csv").substr(0, RunsCsvHeader().size()), RunsCsvHeader());
  const auto csv = ReadRunsCsv(dir.path() + "/runs.csv");
  ASSERT_EQ(csv.size(), 2u);
  const CsvRow& a = csv.at(c.runs[0].id);
  EXPECT_EQ(a.at("arena"), "T1");
  EXPECT_EQ(a.at("alpha"), "1.0");
  EXPECT_EQ(a.at("status"), "max_sim_time");
  EXPECT_EQ(a.at("solution"), "R_{B,V} - R_Y, \"quoted\"");
  EXPECT_EQ(a.at("cycles_completed"), "7");
  EXPECT_EQ(a.at("rw_time_first_s"), "51.250");
  EXPECT_EQ(CsvNumber(a, "domain", -1), 12);
  EXPECT_EQ(CsvNumber(a, "exit_code", -1), 3);
  EXPECT_EQ(CsvNumber(a, "start_unix_s", 0), 1000.125);
  const CsvRow& b = csv.at(c.runs[1].id);
  EXPECT_EQ(b.at("status"), "pending");
  EXPECT_EQ(b.at("domain"), "");
  EXPECT_EQ(CsvNumber(b, "domain", -1), -1) << "an empty field gives the fallback";
  EXPECT_EQ(metrics::ParseRunStatus(b.at("status")), metrics::RunStatus::kPending);
  EXPECT_TRUE(ReadRunsCsv(dir.path() + "/none.csv").empty());
}

}  // namespace
}  // namespace bioforage::campaign
