// Configs and campaign specs on hostile text: thousands of seeded, deterministic mutations of the
// committed configs/ and configs/campaigns/ files (numbers replaced by extreme values, spans
// deleted, random bytes and invalid UTF-8 inserted, lines duplicated and swapped, crafted fields
// added, truncations) never crash or hang the loader: each parses and validates, or throws
// ConfigError (the processes' exit 2). A config it accepts validates again, prints and parses
// back to itself, and the agent's start-up pieces that used to check values themselves
// (perception, threshold adaptation, search turns, the network's step count) accept it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "agent/adaptation.h"
#include "agent/calibration.h"
#include "agent/perception.h"
#include "agent/search_turns.h"
#include "app/campaign/spec.h"
#include "core/config.h"
#include "tests/util/test_util.h"
#include "tests/util/text_mutation.h"

namespace bioforage {
namespace {

namespace fs = std::filesystem;

struct File {
  std::string path, text;
};

std::vector<File> TextprotosIn(const std::string& dir) {
  std::vector<File> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".textproto") {
      out.push_back({e.path().string(), testing::ReadFile(e.path().string())});
    }
  }
  std::sort(out.begin(), out.end(), [](const File& a, const File& b) { return a.path < b.path; });
  return out;
}

// What the agent builds from a config at start, before it runs: each used to check values
// the validator now checks first, so none may throw on a validated config.
void BuildAgentPieces(const config::Experiment& cfg) {
  std::vector<int> colours;
  for (const config::Target& t : cfg.target()) colours.push_back(t.colour());
  agent::Perception perception(colours, agent::PerceptionParams::FromConfig(cfg));
  agent::ThresholdAdaptation adaptation(static_cast<int>(colours.size()),
                                        agent::AdaptationParams::FromConfig(cfg.brain()));
  if (cfg.brain().search_turn_spread_deg() > 0) {
    agent::SearchTurnAngles turns(cfg.brain().search_turn_deg(),
                                  cfg.brain().search_turn_spread_deg(), cfg.seed());
  }
  agent::CalibrationKey key;
  agent::UncalibratedParamsOf(cfg, &key);
}

constexpr int kConfigCases = 10000;
constexpr int kSpecCases = 2000;

TEST(ConfigFuzzTest, MutatedConfigsLoadOrFailCleanly) {
  std::vector<File> files = TextprotosIn(testing::SourceDir() + "/configs");
  for (File& f : TextprotosIn(testing::SourceDir() + "/configs/arenas")) files.push_back(f);
  for (File& f : TextprotosIn(testing::SourceDir() + "/configs/bench")) files.push_back(f);
  ASSERT_GE(files.size(), 10u);
  std::mt19937_64 rng(20261222);
  int accepted = 0, refused = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kConfigCases; ++i) {
    const File& f = files[i % files.size()];
    const std::string text =
        i < static_cast<int>(files.size()) ? f.text : testing::MutateText(rng, f.text);
    try {
      const config::Experiment cfg = ParseExperiment(text, "fuzz.textproto");
      ++accepted;
      ValidateExperiment(cfg, "fuzz");
      const config::Experiment again = ParseExperiment(ExperimentToText(cfg), "printed");
      EXPECT_EQ(again.SerializeAsString(), cfg.SerializeAsString()) << "case " << i;
      BuildAgentPieces(cfg);
    } catch (const ConfigError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.textproto", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << i << " (from " << f.path << "): " << e.what() << "\n" << text;
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d configs: %d accepted, %d refused, %.1f s\n", kConfigCases, accepted, refused, s);
  EXPECT_GE(accepted, static_cast<int>(files.size()));  // at least the unmutated files
  EXPECT_GT(refused, kConfigCases / 4);
}

TEST(ConfigFuzzTest, MutatedCampaignSpecsLoadOrFailCleanly) {
  const std::string dir = testing::SourceDir() + "/configs/campaigns";
  std::vector<File> files;
  for (File& f : TextprotosIn(dir)) {
    // The specs of a thousand runs and more cost a second a load: their text is fuzzed
    // through the smaller ones' (every spec has the same fields).
    if (campaign::LoadCampaign(f.path, testing::DataDir()).runs.size() <= 200) files.push_back(f);
  }
  ASSERT_GE(files.size(), 3u);
  std::mt19937_64 rng(60545);
  int accepted = 0, refused = 0;
  for (int i = 0; i < kSpecCases; ++i) {
    const File& f = files[i % files.size()];
    const std::string text = testing::MutateText(rng, f.text);
    try {
      const campaign::Campaign c =
          campaign::ParseCampaign(text, "fuzz.textproto", dir, testing::DataDir());
      ++accepted;
      for (const campaign::Run& run : c.runs) ValidateExperiment(run.experiment, run.id);
    } catch (const ConfigError&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << i << " (from " << f.path << "): " << e.what() << "\n" << text;
    }
  }
  std::printf("%d specs: %d accepted, %d refused\n", kSpecCases, accepted, refused);
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace bioforage
