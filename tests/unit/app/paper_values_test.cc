// configs/paper_values.json: every value has its source, the numbers the rules compare with are
// the file's, and the report puts ours and the difference beside each.
#include "app/report/paper_values.h"

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "app/report/claims_rules.h"
#include "core/config.h"
#include "tests/unit/app/claims_fixtures.h"
#include "tests/util/test_util.h"

namespace bioforage::report {
namespace {

using testing_claims::Campaign;
using testing_claims::SynthRun;

std::vector<PaperComparison> Values() {
  return ReadPaperValues(bioforage::testing::SourceDir() + "/configs/paper_values.json");
}

TEST(PaperValues, EveryValueNamesItsSource) {
  const std::vector<PaperComparison> v = Values();
  ASSERT_GE(v.size(), 10u);
  for (const PaperComparison& p : v) {
    EXPECT_FALSE(p.source.empty()) << p.id;
    EXPECT_FALSE(p.what.empty()) << p.id;
  }
}

TEST(PaperValues, TheRulesCompareWithTheFilesNumbers) {
  std::map<std::string, double> by;
  for (const PaperComparison& p : Values()) by[p.id] = p.paper;
  EXPECT_EQ(by.at("s_start/retrievals/asymmetric/4"), claims::kPaperStartAsymmetric);
  EXPECT_EQ(by.at("s_start/cycles/asymmetric/4"), claims::kPaperStartAsymmetric);
  EXPECT_EQ(by.at("s_start/retrievals/symmetric/4"), claims::kPaperStartSymmetric);
  EXPECT_EQ(by.at("a5_rw_convergence/3"), claims::kPaperA5RwTime);
}

TEST(PaperValues, OursAndTheDifference) {
  Campaign c;
  for (int i = 0; i < 4; ++i) {
    SynthRun r = SynthRun::Four("A1", "asymmetric", i + 1);
    r.m.specialisation_retrievals.front() = 0.5;
    c.Add(r);
  }
  std::vector<PaperComparison> v = Values();
  CompareWithPaper(c.input(), &v);
  std::map<std::string, const PaperComparison*> by;
  for (const PaperComparison& p : v) by[p.id] = &p;
  EXPECT_DOUBLE_EQ(by.at("s_start/retrievals/asymmetric/4")->ours.estimate, 0.5);
  EXPECT_DOUBLE_EQ(by.at("s_start/retrievals/asymmetric/4")->difference.estimate, -0.25);
  EXPECT_DOUBLE_EQ(by.at("distance/A1/BV")->ours.estimate, 0.76);  // listed as BV
  EXPECT_DOUBLE_EQ(by.at("distance/A1/YV")->ours.estimate, 2.05);
  EXPECT_DOUBLE_EQ(by.at("d_start/4")->ours.estimate, 0.75);
  EXPECT_TRUE(std::isnan(by.at("distance/A2/BY")->ours.estimate)) << "no A2 runs";
  const std::string md = ClaimsMarkdown(c.claims(), c.input(), v);
  EXPECT_NE(md.find("### The paper's numbers beside ours"), std::string::npos);
  EXPECT_NE(md.find("| A1: distance B-V (m) | Table 1, arena A1 | 0.76 | 0.76 | 0.00 |"),
            std::string::npos)
      << md;
  const auto js = nlohmann::json::parse(ClaimsJson(c.claims(), c.input(), v));
  EXPECT_EQ(js.at("paper_values").size(), v.size());
}

TEST(PaperValues, ABadFileSaysSo) {
  bioforage::testing::ScratchDir dir("paper-values");
  const std::string path = dir.path() + "/v.json";
  bioforage::testing::WriteFile(path, "{\"format\": \"other\"}");
  EXPECT_THROW(ReadPaperValues(path), ConfigError);
  EXPECT_THROW(ReadPaperValues(dir.path() + "/none.json"), ConfigError);
}

}  // namespace
}  // namespace bioforage::report
