// RgbRaster against OpenCV: thousands of random polygons (convex ones, slivers, collinear and
// single-pixel ones, vertices outside the image by the camera's guard band and far beyond, any
// sub-pixel position) filled and outlined in random colours over a random background, each
// compared byte for byte with cv::fillConvexPoly / cv::polylines on a copy of the same image.
#include "world/raster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace bioforage::world {
namespace {

class RasterTest : public testing::Test {
 protected:
  // A w x h image of random bytes, the same in `ours` and in `theirs`.
  void NewImage(int w, int h) {
    w_ = w;
    h_ = h;
    ours_.resize(static_cast<size_t>(w) * h * 3);
    for (uint8_t& b : ours_) b = static_cast<uint8_t>(rng_());
    theirs_ = ours_;
  }
  std::array<uint8_t, 3> Colour() {
    return {static_cast<uint8_t>(rng_()), static_cast<uint8_t>(rng_()),
            static_cast<uint8_t>(rng_())};
  }
  int Uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double Real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

  // Draws pts with both rasterisers (fill, outline, or the camera's fill then outline) and
  // reports the first pixel that differs.
  ::testing::AssertionResult Compare(const std::vector<FixedPoint>& pts, int mode) {
    const std::array<uint8_t, 3> c = Colour();
    const int n = static_cast<int>(pts.size());
    RgbRaster raster(ours_.data(), w_, h_);
    cv::Mat img(h_, w_, CV_8UC3, theirs_.data());
    std::vector<cv::Point> cv_pts;
    for (const FixedPoint& p : pts) cv_pts.emplace_back(p.x, p.y);
    const cv::Scalar colour(c[0], c[1], c[2]);
    if (mode != 1) {
      raster.FillConvex(pts.data(), n, shift_, c);
      cv::fillConvexPoly(img, cv_pts.data(), n, colour, cv::LINE_8, shift_);
    }
    if (mode != 0) {
      raster.Outline(pts.data(), n, shift_, c);
      const cv::Point* p = cv_pts.data();
      cv::polylines(img, &p, &n, 1, true, colour, 1, cv::LINE_8, shift_);
    }
    for (size_t i = 0; i < ours_.size(); ++i) {
      if (ours_[i] != theirs_[i]) {
        auto failure = ::testing::AssertionFailure();
        failure << "image " << w_ << " x " << h_ << ", mode " << mode << ", pixel (" << (i / 3) % w_
                << ", " << (i / 3) / w_ << ") channel " << i % 3 << ": ours " << int{ours_[i]}
                << ", OpenCV " << int{theirs_[i]} << "; points";
        for (const FixedPoint& p : pts) failure << " (" << p.x << ", " << p.y << ")";
        return failure;
      }
    }
    return ::testing::AssertionSuccess();
  }

  int One() const { return 1 << shift_; }
  // A fixed-point coordinate in [lo, hi] pixels.
  int Coord(double lo, double hi) { return static_cast<int>(std::lround(Real(lo, hi) * One())); }

  // A convex polygon of n vertices: points of an ellipse at increasing angles, either way round.
  std::vector<FixedPoint> Convex(int n, double cx, double cy, double rx, double ry) {
    std::vector<double> angles(n);
    for (double& a : angles) a = Real(0.0, 2.0 * std::numbers::pi);
    std::sort(angles.begin(), angles.end());
    if (Uniform(0, 1) == 1) std::reverse(angles.begin(), angles.end());
    const double tilt = Real(0.0, std::numbers::pi);
    std::vector<FixedPoint> pts;
    for (double a : angles) {
      const double x = rx * std::cos(a), y = ry * std::sin(a);
      const double u = cx + x * std::cos(tilt) - y * std::sin(tilt);
      const double v = cy + x * std::sin(tilt) + y * std::cos(tilt);
      pts.push_back(
          {static_cast<int>(std::lround(u * One())), static_cast<int>(std::lround(v * One()))});
    }
    return pts;
  }

  // Runs `cases` random polygons from `make` over random image sizes, each in the three modes.
  template <typename Make>
  void Run(int cases, Make make) {
    for (int k = 0; k < cases; ++k) {
      NewImage(Uniform(1, 80), Uniform(1, 60));
      const std::vector<FixedPoint> pts = make();
      const int mode = k % 3;
      ASSERT_TRUE(Compare(pts, mode)) << "case " << k;
    }
  }

  std::mt19937 rng_{20261218};
  int shift_ = 4;  // fraction bits of the points: the camera's (world/camera.cc)
  int w_ = 0, h_ = 0;
  std::vector<uint8_t> ours_, theirs_;
};

// The camera's case: a polygon clipped to the image plus a guard band of 2 px, its vertices
// shifted by half a pixel (world/camera.cc), of up to 48 vertices.
TEST_F(RasterTest, ConvexPolygonsWithinTheGuardBandMatchOpenCv) {
  Run(4000, [&] {
    const double rx = Real(0.0, 1.5 * w_), ry = Real(0.0, 1.5 * h_);
    std::vector<FixedPoint> pts =
        Convex(Uniform(3, 48), Real(-0.5 * w_, 1.5 * w_), Real(-0.5 * h_, 1.5 * h_), rx, ry);
    for (FixedPoint& p : pts) {
      p.x = std::clamp(p.x, -5 * One() / 2, (2 * w_ + 3) * One() / 2);
      p.y = std::clamp(p.y, -5 * One() / 2, (2 * h_ + 3) * One() / 2);
    }
    return pts;
  });
}

TEST_F(RasterTest, SmallAndThinPolygonsMatchOpenCv) {
  Run(3000, [&] {
    // Radii of a tenth of a pixel to a few pixels, one of them often near zero: slivers.
    const double rx = Real(0.0, 4.0), ry = Uniform(0, 2) == 0 ? Real(0.0, 0.3) : Real(0.0, 4.0);
    return Convex(Uniform(3, 12), Real(-3.0, w_ + 2.0), Real(-3.0, h_ + 2.0), rx, ry);
  });
}

TEST_F(RasterTest, DegeneratePolygonsMatchOpenCv) {
  Run(3000, [&] {
    std::vector<FixedPoint> pts(Uniform(1, 8));
    const int kind = Uniform(0, 3);
    const int x0 = Coord(-3.0, w_ + 2.0), y0 = Coord(-3.0, h_ + 2.0);
    const int dx = Uniform(-3 * One(), 3 * One()), dy = Uniform(-3 * One(), 3 * One());
    for (size_t i = 0; i < pts.size(); ++i) {
      switch (kind) {
        case 0:  // all on one point
          pts[i] = {x0, y0};
          break;
        case 1:  // within one pixel
          pts[i] = {x0 + Uniform(0, One() - 1), y0 + Uniform(0, One() - 1)};
          break;
        case 2: {  // collinear, in any order
          const int t = Uniform(-4, 4);
          pts[i] = {x0 + dx * t, y0 + dy * t};
          break;
        }
        default:  // on a horizontal or vertical line
          pts[i] = Uniform(0, 1) ? FixedPoint{Coord(-3.0, w_ + 2.0), y0}
                                 : FixedPoint{x0, Coord(-3.0, h_ + 2.0)};
      }
    }
    return pts;
  });
}

// Every sub-pixel shift OpenCV takes, not only the camera's.
TEST_F(RasterTest, OtherShiftsMatchOpenCv) {
  Run(3000, [&] {
    shift_ = Uniform(1, 16);
    return Convex(Uniform(3, 16), Real(-3.0, w_ + 2.0), Real(-3.0, h_ + 2.0), Real(0.0, w_),
                  Real(0.0, h_));
  });
}

// Beyond what the camera hands over: vertices far outside the image, and polygons that are not
// convex (the two must still agree, as the same algorithm).
TEST_F(RasterTest, FarOutsideAndNonConvexPolygonsMatchOpenCv) {
  Run(3000, [&] {
    if (Uniform(0, 1) == 0) {
      return Convex(Uniform(3, 48), Real(-3.0 * w_, 4.0 * w_), Real(-3.0 * h_, 4.0 * h_),
                    Real(0.0, 6.0 * w_), Real(0.0, 6.0 * h_));
    }
    std::vector<FixedPoint> pts(Uniform(3, 10));
    for (FixedPoint& p : pts) p = {Coord(-w_, 2.0 * w_), Coord(-h_, 2.0 * h_)};
    return pts;
  });
}

}  // namespace
}  // namespace bioforage::world
