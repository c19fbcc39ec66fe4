#include "core/config.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <set>
#include <sstream>
#include <variant>
#include <vector>

#include "core/colours.h"
#include "core/util/text_proto.h"

namespace bioforage {

extern const char* const kDefaultExperimentText;

namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;
using google::protobuf::TextFormat;

// A path into the config: field names, with an index after repeated fields.
using PathPart = std::variant<const char*, int>;

// Finds the 1-based line of a field from the parser's location tree; 0 if unknown.
class Locator {
 public:
  Locator(const TextFormat::ParseInfoTree* tree, std::string file)
      : tree_(tree), file_(std::move(file)) {}

  int Line(std::initializer_list<PathPart> path) const {
    if (tree_ == nullptr) return 0;
    const TextFormat::ParseInfoTree* tree = tree_;
    const Descriptor* desc = config::Experiment::descriptor();
    int best = 0;
    std::vector<PathPart> parts(path);
    for (size_t i = 0; i < parts.size(); ++i) {
      if (!std::holds_alternative<const char*>(parts[i])) return best;
      const FieldDescriptor* field = desc->FindFieldByName(std::get<const char*>(parts[i]));
      if (field == nullptr) return best;
      int index = -1;
      if (field->is_repeated()) {
        index = 0;
        if (i + 1 < parts.size() && std::holds_alternative<int>(parts[i + 1])) {
          index = std::get<int>(parts[++i]);
        }
      }
      const auto loc = tree->GetLocation(field, index);
      if (loc.line < 0) return best;
      best = loc.line + 1;
      if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) return best;
      tree = tree->GetTreeForNested(field, index);
      if (tree == nullptr) return best;
      desc = field->message_type();
    }
    return best;
  }

  [[noreturn]] void Fail(std::initializer_list<PathPart> path, const std::string& message) const {
    throw ConfigError(file_, Line(path), message);
  }

 private:
  const TextFormat::ParseInfoTree* tree_;
  std::string file_;
};

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// True if a disc of radius r at (x, y) lies inside the arena's walls.
bool DiscInside(const config::Arena& arena, double x, double y, double r) {
  if (arena.shape() == config::Arena::CIRCLE) {
    return std::hypot(x, y) + r <= arena.diameter_m() / 2.0;
  }
  return std::abs(x) + r <= arena.width_m() / 2.0 && std::abs(y) + r <= arena.height_m() / 2.0;
}

// The arena's size and walls.
void ValidateArena(const config::Experiment& e, const Locator& at) {
  const config::Arena& arena = e.arena();
  if (arena.shape() == config::Arena::RECTANGLE) {
    if (!(arena.width_m() > 0)) at.Fail({"arena", "width_m"}, "arena.width_m must be > 0");
    if (!(arena.height_m() > 0)) at.Fail({"arena", "height_m"}, "arena.height_m must be > 0");
  } else if (!(arena.diameter_m() > 0)) {
    at.Fail({"arena", "diameter_m"}, "arena.diameter_m must be > 0");
  }
  if (!(arena.wall_height_m() > 0)) {
    at.Fail({"arena", "wall_height_m"}, "arena.wall_height_m must be > 0");
  }
  if (!(arena.wall_thickness_m() > 0)) {
    at.Fail({"arena", "wall_thickness_m"}, "arena.wall_thickness_m must be > 0");
  }
}

// The robots: their number, body and room in the arena. Returns the radius of a robot's
// footprint (m).
double ValidateRobots(const config::Experiment& e, const Locator& at) {
  const config::Arena& arena = e.arena();
  if (e.robots() < 1) {
    at.Fail({"robots"}, "robots must be at least 1, got " + std::to_string(e.robots()));
  }
  if (e.robots() > 200) {
    at.Fail({"robots"}, "robots must be at most 200, got " + std::to_string(e.robots()));
  }
  if (e.cycles() < 1) {
    at.Fail({"cycles"}, "cycles must be at least 1, got " + std::to_string(e.cycles()));
  }
  const config::Robot& robot = e.robot();
  if (!(robot.length_m() > 0)) at.Fail({"robot", "length_m"}, "robot.length_m must be > 0");
  if (!(robot.width_m() > 0)) at.Fail({"robot", "width_m"}, "robot.width_m must be > 0");
  if (!(robot.height_m() > 0)) at.Fail({"robot", "height_m"}, "robot.height_m must be > 0");
  if (!(robot.mass_kg() > 0)) at.Fail({"robot", "mass_kg"}, "robot.mass_kg must be > 0");
  if (!(robot.wheel_base_m() > 0)) {
    at.Fail({"robot", "wheel_base_m"}, "robot.wheel_base_m must be > 0");
  }
  if (!(robot.max_wheel_speed_mps() > 0)) {
    at.Fail({"robot", "max_wheel_speed_mps"}, "robot.max_wheel_speed_mps must be > 0");
  }
  if (!(robot.max_wheel_accel_mps2() > 0)) {
    at.Fail({"robot", "max_wheel_accel_mps2"}, "robot.max_wheel_accel_mps2 must be > 0");
  }
  if (!(robot.friction() >= 0)) at.Fail({"robot", "friction"}, "robot.friction must be >= 0");
  if (!(robot.wheel_speed_noise() >= 0 && robot.wheel_speed_noise() <= 0.5)) {
    at.Fail({"robot", "wheel_speed_noise"},
            "robot.wheel_speed_noise must be in [0, 0.5] (a relative standard deviation), got " +
                Num(robot.wheel_speed_noise()));
  }
  const double footprint = robot.length_m() * robot.width_m();
  const double arena_area = arena.shape() == config::Arena::CIRCLE
                                ? std::numbers::pi * std::pow(arena.diameter_m() / 2.0, 2)
                                : arena.width_m() * arena.height_m();
  if (footprint * 4.0 * e.robots() > arena_area) {
    at.Fail({"robots"}, std::to_string(e.robots()) + " robots of " + Num(robot.length_m()) +
                            " m x " + Num(robot.width_m()) + " m cannot fit in the arena");
  }
  const double robot_radius = 0.5 * std::hypot(robot.length_m(), robot.width_m());
  if (!DiscInside(arena, 0, 0, robot_radius)) {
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
    if (!(t.radius_m() > 0)) {
      at.Fail({"target", i, "radius_m"}, "target radius_m must be > 0");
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

// The sensors and the physics step.
void ValidateSensorsAndPhysics(const config::Experiment& e, const Locator& at) {
  const config::Sensors& sn = e.sensors();
  if (sn.camera_width_px() < 3 || sn.camera_width_px() > 1024) {
    at.Fail({"sensors", "camera_width_px"}, "sensors.camera_width_px must be in 3..1024");
  }
  if (sn.camera_height_px() < 1 || sn.camera_height_px() > 1024) {
    at.Fail({"sensors", "camera_height_px"}, "sensors.camera_height_px must be in 1..1024");
  }
  if (!(sn.camera_fov_deg() > 0 && sn.camera_fov_deg() < 180)) {
    at.Fail({"sensors", "camera_fov_deg"}, "sensors.camera_fov_deg must be in (0, 180)");
  }
  if (!(sn.camera_height_m() > 0)) {
    at.Fail({"sensors", "camera_height_m"}, "sensors.camera_height_m must be > 0");
  }
  if (!(sn.camera_tilt_deg() >= 0 && sn.camera_tilt_deg() < 90)) {
    at.Fail({"sensors", "camera_tilt_deg"}, "sensors.camera_tilt_deg must be in [0, 90)");
  }
  if (!(sn.range_max_m() > 0)) at.Fail({"sensors", "range_max_m"}, "range_max_m must be > 0");
  if (sn.rays_per_side() < 1 || sn.rays_per_side() > 32) {
    at.Fail({"sensors", "rays_per_side"}, "sensors.rays_per_side must be in 1..32");
  }

  // Physics.
  const config::Physics& ph = e.physics();
  if (!(ph.control_period_s() > 0 && ph.control_period_s() <= 1.0)) {
    at.Fail({"physics", "control_period_s"}, "physics.control_period_s must be in (0, 1] s");
  }
  if (ph.substeps() < 1 || ph.substeps() > 100) {
    at.Fail({"physics", "substeps"}, "physics.substeps must be in 1..100");
  }
  if (!(ph.gravity_mps2() > 0)) at.Fail({"physics", "gravity_mps2"}, "gravity must be > 0");
}

// The brain and the timing of the run.
void ValidateBrainAndTiming(const config::Experiment& e, const Locator& at) {
  const config::Brain& b = e.brain();
  if (!(b.alpha() >= 0 && b.alpha() <= 1)) {
    at.Fail({"brain", "alpha"}, "brain.alpha must be in [0, 1], got " + Num(b.alpha()));
  }
  if (!(b.vth_min() <= b.vth_initial() && b.vth_initial() <= b.vth_max())) {
    at.Fail({"brain", "vth_initial"}, "brain needs vth_min <= vth_initial <= vth_max");
  }
  if (b.ltm_window() < 1 || b.ltm_window() > 1000) {
    at.Fail({"brain", "ltm_window"}, "brain.ltm_window must be in 1..1000");
  }
  if (!(b.neuron_dt_ms() > 0 && b.neuron_dt_ms() <= 1.0)) {
    at.Fail({"brain", "neuron_dt_ms"}, "brain.neuron_dt_ms must be in (0, 1] ms");
  }
  if (!(b.forward_speed_mps() > 0)) {
    at.Fail({"brain", "forward_speed_mps"}, "brain.forward_speed_mps must be > 0");
  }
  if (!(b.input_noise() >= 0 && b.input_noise() <= 100)) {
    at.Fail({"brain", "input_noise"},
            "brain.input_noise must be in [0, 100] (unit of I), got " + Num(b.input_noise()));
  }
  // A rotation up to a third longer than search_turn_deg still ends before the clock's next
  // beat (docs/model.md, "Searching in steps of 45 deg").
  const double spread = b.search_turn_spread_deg();
  if (!(spread >= 0 && spread <= b.search_turn_deg() / 3.0)) {
    at.Fail({"brain", "search_turn_spread_deg"},
            "brain.search_turn_spread_deg must be in [0, search_turn_deg / 3 = " +
                Num(b.search_turn_deg() / 3.0) + "] deg, got " + Num(spread));
  }
  if (!(b.hunger_after_s() >= 0)) {
    at.Fail({"brain", "hunger_after_s"},
            "brain.hunger_after_s must be >= 0 s (0: off), got " + Num(b.hunger_after_s()));
  }
  if (!(b.hunger_rate_per_s() > 0 && std::isfinite(b.hunger_rate_per_s()))) {
    at.Fail({"brain", "hunger_rate_per_s"},
            "brain.hunger_rate_per_s must be > 0 per s, got " + Num(b.hunger_rate_per_s()));
  }
  const double forward = e.retrieval().search_forward_m();
  if (!(forward >= 0 && forward <= 10)) {
    at.Fail({"retrieval", "search_forward_m"},
            "retrieval.search_forward_m must be in [0, 10] m, got " + Num(forward));
  }
  const double leave = e.retrieval().leave_m();
  if (!(leave >= 0 && leave <= 10)) {
    at.Fail({"retrieval", "leave_m"}, "retrieval.leave_m must be in [0, 10] m, got " + Num(leave));
  }

  // Timing.
  const config::Timing& tm = e.timing();
  if (!(tm.agent_timeout_s() > 0)) at.Fail({"timing", "agent_timeout_s"}, "must be > 0");
  if (!(tm.peer_timeout_s() > 0)) at.Fail({"timing", "peer_timeout_s"}, "must be > 0");
  if (!(tm.lost_wait_s() >= 0)) at.Fail({"timing", "lost_wait_s"}, "must be >= 0");
  if (!(tm.startup_timeout_s() > 0)) at.Fail({"timing", "startup_timeout_s"}, "must be > 0");
  if (!(tm.join_wait_s() >= 0)) at.Fail({"timing", "join_wait_s"}, "must be >= 0");
  if (tm.record_pose_every() < 1) at.Fail({"timing", "record_pose_every"}, "must be >= 1");
  if (!(e.max_sim_time_s() >= 0)) at.Fail({"max_sim_time_s"}, "max_sim_time_s must be >= 0");
  if (e.until_stable_cycles() < 0) {
    at.Fail({"until_stable_cycles"}, "until_stable_cycles must be >= 0 (0: off), got " +
                                         std::to_string(e.until_stable_cycles()));
  }
  if (!(e.stall_time_s() >= 0 && std::isfinite(e.stall_time_s()))) {
    at.Fail({"stall_time_s"}, "stall_time_s must be >= 0 s (0: off), got " + Num(e.stall_time_s()));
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
  ValidateArena(e, at);
  const double robot_radius = ValidateRobots(e, at);
  const std::set<int> colours = ValidateTargets(e, at);
  ValidateSequence(e, at, colours);
  ValidateStarts(e, at, robot_radius);
  ValidateSensorsAndPhysics(e, at);
  ValidateBrainAndTiming(e, at);
  ValidateControllers(e, at);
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
        if (!refl->HasField(*msg, f)) refl->SetString(msg, f, f->default_value_string());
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
