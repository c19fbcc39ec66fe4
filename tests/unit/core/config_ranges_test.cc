// The range of every numeric config field (core/config_rules.h): docs/config.md lists each as
// the validator applies it, every default lies inside its range, and a value just outside either
// bound is refused at its line with the range in the message.
#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/config_rules.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

using config_rules::Range;
using config_rules::Ranges;
using config_rules::RangeText;

std::string Name(const Range& r) {
  return *r.group == '\0' ? r.field : std::string(r.group) + "." + r.field;
}

TEST(ConfigRangesTest, TheDocsListEveryRangeAsTheValidatorAppliesIt) {
  const std::string doc = testing::ReadFile(testing::SourceDir() + "/docs/config.md");
  for (const Range& r : Ranges()) {
    const std::string row = "| `" + Name(r) + "` | " + RangeText(r) + " |";
    EXPECT_NE(doc.find(row + "\n"), std::string::npos) << "docs/config.md lacks " << row;
  }
}

TEST(ConfigRangesTest, TheDefaultExperimentIsInsideEveryRange) {
  EXPECT_NO_THROW(ValidateExperiment(DefaultExperiment(), "default"));
}

// A config setting one field (line 4) to `value`.
std::string With(const Range& r, double value) {
  char number[64];
  std::snprintf(number, sizeof number, "%.17g", value);  // "nan", "inf" as text format reads them
  const std::string base =
      "target { colour: BLUE position { x: -1 y: 0 } }\n"
      "target { colour: RED position { x: 1 y: 0 } }\n"
      "sequence: \"B-R\"\n";
  if (*r.group == '\0') return base + r.field + ": " + number + "\n";
  return base + r.group + " {\n  " + r.field + ": " + number + "\n}\n";
}

bool Integral(const Range& r) {
  const auto* d = config::Experiment::descriptor();
  if (*r.group != '\0') d = d->FindFieldByName(r.group)->message_type();
  const auto type = d->FindFieldByName(r.field)->cpp_type();
  return type != google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE &&
         type != google::protobuf::FieldDescriptor::CPPTYPE_FLOAT;
}

TEST(ConfigRangesTest, JustOutsideEitherBoundIsRefusedAtTheLine) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const Range& r : Ranges()) {
    const bool integral = Integral(r);
    std::vector<double> out = {
        r.lo_open ? r.lo : (integral ? r.lo - 1 : std::nextafter(r.lo, -kInf)),
        r.hi_open ? r.hi : (integral ? r.hi + 1 : std::nextafter(r.hi, kInf))};
    if (!integral) out.insert(out.end(), {std::nan(""), kInf, -kInf});
    for (double v : out) {
      try {
        ParseExperiment(With(r, v), "r.textproto");
        ADD_FAILURE() << Name(r) << " = " << v << " accepted";
      } catch (const ConfigError& e) {
        const std::string want = "r.textproto:" + std::to_string(*r.group == '\0' ? 4 : 5) + ": " +
                                 Name(r) + " must be in " + RangeText(r) + ", got ";
        EXPECT_EQ(std::string(e.what()).rfind(want, 0), 0u) << e.what() << "\nwanted " << want;
      }
    }
  }
}

}  // namespace
}  // namespace bioforage
