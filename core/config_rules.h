// The pieces of config validation (core/config.cc's ValidateExperiment) that are tables rather
// than rules: where a field was written (its line, for errors), the range of every numeric field,
// and the checks of every string. docs/config.md lists the same ranges
// (tests/unit/core/config_ranges_test.cc holds the two together).
#ifndef BIOFORAGE_CORE_CONFIG_RULES_H_
#define BIOFORAGE_CORE_CONFIG_RULES_H_

#include <google/protobuf/text_format.h>

#include <initializer_list>
#include <string>
#include <variant>
#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage::config_rules {

// The fastest wheel speed the agent's read-out can ask for (agent/network.h: wheel_gain x
// baseline_hz = 0.002 m/s per Hz x 200 Hz): brain.forward_speed_mps and twice
// brain.turn_speed_mps stay within it (tests/unit/agent/agent_network_test.cc checks the product).
inline constexpr double kReadOutTopSpeedMps = 0.4;

// A path into the config: field names, with an index after repeated fields.
using PathPart = std::variant<const char*, int>;

// Finds the 1-based line of a field from the parser's location tree (0 if unknown) and throws
// ConfigError there.
class Locator {
 public:
  Locator(const google::protobuf::TextFormat::ParseInfoTree* tree, std::string file)
      : tree_(tree), file_(std::move(file)) {}

  int Line(const std::vector<PathPart>& path) const;
  // Whether the text wrote this field (always false without a location tree).
  bool Written(const std::vector<PathPart>& path) const;
  [[noreturn]] void Fail(std::initializer_list<PathPart> path, const std::string& message) const;
  [[noreturn]] void Fail(const std::vector<PathPart>& path, const std::string& message) const;

 private:
  const google::protobuf::TextFormat::ParseInfoTree* tree_;
  std::string file_;
};

// A number for a message, readably ("%g": 1e+308, never 300 digits).
std::string Num(double v);

// One numeric field's range: lo <= v <= hi, or lo < v (hi > v) when open. `note` follows the
// unit in messages ("(0: off)").
struct Range {
  const char* group;  // "brain"; "" for a field of Experiment itself
  const char* field;  // "vision_saturation_px"
  double lo, hi;
  bool lo_open, hi_open;
  const char* unit;  // "m", "px", "" for none
  const char* note;
};
const std::vector<Range>& Ranges();
// "(0, 20] m", "[0, 0.5] (a relative standard deviation)": as messages and docs/config.md say it.
std::string RangeText(const Range& range);

// Every numeric field within its range (non-finite values never are), then every string valid
// UTF-8, the arena's name and class. Throws ConfigError at the field's line.
void ValidateFields(const config::Experiment& e, const Locator& at);

}  // namespace bioforage::config_rules

#endif  // BIOFORAGE_CORE_CONFIG_RULES_H_
