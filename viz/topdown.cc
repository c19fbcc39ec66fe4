#include "viz/topdown.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "core/colours.h"
#include "core/arena.h"

namespace bioforage::viz {
namespace {

constexpr int kShift = 3;  // fixed-point fraction bits for smooth, anti-aliased shapes
constexpr double kFix = 1 << kShift;
const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kWallColour(75, 75, 75);
const cv::Scalar kFloorColour(222, 222, 222);
const cv::Scalar kInk(20, 20, 20);
const cv::Scalar kDeadColour(160, 160, 160);

int CaptionBand(const TopDownStyle& style) { return style.caption ? 26 : 0; }

// Half sizes of the arena's outer wall faces, m.
void OuterHalfSize(const config::Arena& arena, double* hx, double* hy) {
  const double t = arena.wall_thickness_m();
  if (arena.shape() == config::Arena::CIRCLE) {
    *hx = *hy = (arena.diameter_m() / 2.0 + t) / std::cos(std::numbers::pi / kCircleWallSegments);
  } else {
    *hx = arena.width_m() / 2.0 + t;
    *hy = arena.height_m() / 2.0 + t;
  }
}

class Mapper {
 public:
  Mapper(const config::Experiment& config, const TopDownStyle& style, cv::Size size)
      : s_(style.px_per_m) {
    double hx = 0, hy = 0;
    OuterHalfSize(config.arena(), &hx, &hy);
    ox_ = size.width / 2.0;
    oy_ = CaptionBand(style) + style.margin_px + hy * s_;
  }
  cv::Point2d ToPx(double x, double y) const { return {ox_ + x * s_, oy_ - y * s_}; }
  // Fixed-point point for the shift-aware OpenCV calls.
  cv::Point Fix(double x, double y) const {
    const cv::Point2d p = ToPx(x, y);
    return {static_cast<int>(std::lround(p.x * kFix)), static_cast<int>(std::lround(p.y * kFix))};
  }
  int Len(double m) const { return static_cast<int>(std::lround(m * s_ * kFix)); }
  double scale() const { return s_; }

 private:
  double s_, ox_, oy_;
};

cv::Scalar Bgr(const std::array<uint8_t, 3>& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

cv::Scalar Blend(const cv::Scalar& a, const cv::Scalar& b, double wa) {
  return cv::Scalar(a[0] * wa + b[0] * (1 - wa), a[1] * wa + b[1] * (1 - wa),
                    a[2] * wa + b[2] * (1 - wa));
}

cv::Scalar TextOn(const cv::Scalar& bg) {
  const double luma = 0.114 * bg[0] + 0.587 * bg[1] + 0.299 * bg[2];
  return luma < 140 ? cv::Scalar(255, 255, 255) : kInk;
}

void CentredText(cv::Mat* img, const std::string& text, cv::Point2d at, double font_scale,
                 const cv::Scalar& colour, int thickness) {
  int baseline = 0;
  const cv::Size sz =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
  cv::putText(*img, text,
              cv::Point(static_cast<int>(std::lround(at.x - sz.width / 2.0)),
                        static_cast<int>(std::lround(at.y + sz.height / 2.0))),
              cv::FONT_HERSHEY_SIMPLEX, font_scale, colour, thickness, cv::LINE_AA);
}

void FillPolygon(cv::Mat* img, const std::vector<cv::Point>& pts, const cv::Scalar& colour) {
  cv::fillConvexPoly(*img, pts.data(), static_cast<int>(pts.size()), colour, cv::LINE_AA, kShift);
}

}  // namespace

cv::Scalar RobotColour(int id) {
  // BGR; chosen to stay apart from the target colours and from the grey floor.
  static const std::array<cv::Scalar, 10> kPalette = {{
      {160, 160, 0},    // teal
      {170, 90, 230},   // pink
      {30, 90, 150},    // brown
      {120, 40, 40},    // navy
      {0, 128, 128},    // olive
      {90, 160, 60},    // sea green
      {200, 120, 255},  // rose
      {100, 100, 100},  // grey
      {255, 200, 120},  // sky
      {40, 40, 40},     // black
  }};
  return kPalette[static_cast<size_t>(std::abs(id)) % kPalette.size()];
}

cv::Size TopDownSize(const config::Experiment& config, const TopDownStyle& style) {
  double hx = 0, hy = 0;
  OuterHalfSize(config.arena(), &hx, &hy);
  int w = static_cast<int>(std::ceil(2 * hx * style.px_per_m)) + 2 * style.margin_px;
  int h = static_cast<int>(std::ceil(2 * hy * style.px_per_m)) + 2 * style.margin_px +
          CaptionBand(style);
  w = std::max(w, 16);
  h = std::max(h, 16);
  return {w + (w & 1), h + (h & 1)};
}

cv::Mat DrawTopDown(const config::Experiment& config, const TopDownState& state,
                    const TopDownStyle& style) {
  const cv::Size size = TopDownSize(config, style);
  cv::Mat img(size, CV_8UC3, kBackground);
  const Mapper map(config, style, size);
  const double s = map.scale();
  const double font = std::clamp(s * 0.0022, 0.3, 1.2);

  // Walls and floor.
  const config::Arena& arena = config.arena();
  const double t = arena.wall_thickness_m();
  const std::vector<WallFace> faces = ArenaWallFaces(arena);
  std::vector<cv::Point> inner, outer;
  if (arena.shape() == config::Arena::CIRCLE) {
    const double grow = (arena.diameter_m() / 2.0 + t) / (arena.diameter_m() / 2.0);
    for (const WallFace& f : faces) {
      inner.push_back(map.Fix(f.x0, f.y0));
      outer.push_back(map.Fix(f.x0 * grow, f.y0 * grow));
    }
  } else {
    const double w = arena.width_m() / 2.0, h = arena.height_m() / 2.0;
    inner = {map.Fix(-w, -h), map.Fix(w, -h), map.Fix(w, h), map.Fix(-w, h)};
    outer = {map.Fix(-w - t, -h - t), map.Fix(w + t, -h - t), map.Fix(w + t, h + t),
             map.Fix(-w - t, h + t)};
  }
  FillPolygon(&img, outer, kWallColour);
  FillPolygon(&img, inner, kFloorColour);

  // Targets: inactive ones pale, the active one in full colour with a ring.
  for (int i = 0; i < config.target_size(); ++i) {
    const config::Target& tg = config.target(i);
    if (tg.colour() == config::COLOUR_UNSPECIFIED) continue;
    const ColourInfo& info = Info(tg.colour());
    const bool active = i == state.active_target;
    const cv::Scalar colour = active ? Bgr(info.rgb) : Blend(Bgr(info.rgb), kFloorColour, 0.55);
    const cv::Point c = map.Fix(tg.position().x(), tg.position().y());
    cv::circle(img, c, map.Len(tg.radius_m()), colour, cv::FILLED, cv::LINE_AA, kShift);
    if (active) {
      cv::circle(img, c, map.Len(tg.radius_m() + 0.035), kInk,
                 std::max(2, static_cast<int>(std::lround(s * 0.012))), cv::LINE_AA, kShift);
    }
    CentredText(&img, std::string(1, info.letter), map.ToPx(tg.position().x(), tg.position().y()),
                font, TextOn(colour), 1);
    if (i < static_cast<int>(state.retrieved_by.size()) && state.retrieved_by[i] >= 0) {
      const int r = state.retrieved_by[i];
      CentredText(&img, "r" + std::to_string(r),
                  map.ToPx(tg.position().x() + tg.radius_m() + 0.08,
                           tg.position().y() + tg.radius_m() * 0.7),
                  font * 0.9, RobotColour(r), 2);
    }
  }

  // Trails.
  const int thickness = std::max(1, style.trail_thickness);
  std::vector<cv::Point> line;
  for (size_t r = 0; r < state.trails.size(); ++r) {
    const auto& trail = state.trails[r];
    if (trail.size() < 2) continue;
    line.clear();
    for (const cv::Point2d& p : trail) line.push_back(map.Fix(p.x, p.y));
    cv::polylines(img, line, false, RobotColour(static_cast<int>(r)), thickness, cv::LINE_AA,
                  kShift);
  }

  // Robots.
  const double hl = config.robot().length_m() / 2.0, hw = config.robot().width_m() / 2.0;
  for (size_t r = 0; r < state.poses.size(); ++r) {
    const Pose2& p = state.poses[r];
    const bool alive = r >= state.alive.size() || state.alive[r];
    const cv::Scalar colour = alive ? RobotColour(static_cast<int>(r)) : kDeadColour;
    const double c = std::cos(p.theta), sn = std::sin(p.theta);
    auto at = [&](double lx, double ly) {
      return map.Fix(p.x + c * lx - sn * ly, p.y + sn * lx + c * ly);
    };
    const std::vector<cv::Point> body = {at(hl, -hw), at(hl, hw), at(-hl, hw), at(-hl, -hw)};
    FillPolygon(&img, body, colour);
    cv::polylines(img, body, true, kInk, 1, cv::LINE_AA, kShift);
    // The nose: a wedge on the front half shows the heading.
    const std::vector<cv::Point> nose = {at(hl, 0.0), at(hl * 0.45, hw * 0.6),
                                         at(hl * 0.45, -hw * 0.6)};
    FillPolygon(&img, nose, TextOn(colour));
    CentredText(&img, std::to_string(r), map.ToPx(p.x - c * hl * 0.35, p.y - sn * hl * 0.35), font,
                TextOn(colour), 1);
    if (!alive) {
      cv::line(img, at(hl, hw), at(-hl, -hw), kInk, 2, cv::LINE_AA, kShift);
      cv::line(img, at(hl, -hw), at(-hl, hw), kInk, 2, cv::LINE_AA, kShift);
    }
  }

  // Caption and a 1 m scale bar.
  if (style.caption) {
    const int band = CaptionBand(style);
    // The caption shrinks to fit the width (down to a legible minimum, then it is cut).
    double caption_scale = 0.5;
    int baseline = 0;
    const int room = size.width - 2 * style.margin_px;
    const int text_w =
        cv::getTextSize(state.caption, cv::FONT_HERSHEY_SIMPLEX, caption_scale, 1, &baseline).width;
    if (text_w > room && text_w > 0) caption_scale = std::max(0.3, caption_scale * room / text_w);
    cv::putText(img, state.caption, cv::Point(style.margin_px, band - 8), cv::FONT_HERSHEY_SIMPLEX,
                caption_scale, kInk, 1, cv::LINE_AA);
    const int bar = static_cast<int>(std::lround(s));
    const int caption_end = style.margin_px + static_cast<int>(text_w * caption_scale / 0.5);
    if (caption_end + 20 < size.width - style.margin_px - bar - 40) {
      const int x1 = size.width - style.margin_px, x0 = x1 - bar, y = band - 10;
      cv::line(img, {x0, y}, {x1, y}, kInk, 2);
      cv::line(img, {x0, y - 4}, {x0, y + 4}, kInk, 1);
      cv::line(img, {x1, y - 4}, {x1, y + 4}, kInk, 1);
      cv::putText(img, "1 m", cv::Point(x0 - 34, y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1,
                  cv::LINE_AA);
    }
  }
  return img;
}

}  // namespace bioforage::viz
