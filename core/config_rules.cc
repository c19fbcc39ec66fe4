#include "core/config_rules.h"

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "core/config.h"
#include "core/util/utf8.h"

namespace bioforage::config_rules {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;
using google::protobuf::TextFormat;

// Where the text wrote the field at `path`: its line (or the deepest part found), and whether
// the whole path was written.
struct Found {
  int line = 0;       // 1-based, 0 if unknown
  bool whole = true;  // the whole path was found
};

Found Find(const TextFormat::ParseInfoTree* tree, const std::vector<PathPart>& parts) {
  Found out;
  if (tree == nullptr) return {0, false};
  const Descriptor* desc = config::Experiment::descriptor();
  for (size_t i = 0; i < parts.size(); ++i) {
    out.whole = false;
    if (!std::holds_alternative<const char*>(parts[i])) return out;
    const FieldDescriptor* field = desc->FindFieldByName(std::get<const char*>(parts[i]));
    if (field == nullptr) return out;
    int index = -1;
    if (field->is_repeated()) {
      index = 0;
      if (i + 1 < parts.size() && std::holds_alternative<int>(parts[i + 1])) {
        index = std::get<int>(parts[++i]);
      }
    }
    const auto loc = tree->GetLocation(field, index);
    if (loc.line < 0) return out;
    out.line = loc.line + 1;
    out.whole = i + 1 == parts.size();
    if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) return out;
    tree = tree->GetTreeForNested(field, index);
    if (tree == nullptr) return out;
    desc = field->message_type();
  }
  return out;
}

// The numeric value of a singular field; false if it is not numeric.
bool NumberOf(const Message& m, const FieldDescriptor* f, double* v) {
  const Reflection* r = m.GetReflection();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      *v = r->GetInt32(m, f);
      return true;
    case FieldDescriptor::CPPTYPE_INT64:
      *v = static_cast<double>(r->GetInt64(m, f));
      return true;
    case FieldDescriptor::CPPTYPE_UINT32:
      *v = r->GetUInt32(m, f);
      return true;
    case FieldDescriptor::CPPTYPE_UINT64:
      *v = static_cast<double>(r->GetUInt64(m, f));
      return true;
    case FieldDescriptor::CPPTYPE_DOUBLE:
      *v = r->GetDouble(m, f);
      return true;
    case FieldDescriptor::CPPTYPE_FLOAT:
      *v = r->GetFloat(m, f);
      return true;
    default:
      return false;
  }
}

void CheckRange(const config::Experiment& e, const Range& r, const Locator& at) {
  const Message* m = &e;
  const Descriptor* desc = config::Experiment::descriptor();
  if (*r.group != '\0') {
    const FieldDescriptor* g = desc->FindFieldByName(r.group);
    m = &e.GetReflection()->GetMessage(e, g);
    desc = g->message_type();
  }
  const FieldDescriptor* f = desc->FindFieldByName(r.field);
  double v = 0;
  if (f == nullptr || !NumberOf(*m, f, &v)) {
    throw std::logic_error(std::string("config range of unknown field ") + r.group + "." + r.field);
  }
  const bool above = r.lo_open ? v > r.lo : v >= r.lo;
  const bool below = r.hi_open ? v < r.hi : v <= r.hi;
  if (above && below) return;  // false for nan too
  const std::string name = *r.group == '\0' ? r.field : std::string(r.group) + "." + r.field;
  std::vector<PathPart> path;
  if (*r.group != '\0') path.push_back(r.group);
  path.push_back(r.field);
  at.Fail(path, name + " must be in " + RangeText(r) + ", got " + Num(v));
}

// Every string field of `m` (recursively) valid UTF-8: they go into JSON and reports.
void CheckStrings(const Message& m, std::vector<PathPart>* path, const Locator& at) {
  const Descriptor* desc = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  for (int i = 0; i < desc->field_count(); ++i) {
    const FieldDescriptor* f = desc->field(i);
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      path->push_back(f->name().c_str());
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(m, f); ++k) {
          path->push_back(k);
          CheckStrings(r->GetRepeatedMessage(m, f, k), path, at);
          path->pop_back();
        }
      } else if (r->HasField(m, f)) {
        CheckStrings(r->GetMessage(m, f), path, at);
      }
      path->pop_back();
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_STRING && !f->is_repeated() &&
               !ValidUtf8(r->GetString(m, f))) {
      path->push_back(f->name().c_str());
      std::string name;
      for (const PathPart& part : *path) {
        if (const char* const* field = std::get_if<const char*>(&part)) {
          name += (name.empty() ? "" : ".") + std::string(*field);
        }
      }
      at.Fail(*path, name + " is not valid UTF-8 text");
    }
  }
}

void CheckArenaNames(const config::Arena& arena, const Locator& at) {
  const std::string& name = arena.name();
  if (name.empty() && at.Written({"arena", "name"})) {
    at.Fail({"arena", "name"}, "arena.name is empty: give a name (e.g. \"A1\") or leave it out");
  }
  constexpr size_t kMaxName = 64;
  if (name.size() > kMaxName) {
    at.Fail({"arena", "name"}, "arena.name has " + std::to_string(name.size()) +
                                   " bytes, at most " + std::to_string(kMaxName));
  }
  for (char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      at.Fail({"arena", "name"}, "arena.name holds a control character");
    }
  }
  const std::string& cls = arena.arena_class();
  if (!cls.empty() && cls != "asymmetric" && cls != "competitive" && cls != "symmetric") {
    at.Fail({"arena", "arena_class"},
            "arena.arena_class must be \"asymmetric\", \"competitive\" or \"symmetric\" (or left "
            "out), got \"" +
                cls + "\"");
  }
}

}  // namespace

int Locator::Line(const std::vector<PathPart>& path) const { return Find(tree_, path).line; }

bool Locator::Written(const std::vector<PathPart>& path) const { return Find(tree_, path).whole; }

void Locator::Fail(std::initializer_list<PathPart> path, const std::string& message) const {
  Fail(std::vector<PathPart>(path), message);
}

void Locator::Fail(const std::vector<PathPart>& path, const std::string& message) const {
  throw ConfigError(file_, Line(path), message);
}

std::string Num(double v) {
  char buf[32];
  // Whole numbers as such (1048576, 2147483648), the rest in 6 significant digits (1e+308).
  const bool whole = std::isfinite(v) && std::abs(v) < 1e15 && v == std::trunc(v);
  std::snprintf(buf, sizeof buf, whole ? "%.0f" : "%g", v);
  return buf;
}

std::string RangeText(const Range& r) {
  std::string text =
      std::string(r.lo_open ? "(" : "[") + Num(r.lo) + ", " + Num(r.hi) + (r.hi_open ? ")" : "]");
  if (*r.unit != '\0') text += std::string(" ") + r.unit;
  if (*r.note != '\0') text += std::string(" ") + r.note;
  return text;
}

const std::vector<Range>& Ranges() {
  // {group, field, lo, hi, lo open, hi open, unit, note}
  static const std::vector<Range> kRanges = {
      // The arena: at most 20 m a side, so its top-down picture (200 px/m) stays below 50 MB.
      {"arena", "width_m", 0, 20, true, false, "m", ""},
      {"arena", "height_m", 0, 20, true, false, "m", ""},
      {"arena", "diameter_m", 0, 20, true, false, "m", ""},
      {"arena", "wall_height_m", 0, 5, true, false, "m", ""},
      {"arena", "wall_thickness_m", 0, 1, true, false, "m", ""},
      {"robot", "length_m", 0, 2, true, false, "m", ""},
      {"robot", "width_m", 0, 2, true, false, "m", ""},
      {"robot", "height_m", 0, 2, true, false, "m", ""},
      {"robot", "mass_kg", 0, 1000, true, false, "kg", ""},
      {"robot", "wheel_base_m", 0, 2, true, false, "m", ""},
      {"robot", "max_wheel_speed_mps", 0, 10, true, false, "m/s", ""},
      {"robot", "friction", 0, 10, false, false, "", ""},
      {"robot", "max_wheel_accel_mps2", 0, 100, true, false, "m/s^2", ""},
      {"robot", "wheel_speed_noise", 0, 0.5, false, false, "", "(a relative standard deviation)"},
      {"sensors", "camera_width_px", 3, 1024, false, false, "px", ""},
      {"sensors", "camera_height_px", 1, 1024, false, false, "px", ""},
      {"sensors", "camera_fov_deg", 0, 180, true, true, "deg", ""},
      {"sensors", "camera_height_m", 0, 5, true, false, "m", ""},
      {"sensors", "camera_tilt_deg", 0, 90, false, true, "deg", ""},
      {"sensors", "range_max_m", 0, 20, true, false, "m", ""},
      {"sensors", "range_side_angle_deg", 0, 180, false, false, "deg", ""},
      {"sensors", "rays_per_side", 1, 32, false, false, "", ""},
      {"sensors", "range_side_spread_deg", 0, 180, false, false, "deg", ""},
      // A tick of at least 1 ms, so that a run's simulated time cannot take forever; it then
      // holds at least one neuron step (brain.neuron_dt_ms <= 1 ms).
      {"physics", "control_period_s", 0.001, 1, false, false, "s", ""},
      {"physics", "substeps", 1, 100, false, false, "", ""},
      {"physics", "gravity_mps2", 0, 100, true, false, "m/s^2", ""},
      {"brain", "alpha", 0, 1, false, false, "", ""},
      {"brain", "dv_depolarise", 0, 100, false, false, "", ""},
      {"brain", "dv_hyperpolarise", -100, 0, false, false, "", ""},
      {"brain", "vth_initial", -1000, 1000, false, false, "", "(unit of I)"},
      {"brain", "vth_min", -1000, 1000, false, false, "", "(unit of I)"},
      {"brain", "vth_max", -1000, 1000, false, false, "", "(unit of I)"},
      {"brain", "i_ina", 0, 1000, false, false, "", "(unit of I)"},
      {"brain", "ltm_window", 1, 1000, false, false, "Rw", ""},
      {"brain", "ltm_gain", 0, 100, false, false, "", ""},
      // At least 0.1 ms: the calibration and every tick cost in proportion to 1 / dt.
      {"brain", "neuron_dt_ms", 0.1, 1, false, false, "ms", ""},
      {"brain", "forward_speed_mps", 0, kReadOutTopSpeedMps, true, false, "m/s",
       "(the read-out's fastest)"},
      {"brain", "turn_speed_mps", 0, kReadOutTopSpeedMps / 2, true, false, "m/s",
       "(half the read-out's fastest)"},
      {"brain", "search_turn_deg", 0, 360, true, false, "deg", ""},
      {"brain", "avoid_distance_m", 0, 20, true, false, "m", ""},
      {"brain", "input_noise", 0, 100, false, false, "", "(unit of I)"},
      {"brain", "vision_hue_tolerance_deg", 0, 90, true, true, "deg", ""},
      {"brain", "vision_min_saturation", 0, 1, false, false, "", ""},
      {"brain", "vision_min_value", 0, 1, false, false, "", ""},
      {"brain", "vision_saturation_px", 0, 1024 * 1024, true, false, "px", ""},
      {"brain", "vision_min_blob_px", 0, 1024 * 1024, false, false, "px", ""},
      {"brain", "hunger_after_s", 0, 1e6, false, false, "s", "(0: off)"},
      {"brain", "hunger_rate_per_s", 0, 1000, true, false, "per s", ""},
      {"timing", "agent_timeout_s", 0, 3600, true, false, "s", ""},
      {"timing", "peer_timeout_s", 0, 3600, true, false, "s", ""},
      {"timing", "startup_timeout_s", 0, 3600, true, false, "s", ""},
      {"timing", "join_wait_s", 0, 3600, false, false, "s", ""},
      {"timing", "record_pose_every", 1, 1e6, false, false, "ticks", ""},
      {"timing", "lost_wait_s", 0, 86400, false, false, "s", ""},
      {"retrieval", "search_forward_m", 0, 10, false, false, "m", ""},
      {"retrieval", "leave_m", 0, 10, false, false, "m", ""},
      {"retrieval", "escape_after_turns", 0, 1000, false, false, "rotations", "(0: off)"},
      {"retrieval", "escape_m", 0, 10, true, false, "m", ""},
      {"", "cycles", 1, 1e7, false, false, "Rw", ""},
      {"", "max_sim_time_s", 0, 1e9, false, false, "s", "(0: no limit)"},
      {"", "until_stable_cycles", 0, 1e7, false, false, "Rw", "(0: off)"},
      {"", "stall_time_s", 0, 1e9, false, false, "s", "(0: off)"},
  };
  return kRanges;
}

void ValidateFields(const config::Experiment& e, const Locator& at) {
  for (const Range& r : Ranges()) CheckRange(e, r, at);
  std::vector<PathPart> path;
  CheckStrings(e, &path, at);
  CheckArenaNames(e.arena(), at);
}

}  // namespace bioforage::config_rules
