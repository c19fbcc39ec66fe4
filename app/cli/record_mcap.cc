#include "app/cli/record_mcap.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <vector>

#include "app/cli/foxglove_schemas.h"
#include "app/report/html.h"
#include "core/arena.h"
#include "core/colours.h"
#include "core/mcap_writer.h"
#include "world/camera.h"

namespace bioforage::cli {
namespace {

using Json = nlohmann::json;

constexpr char kArenaFrame[] = "arena";

uint64_t Nanoseconds(double t_s) {
  return static_cast<uint64_t>(std::llround(std::max(0.0, t_s) * 1e9));
}
Json Time(double t_s) {
  const uint64_t ns = Nanoseconds(t_s);
  return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}};
}
Json Vec(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};
Quat Multiply(const Quat& a, const Quat& b) {
  return {
      a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
      a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}
Quat Yaw(double theta) { return {0, 0, std::sin(theta / 2), std::cos(theta / 2)}; }
Json ToJson(const Quat& q) { return {{"x", q.x}, {"y", q.y}, {"z", q.z}, {"w", q.w}}; }
Json Pose(double x, double y, double z, const Quat& q = Quat()) {
  return {{"position", Vec(x, y, z)}, {"orientation", ToJson(q)}};
}
Json Colour(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
Json Colour(const std::array<uint8_t, 3>& rgb, double a) {
  return Colour(rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, a);
}
Json Cube(Json pose, Json size, Json colour) {
  return {{"pose", std::move(pose)}, {"size", std::move(size)}, {"color", std::move(colour)}};
}
Json Label(const std::string& text, double z, double size) {
  return {{"pose", Pose(0, 0, z)},    {"billboard", true},           {"font_size", size},
          {"scale_invariant", false}, {"color", Colour(0, 0, 0, 1)}, {"text", text}};
}
Json Entity(const std::string& id, const std::string& frame, double t_s, bool frame_locked) {
  Json e = {
      {"timestamp", Time(t_s)},       {"frame_id", frame},        {"id", id}, {"lifetime", Time(0)},
      {"frame_locked", frame_locked}, {"metadata", Json::array()}};
  for (const char* p :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
    e[p] = Json::array();
  }
  return e;
}

// The camera's frame on robot N: at its front edge, camera_height_m up, pitched down by
// camera_tilt_deg, in the optical convention of foxglove.RawImage (x right, y down, z forward).
Quat CameraRotation(double tilt_rad) {
  const Quat pitch = {0, std::sin(tilt_rad / 2), 0, std::cos(tilt_rad / 2)};  // about +y: down
  return Multiply(pitch, Quat{-0.5, 0.5, -0.5, 0.5});  // x forward, z up -> optical
}

std::string RobotFrame(int r) { return "robot" + std::to_string(r); }

// "blue"; a colour this build does not know (a record of a newer release) by its number.
std::string ColourName(int colour) {
  return colour >= 1 && colour <= kNumColours ? Info(colour).name
                                              : "colour" + std::to_string(colour);
}

class Exporter {
 public:
  explicit Exporter(const std::string& path) : writer_(path, {"", "bioforage", 4 << 20}) {}

  void OnEntry(const record::RecordEntry& e) {
    if (e.has_header()) return OnHeader(e.header().config());
    if (!camera_) return;  // ReadRecord passes the header first
    if (e.has_poses()) return OnPoses(e.poses());
    if (e.has_telemetry()) return OnTelemetry(e.telemetry());
    if (e.has_retrieval()) {
      const record::Retrieval& r = e.retrieval();
      return Log(r.sim_time(), foxglove::kLogInfo, "supervisor",
                 "retrieval: robot " + std::to_string(r.robot_id()) + " took target " +
                     std::to_string(r.target()) + " (" + ColourName(r.colour()) + "), position " +
                     std::to_string(r.sequence_pos()) + " of cycle " +
                     std::to_string(r.cycle() + 1));
    }
    if (e.has_cycle()) return OnCycle(e.cycle());
    if (e.has_liveness()) {
      const record::Liveness& l = e.liveness();
      return Log(TickTime(l.tick()), l.alive() ? foxglove::kLogInfo : foxglove::kLogWarning,
                 "world",
                 "robot " + std::to_string(l.robot_id()) + (l.alive() ? " is back" : " is lost"));
    }
    if (e.has_fault()) {
      const record::Fault& f = e.fault();
      std::string text = "fault: " + f.action() + " " + f.process();
      if (!f.spec().empty()) text += " (" + f.spec() + ")";
      if (!f.detail().empty()) text += ": " + f.detail();
      return Log(TickTime(f.tick()), foxglove::kLogWarning, "launcher", text);
    }
    if (e.has_end()) {
      const record::End& end = e.end();
      Log(end.sim_time(), foxglove::kLogInfo, "supervisor",
          "end: " + end.reason() + " after " + std::to_string(end.cycles_completed()) +
              " Rw cycles, " + std::to_string(end.ticks()) + " ticks");
    }
  }

  McapExport Close() {
    writer_.Close();
    McapExport out;
    for (size_t c = 0; c < topics_.size(); ++c) out.messages[topics_[c]] = counts_[c];
    out.total = static_cast<int64_t>(writer_.messages());
    out.chunks = writer_.chunks();
    out.bytes = writer_.bytes();
    return out;
  }

 private:
  uint16_t Channel(const std::string& topic, uint16_t schema) {
    topics_.push_back(topic);
    counts_.push_back(0);
    return writer_.AddChannel(schema, topic, "json");
  }
  uint16_t Schema(const Json& schema) {
    return writer_.AddSchema(schema.at("title").get<std::string>(), "jsonschema", schema.dump());
  }
  void Emit(uint16_t channel, double t_s, const Json& message) {
    writer_.Write(channel, Nanoseconds(t_s), message.dump());
    ++counts_[channel];
    last_time_ = std::max(last_time_, t_s);
  }
  void Log(double t_s, int level, const std::string& name, const std::string& text) {
    Emit(events_, t_s,
         {{"timestamp", Time(t_s)},
          {"level", level},
          {"message", text},
          {"name", name},
          {"file", ""},
          {"line", 0}});
  }
  // A tick as sim time; the latest time written for an entry that knows no tick.
  double TickTime(int64_t tick) const {
    return tick > 0 ? static_cast<double>(tick) * cfg_.physics().control_period_s() : last_time_;
  }

  void OnHeader(const config::Experiment& cfg) {
    if (camera_) return;  // a restarted supervisor's header: the same run
    cfg_ = cfg;
    camera_.emplace(cfg_);
    rgb_.resize(static_cast<size_t>(camera_->width()) * camera_->height() * 3);
    for (const config::Target& t : cfg_.target()) {
      const std::string name = ColourName(t.colour());
      if (std::find(colours_.begin(), colours_.end(), name) == colours_.end())
        colours_.push_back(name);
    }
    scene_ = Channel("/scene", Schema(foxglove::SceneUpdateSchema()));
    tf_ = Channel("/tf", Schema(foxglove::FrameTransformsSchema()));
    const uint16_t image = Schema(foxglove::RawImageSchema());
    const uint16_t thresholds = Schema(foxglove::ThresholdsSchema(colours_));
    for (int r = 0; r < cfg_.robots(); ++r) {
      cameras_.push_back(Channel("/" + RobotFrame(r) + "/camera", image));
      thresholds_.push_back(Channel("/" + RobotFrame(r) + "/thresholds", thresholds));
    }
    rw_ = Channel("/rw", Schema(foxglove::RwSchema()));
    events_ = Channel("/events", Schema(foxglove::LogSchema()));
  }

  void OnPoses(const record::Poses& p);
  void WriteScene(double t_s, int active, const std::vector<bool>& alive);
  Json ArenaEntity(double t_s) const;

  void OnCycle(const record::Cycle& c) {
    cycle_time_[c.cycle()] = c.sim_time();
    Emit(rw_, c.sim_time(),
         {{"timestamp", Time(c.sim_time())},
          {"cycle", c.cycle()},
          {"rw_time_s", c.rw_time_s()},
          {"space", c.space()},
          {"distance_m", Json(std::vector<double>(c.distance_m().begin(), c.distance_m().end()))}});
    char text[96];
    std::snprintf(text, sizeof text, "Rw %d: %.2f s since the one before, space %.3f", c.cycle(),
                  c.rw_time_s(), c.space());
    Log(c.sim_time(), foxglove::kLogInfo, "supervisor", text);
  }

  // At the time of the Rw it follows.
  void OnTelemetry(const record::Telemetry& t) {
    if (t.robot_id() < 0 || t.robot_id() >= cfg_.robots()) return;
    const auto at = cycle_time_.find(t.cycle());
    const double time = at != cycle_time_.end() ? at->second : last_time_;
    Json m = {{"timestamp", Time(time)}, {"robot", t.robot_id()}, {"cycle", t.cycle()}};
    for (int i = 0; i < std::min(t.colour_size(), t.threshold_size()); ++i) {
      m[ColourName(t.colour(i))] = t.threshold(i);
    }
    Emit(thresholds_[t.robot_id()], time, m);
  }

  McapWriter writer_;
  config::Experiment cfg_;
  std::optional<world::Camera> camera_;
  std::vector<uint8_t> rgb_;
  std::vector<std::string> colours_;  // of the targets, in config order
  std::vector<std::string> topics_;   // per channel id
  std::vector<int64_t> counts_;       // likewise
  uint16_t scene_ = 0, tf_ = 0, rw_ = 0, events_ = 0;
  std::vector<uint16_t> cameras_, thresholds_;  // per robot
  std::map<int, double> cycle_time_;            // Rw cycle: its sim time
  double last_time_ = 0;
  bool scene_written_ = false;
  int scene_active_ = -1;
  std::vector<bool> scene_alive_;
};

void Exporter::OnPoses(const record::Poses& p) {
  const double t = p.sim_time();
  const int n = cfg_.robots();
  std::vector<Pose2> poses(n);
  std::vector<bool> alive(n, false);
  Json transforms = Json::array();
  const Quat camera = CameraRotation(cfg_.sensors().camera_tilt_deg() * std::numbers::pi / 180.0);
  for (const record::RobotPose& r : p.robot()) {
    if (r.robot_id() < 0 || r.robot_id() >= n) continue;
    poses[r.robot_id()] = {r.x(), r.y(), r.theta()};
    alive[r.robot_id()] = r.alive();
    const std::string frame = RobotFrame(r.robot_id());
    transforms.push_back({{"timestamp", Time(t)},
                          {"parent_frame_id", kArenaFrame},
                          {"child_frame_id", frame},
                          {"translation", Vec(r.x(), r.y(), 0)},
                          {"rotation", ToJson(Yaw(r.theta()))}});
    transforms.push_back(
        {{"timestamp", Time(t)},
         {"parent_frame_id", frame},
         {"child_frame_id", frame + "/camera"},
         {"translation", Vec(cfg_.robot().length_m() / 2, 0, cfg_.sensors().camera_height_m())},
         {"rotation", ToJson(camera)}});
  }
  if (!scene_written_ || p.active_target() != scene_active_ || alive != scene_alive_) {
    WriteScene(t, p.active_target(), alive);
  }
  Emit(tf_, t, {{"transforms", std::move(transforms)}});
  // What each robot's camera saw: as the world renders it (world/world_sim.cc), without the
  // robots taken out of the arena.
  const bool removed = cfg_.dead_robot() == config::Experiment::DEAD_ROBOT_REMOVED;
  const int w = camera_->width(), h = camera_->height();
  for (int r = 0; r < n; ++r) {
    std::vector<Pose2> seen;
    int self = -1;
    for (int i = 0; i < n; ++i) {
      if (removed && !alive[i] && i != r) continue;
      if (i == r) self = static_cast<int>(seen.size());
      seen.push_back(poses[i]);
    }
    camera_->Render(seen, self, p.active_target(), rgb_.data());
    Emit(cameras_[r], t,
         {{"timestamp", Time(t)},
          {"frame_id", RobotFrame(r) + "/camera"},
          {"width", w},
          {"height", h},
          {"encoding", "rgb8"},
          {"step", w * 3},
          {"data", report::Base64(std::string(rgb_.begin(), rgb_.end()))}});
  }
}

Json Exporter::ArenaEntity(double t_s) const {
  const config::Arena& a = cfg_.arena();
  Json e = Entity("arena", kArenaFrame, t_s, false);
  const bool circle = a.shape() == config::Arena::CIRCLE;
  const double wx = circle ? a.diameter_m() : a.width_m(),
               wy = circle ? a.diameter_m() : a.height_m();
  e["cubes"].push_back(Cube(Pose(0, 0, -0.005), Vec(wx, wy, 0.01), Colour(0.88, 0.88, 0.86, 1)));
  const double th = a.wall_thickness_m(), hh = a.wall_height_m();
  for (const WallFace& f : ArenaWallFaces(a)) {
    const double dx = f.x1 - f.x0, dy = f.y1 - f.y0, len = std::hypot(dx, dy);
    if (len <= 0) continue;
    // The faces run counter-clockwise: outside is on their right.
    const double nx = dy / len, ny = -dx / len;
    e["cubes"].push_back(Cube(Pose((f.x0 + f.x1) / 2 + nx * th / 2, (f.y0 + f.y1) / 2 + ny * th / 2,
                                   hh / 2, Yaw(std::atan2(dy, dx))),
                              Vec(len + th, th, hh), Colour(0.45, 0.45, 0.5, 1)));
  }
  return e;
}

void Exporter::WriteScene(double t_s, int active, const std::vector<bool>& alive) {
  scene_written_ = true;
  scene_active_ = active;
  scene_alive_ = alive;
  Json entities = Json::array({ArenaEntity(t_s)});
  for (int i = 0; i < cfg_.target_size(); ++i) {
    const config::Target& t = cfg_.target(i);
    const bool on = i == active;
    const ColourInfo& c = Info(t.colour());
    Json e = Entity("target-" + std::to_string(i), kArenaFrame, t_s, false);
    const double h = on ? 0.03 : 0.005;
    e["cylinders"].push_back({{"pose", Pose(t.position().x(), t.position().y(), h / 2)},
                              {"size", Vec(2 * t.radius_m(), 2 * t.radius_m(), h)},
                              {"bottom_scale", 1.0},
                              {"top_scale", 1.0},
                              {"color", Colour(c.rgb, on ? 1.0 : 0.3)}});
    e["metadata"] = {{{"key", "colour"}, {"value", c.name}},
                     {{"key", "active"}, {"value", on ? "true" : "false"}}};
    if (on) {
      // Above the walls: Foxglove draws a label as a card facing the camera, with the depth test,
      // so a label below the wall top whose half-width reaches past a wall loses that end inside
      // it (the red target 0.3 m from the left wall showed "ctive: red").
      const double z = cfg_.arena().wall_height_m() + 0.1;
      Json label = Label(std::string("active: ") + c.name, z, 0.12);
      label["pose"] = Pose(t.position().x(), t.position().y(), z);
      e["texts"].push_back(std::move(label));
    }
    entities.push_back(std::move(e));
  }
  const config::Robot& body = cfg_.robot();
  for (int r = 0; r < cfg_.robots(); ++r) {
    Json e = Entity("robot-" + std::to_string(r), RobotFrame(r), t_s, true);
    e["cubes"].push_back(Cube(Pose(0, 0, body.height_m() / 2),
                              Vec(body.length_m(), body.width_m(), body.height_m()),
                              alive[r] ? Colour(0.15, 0.3, 0.75, 1) : Colour(0.5, 0.5, 0.5, 0.4)));
    e["texts"].push_back(
        Label(std::to_string(r) + (alive[r] ? "" : " (lost)"), body.height_m() + 0.12, 0.1));
    entities.push_back(std::move(e));
  }
  Emit(scene_, t_s, {{"deletions", Json::array()}, {"entities", std::move(entities)}});
}

}  // namespace

McapExport ExportMcap(const std::string& record_path, const std::string& mcap_path) {
  McapExport out;
  try {
    Exporter exporter(mcap_path);
    RecordReadStats read;
    const bool complete = ReadRecord(
        record_path, [&](const record::RecordEntry& e) { exporter.OnEntry(e); }, &read);
    if (read.entries == 0)
      throw std::runtime_error(record_path + " is not a record: it holds no whole entry");
    out = exporter.Close();
    out.read = read;
    out.complete = complete;
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(mcap_path, ec);
    throw;
  }
  return out;
}

std::string DescribeExport(const std::string& mcap_path, const McapExport& e) {
  std::string text = "wrote " + mcap_path + ": " + std::to_string(e.total) + " messages in " +
                     std::to_string(e.chunks) + " chunks (" + std::to_string(e.bytes) + " bytes):";
  const char* sep = " ";
  for (const auto& [topic, count] : e.messages) {
    text += sep + topic + " " + std::to_string(count);
    sep = ", ";
  }
  return text;
}

}  // namespace bioforage::cli
