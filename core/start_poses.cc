#include "core/start_poses.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace bioforage {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMaxPlacementTries = 10000;

double NormaliseAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// Uniform in [lo, hi) from the top 53 bits of a 64-bit draw (independent of the standard
// library's distributions, so the same seed places robots identically everywhere).
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

struct Footprint {
  std::array<double, 4> x, y;  // corners
};

Footprint Corners(const Pose2& p, double hl, double hw) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  const double lx[4] = {hl, hl, -hl, -hl};
  const double ly[4] = {-hw, hw, hw, -hw};
  Footprint f;
  for (int k = 0; k < 4; ++k) {
    f.x[k] = p.x + c * lx[k] - s * ly[k];
    f.y[k] = p.y + s * lx[k] + c * ly[k];
  }
  return f;
}

// Separating-axis test of two oriented rectangles grown by gap/2 each.
bool RectanglesOverlap(const Pose2& a, const Pose2& b, double hl, double hw, double gap) {
  const double g = gap / 2.0;
  const Footprint fa = Corners(a, hl + g, hw + g);
  const Footprint fb = Corners(b, hl + g, hw + g);
  const double axes[4][2] = {{std::cos(a.theta), std::sin(a.theta)},
                             {-std::sin(a.theta), std::cos(a.theta)},
                             {std::cos(b.theta), std::sin(b.theta)},
                             {-std::sin(b.theta), std::cos(b.theta)}};
  for (const auto& ax : axes) {
    double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
    for (int k = 0; k < 4; ++k) {
      const double pa = fa.x[k] * ax[0] + fa.y[k] * ax[1];
      const double pb = fb.x[k] * ax[0] + fb.y[k] * ax[1];
      amin = std::min(amin, pa), amax = std::max(amax, pa);
      bmin = std::min(bmin, pb), bmax = std::max(bmax, pb);
    }
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

bool FootprintInside(const config::Arena& arena, const Pose2& p, double hl, double hw,
                     double margin) {
  const Footprint f = Corners(p, hl, hw);
  for (int k = 0; k < 4; ++k) {
    if (arena.shape() == config::Arena::CIRCLE) {
      if (std::hypot(f.x[k], f.y[k]) > arena.diameter_m() / 2.0 - margin) return false;
    } else if (std::abs(f.x[k]) > arena.width_m() / 2.0 - margin ||
               std::abs(f.y[k]) > arena.height_m() / 2.0 - margin) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<Pose2> StartPoses(const config::Experiment& config) {
  const int n = config.robots();
  const config::Arena& arena = config.arena();
  const double hl = config.robot().length_m() / 2.0;
  const double hw = config.robot().width_m() / 2.0;
  const double half_diag = std::hypot(hl, hw);
  std::vector<Pose2> poses(n);
  std::vector<bool> placed(n, false);
  for (const config::RobotStart& s : config.start()) {
    if (s.id() < 0 || s.id() >= n) continue;
    poses[s.id()] = {s.position().x(), s.position().y(),
                     NormaliseAngle(s.heading_deg() * kPi / 180.0)};
    placed[s.id()] = true;
  }
  std::vector<int> order;  // explicitly placed robots first, so drawn ones avoid them
  for (int i = 0; i < n; ++i) {
    if (placed[i]) order.push_back(i);
  }
  const size_t fixed = order.size();

  std::mt19937_64 rng(config.seed());
  const bool circle = arena.shape() == config::Arena::CIRCLE;
  // Centres are drawn where a robot could fit in its narrowest orientation, then checked.
  const double ex = (circle ? arena.diameter_m() : arena.width_m()) / 2.0 - kStartWallMarginM - hw;
  const double ey = (circle ? arena.diameter_m() : arena.height_m()) / 2.0 - kStartWallMarginM - hw;
  if (ex <= 0 || ey <= 0) {
    throw std::runtime_error("cannot place robots: the arena is narrower than a robot");
  }
  for (int i = 0; i < n; ++i) {
    if (placed[i]) continue;
    bool ok = false;
    for (int attempt = 0; attempt < kMaxPlacementTries && !ok; ++attempt) {
      Pose2 p;
      p.x = Uniform(rng, -ex, ex);
      p.y = Uniform(rng, -ey, ey);
      p.theta = Uniform(rng, -kPi, kPi);
      if (circle && std::hypot(p.x, p.y) > ex) continue;
      if (!FootprintInside(arena, p, hl, hw, kStartWallMarginM)) continue;
      bool clear = true;
      for (const config::Target& t : config.target()) {
        if (std::hypot(p.x - t.position().x(), p.y - t.position().y()) <=
            t.radius_m() + half_diag) {
          clear = false;
          break;
        }
      }
      for (size_t k = 0; clear && k < order.size(); ++k) {
        if (RectanglesOverlap(p, poses[order[k]], hl, hw, kStartGapM)) clear = false;
      }
      if (!clear) continue;
      poses[i] = p;
      placed[i] = true;
      order.push_back(i);
      ok = true;
    }
    if (!ok) {
      throw std::runtime_error(
          "cannot place robot " + std::to_string(i) + " of " + std::to_string(n) + " in arena " +
          (arena.name().empty() ? std::string("(unnamed)") : arena.name()) + " after " +
          std::to_string(kMaxPlacementTries) + " random draws (seed " +
          std::to_string(config.seed()) + ", " + std::to_string(order.size() - fixed) +
          " placed from the seed): too many robots for the free floor?");
    }
  }
  return poses;
}

}  // namespace bioforage
