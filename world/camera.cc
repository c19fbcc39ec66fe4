#include "world/camera.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/colours.h"
#include "world/raster.h"

namespace bioforage::world {
namespace {

constexpr double kNearM = 0.02;    // near clipping plane, m in front of the camera
constexpr double kGuardPx = 2.0;   // polygons are clipped this far outside the image
constexpr int kShift = 4;          // fixed-point fraction bits of the projected vertices
constexpr int kDiscVertices = 32;  // a target disc is drawn as this regular polygon
constexpr int kMaxPoly = 48;       // vertices of a polygon after clipping (4 + 5 or 32 + 5)

struct Vec3 {
  double x, y, z;
};

inline double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

// A polygon in camera coordinates (x right, y down, z forward), fixed capacity, no allocation.
struct Poly {
  std::array<Vec3, kMaxPoly> v;
  int n = 0;
};

// Keeps the part of `in` where a*x + b*y + c*z + d >= 0 (Sutherland-Hodgman, one plane).
void ClipPlane(const Poly& in, double a, double b, double c, double d, Poly* out) {
  out->n = 0;
  if (in.n == 0) return;
  auto side = [&](const Vec3& p) { return a * p.x + b * p.y + c * p.z + d; };
  Vec3 prev = in.v[in.n - 1];
  double sp = side(prev);
  for (int i = 0; i < in.n; ++i) {
    const Vec3& cur = in.v[i];
    const double sc = side(cur);
    if ((sc >= 0) != (sp >= 0)) {
      const double t = sp / (sp - sc);
      if (out->n < kMaxPoly) {
        out->v[out->n++] = {prev.x + t * (cur.x - prev.x), prev.y + t * (cur.y - prev.y),
                            prev.z + t * (cur.z - prev.z)};
      }
    }
    if (sc >= 0 && out->n < kMaxPoly) out->v[out->n++] = cur;
    prev = cur;
    sp = sc;
  }
}

}  // namespace

struct Camera::Frame {
  Vec3 c;   // camera position, world
  Vec3 r;   // image right
  Vec3 dn;  // image down
  Vec3 f;   // optical axis
  Vec3 ToCam(const Vec3& p) const {
    const Vec3 d = Sub(p, c);
    return {Dot(d, r), Dot(d, dn), Dot(d, f)};
  }
};

Camera::Camera(const config::Experiment& config) {
  const config::Sensors& s = config.sensors();
  width_ = s.camera_width_px();
  height_ = s.camera_height_px();
  const double hfov = s.camera_fov_deg() * std::numbers::pi / 180.0;
  fx_ = (width_ / 2.0) / std::tan(hfov / 2.0);
  cx_ = width_ / 2.0;
  cy_ = height_ / 2.0;
  tilt_rad_ = s.camera_tilt_deg() * std::numbers::pi / 180.0;
  cam_height_ = s.camera_height_m();
  cam_forward_ = config.robot().length_m() / 2.0;
  robot_length_ = config.robot().length_m();
  robot_width_ = config.robot().width_m();
  robot_height_ = config.robot().height_m();
  robot_half_diagonal_ = 0.5 * std::hypot(robot_length_, robot_width_);
  // With a margin of a part in a million over the exact radius, for rounding.
  bounding_radius_ =
      0.5 * std::hypot(std::hypot(robot_length_, robot_width_), robot_height_) * (1.0 + 1e-6);
  walls_ = ArenaWallFaces(config.arena());
  wall_height_ = config.arena().wall_height_m();
  for (const config::Target& t : config.target()) {
    std::array<uint8_t, 3> rgb{255, 255, 255};
    if (t.colour() != config::COLOUR_UNSPECIFIED) rgb = Info(t.colour()).rgb;
    targets_.push_back({t.position().x(), t.position().y(), t.radius_m(), rgb});
  }
}

Camera::Frame Camera::MakeFrame(const Pose2& robot) const {
  const double ch = std::cos(robot.theta), sh = std::sin(robot.theta);
  const double ct = std::cos(tilt_rad_), st = std::sin(tilt_rad_);
  Frame fr;
  fr.c = {robot.x + ch * cam_forward_, robot.y + sh * cam_forward_, cam_height_};
  fr.f = {ch * ct, sh * ct, -st};
  fr.dn = {-ch * st, -sh * st, -ct};
  fr.r = {sh, -ch, 0.0};
  return fr;
}

bool Camera::MayBeInView(const Frame& fr, const Pose2& robot) const {
  // The robot's bounding sphere (centred half-way up its box) against the planes the painter
  // clips to: a sphere wholly outside one of them leaves no polygon of at least three
  // vertices, so culling it changes no pixel. Each plane a*x + b*y + c*z + d >= 0 in camera
  // coordinates, its distance divided by |(a, b, c)|.
  const Vec3 p = fr.ToCam({robot.x, robot.y, robot_height_ / 2.0});
  const double r = bounding_radius_;
  if (p.z - kNearM < -r) return false;
  const double side = std::hypot(fx_, cx_ + kGuardPx);
  if (fx_ * p.x + (cx_ + kGuardPx) * p.z < -r * side) return false;
  const double side_r = std::hypot(fx_, width_ - cx_ + kGuardPx);
  if (-fx_ * p.x + (width_ - cx_ + kGuardPx) * p.z < -r * side_r) return false;
  const double top = std::hypot(fx_, cy_ + kGuardPx);
  if (fx_ * p.y + (cy_ + kGuardPx) * p.z < -r * top) return false;
  const double bottom = std::hypot(fx_, height_ - cy_ + kGuardPx);
  if (-fx_ * p.y + (height_ - cy_ + kGuardPx) * p.z < -r * bottom) return false;
  return true;
}

bool Camera::Project(const Pose2& robot, double x, double y, double z, double* u, double* v) const {
  const Frame fr = MakeFrame(robot);
  const Vec3 p = fr.ToCam({x, y, z});
  if (p.z < kNearM) return false;
  *u = cx_ + fx_ * p.x / p.z;
  *v = cy_ + fx_ * p.y / p.z;
  return true;
}

namespace {

// Clips a camera-space polygon to the view frustum (near plane and the four image edges plus a
// guard band), projects it and fills it, its boundary included (RgbRaster::FillConvex draws the
// edges first, as OpenCV's fillConvexPoly does), so that a polygon thinner than a pixel still
// covers the pixels it passes through.
class Painter {
 public:
  Painter(uint8_t* rgb, int width, int height, double fx, double cx, double cy)
      : raster_(rgb, width, height), fx_(fx), cx_(cx), cy_(cy) {}

  void Fill(const Poly& poly, const std::array<uint8_t, 3>& rgb) {
    Poly a, b;
    ClipPlane(poly, 0, 0, 1, -kNearM, &a);
    if (a.n < 3) return;
    ClipPlane(a, fx_, 0, cx_ + kGuardPx, 0, &b);  // left edge: u >= -guard
    if (b.n < 3) return;
    ClipPlane(b, -fx_, 0, raster_.width() - cx_ + kGuardPx, 0, &a);  // right edge
    if (a.n < 3) return;
    ClipPlane(a, 0, fx_, cy_ + kGuardPx, 0, &b);  // top edge
    if (b.n < 3) return;
    ClipPlane(b, 0, -fx_, raster_.height() - cy_ + kGuardPx, 0, &a);  // bottom edge
    if (a.n < 3) return;
    std::array<FixedPoint, kMaxPoly> pts;
    constexpr double kScale = 1 << kShift;
    for (int i = 0; i < a.n; ++i) {
      const double u = cx_ + fx_ * a.v[i].x / a.v[i].z;
      const double v = cy_ + fx_ * a.v[i].y / a.v[i].z;
      // The raster (as OpenCV) puts pixel centres at integer coordinates; ours are at i + 0.5.
      pts[i] = {static_cast<int>(std::lround((u - 0.5) * kScale)),
                static_cast<int>(std::lround((v - 0.5) * kScale))};
    }
    // Pixel for pixel cv::fillConvexPoly (LINE_8, kShift), without its allocations. (The disc
    // was also outlined with cv::polylines once: the same edges the fill draws, in the same
    // colour, so that second pass changed no pixel.)
    raster_.FillConvex(pts.data(), a.n, kShift, rgb);
  }

 private:
  RgbRaster raster_;
  double fx_, cx_, cy_;
};

}  // namespace

void Camera::Render(const std::vector<Pose2>& poses, int self, int active_target,
                    uint8_t* rgb) const {
  const Pose2 me = (self >= 0 && self < static_cast<int>(poses.size())) ? poses[self] : Pose2{};
  const Frame fr = MakeFrame(me);

  // Sky above the horizon, floor below: rows whose centre looks above the horizontal.
  const double horizon = cy_ - fx_ * std::tan(tilt_rad_);
  const int sky_rows = std::clamp(static_cast<int>(std::ceil(horizon - 0.5)), 0, height_);
  const auto paint_rows = [&](int r0, int r1, const std::array<uint8_t, 3>& c) {
    for (uint8_t *p = rgb + 3 * r0 * width_, *end = rgb + 3 * r1 * width_; p < end; p += 3) {
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
  };
  paint_rows(0, sky_rows, kSkyRgb);
  paint_rows(sky_rows, height_, kFloorRgb);

  Painter painter(rgb, width_, height_, fx_, cx_, cy_);
  Poly poly;

  // Walls: the inner faces of a convex arena seen from inside never hide one another, and they
  // are behind everything else.
  for (const WallFace& w : walls_) {
    poly.n = 4;
    poly.v[0] = fr.ToCam({w.x0, w.y0, 0.0});
    poly.v[1] = fr.ToCam({w.x1, w.y1, 0.0});
    poly.v[2] = fr.ToCam({w.x1, w.y1, wall_height_});
    poly.v[3] = fr.ToCam({w.x0, w.y0, wall_height_});
    painter.Fill(poly, kWallRgb);
  }

  // Other robots far to near, with the active target's disc (on the floor) drawn after the
  // robots that lie wholly beyond it and before the others.
  struct Item {
    double dist;
    int robot;
  };
  std::array<Item, 256> small_items;
  std::vector<Item> big_items;
  Item* items = small_items.data();
  const int n = static_cast<int>(poses.size());
  if (n > static_cast<int>(small_items.size())) {
    big_items.resize(n);
    items = big_items.data();
  }
  int count = 0;
  for (int j = 0; j < n; ++j) {
    if (j == self || !MayBeInView(fr, poses[j])) continue;
    items[count++] = {std::hypot(poses[j].x - fr.c.x, poses[j].y - fr.c.y), j};
  }
  std::sort(items, items + count, [](const Item& a, const Item& b) {
    return a.dist != b.dist ? a.dist > b.dist : a.robot < b.robot;
  });

  const Disc* disc = (active_target >= 0 && active_target < static_cast<int>(targets_.size()))
                         ? &targets_[active_target]
                         : nullptr;
  const double disc_far =
      disc != nullptr ? std::hypot(disc->x - fr.c.x, disc->y - fr.c.y) + disc->r : 0.0;
  bool disc_drawn = disc == nullptr;
  auto draw_disc = [&]() {
    poly.n = kDiscVertices;
    for (int k = 0; k < kDiscVertices; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kDiscVertices;
      poly.v[k] = fr.ToCam({disc->x + disc->r * std::cos(a), disc->y + disc->r * std::sin(a), 0.0});
    }
    painter.Fill(poly, disc->rgb);
    disc_drawn = true;
  };

  const double hl = robot_length_ / 2.0, hw = robot_width_ / 2.0;
  for (int i = 0; i < count; ++i) {
    if (!disc_drawn && items[i].dist - robot_half_diagonal_ <= disc_far) draw_disc();
    const Pose2& p = poses[items[i].robot];
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    // Footprint corners counter-clockwise: front-right, front-left, back-left, back-right.
    const double lx[4] = {hl, hl, -hl, -hl};
    const double ly[4] = {-hw, hw, hw, -hw};
    Vec3 lo[4], hi[4];
    for (int k = 0; k < 4; ++k) {
      const double wx = p.x + c * lx[k] - s * ly[k];
      const double wy = p.y + s * lx[k] + c * ly[k];
      lo[k] = fr.ToCam({wx, wy, 0.0});
      hi[k] = fr.ToCam({wx, wy, robot_height_});
    }
    // Side faces k -> k+1 (front, left, back, right); visible when the camera is outside the
    // face's plane. The faces of a box that face the camera never overlap one another.
    for (int k = 0; k < 4; ++k) {
      const int k1 = (k + 1) % 4;
      const double mx = p.x + c * 0.5 * (lx[k] + lx[k1]) - s * 0.5 * (ly[k] + ly[k1]);
      const double my = p.y + s * 0.5 * (lx[k] + lx[k1]) + c * 0.5 * (ly[k] + ly[k1]);
      const double nx = mx - p.x, ny = my - p.y;  // outward (the box is centred on p)
      if ((fr.c.x - mx) * nx + (fr.c.y - my) * ny <= 0) continue;
      poly.n = 4;
      poly.v[0] = lo[k];
      poly.v[1] = lo[k1];
      poly.v[2] = hi[k1];
      poly.v[3] = hi[k];
      painter.Fill(poly, kRobotRgb);
    }
    if (fr.c.z > robot_height_) {
      poly.n = 4;
      for (int k = 0; k < 4; ++k) poly.v[k] = hi[k];
      painter.Fill(poly, kRobotRgb);
    }
  }
  if (!disc_drawn) draw_disc();
}

bool SaveCameraPng(const SensorData& frame, const std::string& path, int scale,
                   std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (frame.width <= 0 || frame.height <= 0 ||
      frame.rgb.size() != static_cast<size_t>(frame.width) * frame.height * 3) {
    return fail("SaveCameraPng: empty or malformed frame for " + path);
  }
  try {
    const cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    if (scale > 1) {
      cv::resize(bgr, bgr, cv::Size(), scale, scale, cv::INTER_NEAREST);
    }
    if (!cv::imwrite(path, bgr)) return fail("SaveCameraPng: cannot write " + path);
  } catch (const cv::Exception& e) {
    return fail("SaveCameraPng: cannot write " + path + ": " + e.what());
  }
  return true;
}

std::vector<std::string> SaveCameraPngs(const std::vector<SensorData>& frames,
                                        const std::string& dir, int64_t tick) {
  std::vector<std::string> errors;
  if (dir.empty()) return errors;
  std::filesystem::create_directories(dir);
  for (size_t r = 0; r < frames.size(); ++r) {
    std::string error;
    if (!SaveCameraPng(frames[r],
                       dir + "/robot" + std::to_string(r) + "-tick" + std::to_string(tick) + ".png",
                       1, &error)) {
      errors.push_back(error);
    }
  }
  return errors;
}

}  // namespace bioforage::world
