#include "core/config.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include "core/colours.h"
#include "core/config_rules.h"
#include "core/start_poses.h"
#include "core/util/text_proto.h"

namespace bioforage {

extern const char* const kDefaultExperimentText;

namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;
using google::protobuf::TextFormat;

using config_rules::Locator;
using config_rules::Num;
using config_rules::PathPart;

// True if a disc of radius r at (x, y) lies inside the arena's walls.
bool DiscInside(const config::Arena& arena, double x, double y, double r) {
  if (arena.shape() == config::Arena::CIRCLE) {
    return std::hypot(x, y) + r <= arena.diameter_m() / 2.0;
  }
  return std::abs(x) + r <= arena.width_m() / 2.0 && std::abs(y) + r <= arena.height_m() / 2.0;
}

// The robots: their number and room in the arena (each field's range is checked before).
// Returns the radius of a robot's footprint (m).
double ValidateRobots(const config::Experiment& e, const Locator& at) {
  const config::Arena& arena = e.arena();
  if (e.robots() < 1) {
    at.Fail({"robots"}, "robots must be at least 1, got " + std::to_string(e.robots()));
  }
  if (e.robots() > 200) {
    at.Fail({"robots"}, "robots must be at most 200, got " + std::to_string(e.robots()));
  }
  const config::Robot& robot = e.robot();
  const double footprint = robot.length_m() * robot.width_m();
  const double arena_area = arena.shape() == config::Arena::CIRCLE
                                ? std::numbers::pi * std::pow(arena.diameter_m() / 2.0, 2)
                                : arena.width_m() * arena.height_m();
  if (footprint * 4.0 * e.robots() > arena_area) {
    at.Fail({"robots"}, std::to_string(e.robots()) + " robots of " + Num(robot.length_m()) +
                            " m x " + Num(robot.width_m()) + " m cannot fit in the arena");
  }
  const double robot_radius = 0.5 * std::hypot(robot.length_m(), robot.width_m());
  // The world places each start footprint this far from the walls (core/start_poses.h).
  if (!DiscInside(arena, 0, 0, robot_radius + kStartWallMarginM)) {
    at.Fail({"robot"}, "a robot does not fit inside the arena");
  }
  return robot_radius;
}

// The targets: one per colour, inside the arena, not overlapping. Returns their colours.
std::set<int> ValidateTargets(const config::Experiment& e, const Locator& at) {
  const config::Arena& arena = e.arena();
  if (e.target_size() == 0) at.Fail({"target"}, "the config has no target");
  std::set<int> colours;
  for (int i = 0; i < e.target_size(); ++i) {
    const config::Target& t = e.target(i);
    if (t.colour() == config::COLOUR_UNSPECIFIED) {
      at.Fail({"target", i}, "target " + std::to_string(i) + " has no colour");
    }
    if (!colours.insert(t.colour()).second) {
      at.Fail({"target", i, "colour"}, std::string("two targets are ") + Info(t.colour()).name);
    }
    if (!t.has_position()) {
      at.Fail({"target", i}, "target " + std::to_string(i) + " has no position");
    }
    if (!(t.radius_m() > 0 && t.radius_m() <= 5)) {
      at.Fail({"target", i, "radius_m"},
              "target radius_m must be in (0, 5] m, got " + Num(t.radius_m()));
    }
    if (!DiscInside(arena, t.position().x(), t.position().y(), t.radius_m())) {
      at.Fail({"target", i, "position"}, std::string(Info(t.colour()).name) + " target at (" +
                                             Num(t.position().x()) + ", " + Num(t.position().y()) +
                                             ") with radius " + Num(t.radius_m()) +
                                             " m lies outside the arena");
    }
    for (int j = 0; j < i; ++j) {
      const config::Target& u = e.target(j);
      const double d =
          std::hypot(t.position().x() - u.position().x(), t.position().y() - u.position().y());
      if (d < t.radius_m() + u.radius_m()) {
        at.Fail({"target", i, "position"}, std::string(Info(t.colour()).name) +
                                               " target overlaps the " + Info(u.colour()).name +
                                               " target");
      }
    }
  }
  return colours;
}

// The activation sequence: known colours, each once.
void ValidateSequence(const config::Experiment& e, const Locator& at,
                      const std::set<int>& colours) {
  std::vector<config::Colour> seq;
  try {
    seq = ParseSequence(e.sequence());
  } catch (const std::invalid_argument& ex) {
    at.Fail({"sequence"}, ex.what());
  }
  std::set<int> seen;
  for (config::Colour c : seq) {
    if (!colours.count(c)) {
      at.Fail({"sequence"}, std::string("sequence names ") + Info(c).name + " (" + Info(c).letter +
                                ") but no target has that colour");
    }
    if (!seen.insert(c).second) {
      at.Fail({"sequence"}, std::string("sequence names ") + Info(c).letter + " twice");
    }
  }
}

// Explicit start poses: known ids, inside the arena, not overlapping.
void ValidateStarts(const config::Experiment& e, const Locator& at, double robot_radius) {
  const config::Arena& arena = e.arena();
  std::set<int> ids;
  for (int i = 0; i < e.start_size(); ++i) {
    const config::RobotStart& s = e.start(i);
    if (!s.has_id() || s.id() < 0 || s.id() >= e.robots()) {
      at.Fail({"start", i, "id"}, "start id must be in 0.." + std::to_string(e.robots() - 1) +
                                      ", got " + std::to_string(s.id()));
    }
    if (!ids.insert(s.id()).second) {
      at.Fail({"start", i, "id"}, "duplicate robot id " + std::to_string(s.id()));
    }
    if (!s.has_position()) at.Fail({"start", i}, "start has no position");
    if (!(std::abs(s.heading_deg()) <= 360)) {
      at.Fail({"start", i, "heading_deg"},
              "start heading_deg must be in [-360, 360] deg, got " + Num(s.heading_deg()));
    }
    if (!DiscInside(arena, s.position().x(), s.position().y(), robot_radius)) {
      at.Fail({"start", i, "position"},
              "robot " + std::to_string(s.id()) + " start lies outside the arena");
    }
    for (int j = 0; j < i; ++j) {
      const config::RobotStart& o = e.start(j);
      if (std::hypot(s.position().x() - o.position().x(), s.position().y() - o.position().y()) <
          2 * robot_radius) {
        at.Fail({"start", i, "position"}, "robots " + std::to_string(s.id()) + " and " +
                                              std::to_string(o.id()) + " start overlapping");
      }
    }
  }
}

// The rules between fields of the brain (each field's range is checked before), as the agent's
// threshold adaptation and search turns need them.
void ValidateBrain(const config::Experiment& e, const Locator& at) {
  const config::Brain& b = e.brain();
  if (!(b.vth_min() <= b.vth_initial() && b.vth_initial() <= b.vth_max())) {
    at.Fail({"brain", "vth_initial"}, "brain needs vth_min <= vth_initial <= vth_max, got " +
                                          Num(b.vth_min()) + ", " + Num(b.vth_initial()) + ", " +
                                          Num(b.vth_max()));
  }
  // A rotation up to a third longer than search_turn_deg still ends before the clock's next
  // beat (docs/model.md, "Searching in steps of 45 deg").
  const double spread = b.search_turn_spread_deg();
  if (!(spread >= 0 && spread <= b.search_turn_deg() / 3.0)) {
    at.Fail({"brain", "search_turn_spread_deg"},
            "brain.search_turn_spread_deg must be in [0, search_turn_deg / 3 = " +
                Num(b.search_turn_deg() / 3.0) + "] deg, got " + Num(spread));
  }
}

// The start poses the world will draw: a config whose robots cannot all be placed fails here,
// not in the world process.
void ValidatePlacement(const config::Experiment& e, const Locator& at) {
  try {
    StartPoses(e);
  } catch (const std::runtime_error& err) {
    at.Fail({"robots"}, err.what());
  }
}

// The robots' controllers (docs/controllers.md): ids in range, each robot named once, a program
// only for CONTROLLER_PROGRAM, the response-threshold parameters in range.
void ValidateResponseThreshold(const config::ResponseThreshold& rt, const Locator& at,
                               std::initializer_list<PathPart> where) {
  auto fail = [&](const std::string& message) { at.Fail(where, message); };
  if (!(rt.theta_min() > 0 && rt.theta_min() <= rt.theta_initial() &&
        rt.theta_initial() <= rt.theta_max() && std::isfinite(rt.theta_max()))) {
    fail("response_threshold needs 0 < theta_min <= theta_initial <= theta_max, got " +
         Num(rt.theta_min()) + ", " + Num(rt.theta_initial()) + ", " + Num(rt.theta_max()));
  }
  if (!(rt.xi_per_s() >= 0 && rt.phi_per_s() >= 0 && std::isfinite(rt.xi_per_s()) &&
        std::isfinite(rt.phi_per_s()))) {
    fail("response_threshold.xi_per_s and phi_per_s must be >= 0 per s");
  }
  if (!(rt.delta_per_s() > 0 && std::isfinite(rt.delta_per_s()))) {
    fail("response_threshold.delta_per_s must be > 0 per s, got " + Num(rt.delta_per_s()));
  }
  if (!(rt.decision_period_s() > 0 && rt.decision_period_s() <= 3600)) {
    fail("response_threshold.decision_period_s must be in (0, 3600] s, got " +
         Num(rt.decision_period_s()));
  }
}

void ValidateController(const config::Controller& c, const Locator& at,
                        std::initializer_list<PathPart> where) {
  const bool program = c.kind() == config::Controller::CONTROLLER_PROGRAM;
  if (program && c.program().empty()) {
    at.Fail(where, "a controller of kind CONTROLLER_PROGRAM needs its program");
  }
  if (!program && !c.program().empty()) {
    at.Fail(where,
            "controller.program \"" + c.program() + "\" is only for kind CONTROLLER_PROGRAM");
  }
  ValidateResponseThreshold(c.response_threshold(), at, where);
}

void ValidateControllers(const config::Experiment& e, const Locator& at) {
  ValidateController(e.controller(), at, {"controller"});
  std::set<int> named;
  for (int i = 0; i < e.robot_controller_size(); ++i) {
    const config::RobotController& rc = e.robot_controller(i);
    if (rc.id_size() == 0) at.Fail({"robot_controller", i}, "robot_controller names no robot id");
    for (int id : rc.id()) {
      if (id < 0 || id >= e.robots()) {
        at.Fail({"robot_controller", i}, "robot_controller id " + std::to_string(id) +
                                             " is not a robot (0.." +
                                             std::to_string(e.robots() - 1) + ")");
      }
      if (!named.insert(id).second) {
        at.Fail({"robot_controller", i},
                "robot " + std::to_string(id) + " is given a controller twice");
      }
    }
    ValidateController(rc.controller(), at, {"robot_controller", i, "controller"});
  }
}

void Validate(const config::Experiment& e, const Locator& at) {
  config_rules::ValidateFields(e, at);
  const double robot_radius = ValidateRobots(e, at);
  const std::set<int> colours = ValidateTargets(e, at);
  ValidateSequence(e, at, colours);
  ValidateStarts(e, at, robot_radius);
  ValidateBrain(e, at);
  ValidateControllers(e, at);
  ValidatePlacement(e, at);
}

// Sets every unset singular field to its default, recursively.
void FillDefaults(Message* msg) {
  const Descriptor* desc = msg->GetDescriptor();
  const Reflection* refl = msg->GetReflection();
  for (int i = 0; i < desc->field_count(); ++i) {
    const FieldDescriptor* f = desc->field(i);
    if (f->is_repeated()) {
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
        for (int j = 0; j < refl->FieldSize(*msg, f); ++j) {
          FillDefaults(refl->MutableRepeatedMessage(msg, f, j));
        }
      }
      continue;
    }
    if (f->containing_oneof() != nullptr) continue;
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_MESSAGE:
        FillDefaults(refl->MutableMessage(msg, f));
        break;
      case FieldDescriptor::CPPTYPE_INT32:
        if (!refl->HasField(*msg, f)) refl->SetInt32(msg, f, f->default_value_int32());
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        if (!refl->HasField(*msg, f)) refl->SetInt64(msg, f, f->default_value_int64());
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        if (!refl->HasField(*msg, f)) refl->SetUInt32(msg, f, f->default_value_uint32());
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        if (!refl->HasField(*msg, f)) refl->SetUInt64(msg, f, f->default_value_uint64());
        break;
      case FieldDescriptor::CPPTYPE_DOUBLE:
        if (!refl->HasField(*msg, f)) refl->SetDouble(msg, f, f->default_value_double());
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        if (!refl->HasField(*msg, f)) refl->SetFloat(msg, f, f->default_value_float());
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        if (!refl->HasField(*msg, f)) refl->SetBool(msg, f, f->default_value_bool());
        break;
      case FieldDescriptor::CPPTYPE_ENUM:
        if (!refl->HasField(*msg, f)) refl->SetEnum(msg, f, f->default_value_enum());
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        // An empty default stays unset: the same value, and a config printed with its
        // defaults then does not write `name: ""`, which the validator refuses.
        if (!refl->HasField(*msg, f) && !f->default_value_string().empty()) {
          refl->SetString(msg, f, f->default_value_string());
        }
        break;
    }
  }
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         message),
      file_(std::move(file)),
      line_(line),
      message_(message) {}

std::string ReadFileOrThrow(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "cannot read the file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

config::Experiment ParseExperiment(const std::string& text, const std::string& name) {
  config::Experiment experiment;
  TextFormat::ParseInfoTree tree;
  ParseTextProto(text, name, &experiment, &tree);
  Validate(experiment, Locator(&tree, name));
  FillDefaults(&experiment);
  return experiment;
}

config::Experiment LoadExperiment(const std::string& path) {
  return ParseExperiment(ReadFileOrThrow(path), path);
}

const std::string& DefaultExperimentText() {
  static const std::string text(kDefaultExperimentText);
  return text;
}

config::Experiment DefaultExperiment() {
  return ParseExperiment(DefaultExperimentText(), "<embedded default config>");
}

void ValidateExperiment(const config::Experiment& experiment, const std::string& origin) {
  Validate(experiment, Locator(nullptr, origin));
}

config::Experiment WithDefaultsWritten(const config::Experiment& experiment) {
  config::Experiment full = experiment;
  FillDefaults(&full);
  return full;
}

std::string ExperimentToText(const config::Experiment& experiment) {
  const config::Experiment full = WithDefaultsWritten(experiment);
  std::string out;
  TextFormat::Printer printer;
  printer.PrintToString(full, &out);
  return out;
}

}  // namespace bioforage
