// Perception: synthetic camera images with a coloured blob in the left, centre or right third
// give that colour's V_x; grey floor, walls, sky and robots give nothing; neighbouring hues are
// told apart; distances, contacts and the target sensor map to D_x, C_x and T.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "agent/perception.h"
#include "core/colours.h"

namespace bioforage::agent {
namespace {

constexpr int kW = 64, kH = 32;
const std::vector<int> kAll = {config::BLUE,   config::YELLOW, config::RED,
                               config::VIOLET, config::GREEN,  config::ORANGE};

SensorData Scene() {
  // Sky above the horizon, a wall band, floor below, a dark robot: the world's greys.
  SensorData f;
  f.width = kW;
  f.height = kH;
  f.rgb.resize(kW * kH * 3);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      std::array<uint8_t, 3> c = y < 4 ? kSkyRgb : (y < 8 ? kWallRgb : kFloorRgb);
      if (x >= 50 && x < 58 && y >= 6 && y < 14) c = kRobotRgb;
      for (int k = 0; k < 3; ++k) f.rgb[3 * (y * kW + x) + k] = c[k];
    }
  }
  f.range_m = {0.6f, 0.6f, 0.6f};
  return f;
}

void Paint(SensorData* f, int x0, int x1, int y0, int y1, std::array<uint8_t, 3> rgb,
           double blend = 1.0) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      uint8_t* p = &f->rgb[3 * (y * f->width + x)];
      for (int k = 0; k < 3; ++k) {
        p[k] = static_cast<uint8_t>(blend * rgb[k] + (1.0 - blend) * p[k] + 0.5);
      }
    }
  }
}

int IndexOf(config::Colour c) {
  for (size_t i = 0; i < kAll.size(); ++i) {
    if (kAll[i] == c) return static_cast<int>(i);
  }
  return -1;
}

TEST(PerceptionTest, BlobInEachThird) {
  Perception p(kAll, PerceptionParams{});
  Percept out;
  // Thirds of 64 px: [0, 21), [21, 43), [43, 64).
  const std::array<std::array<int, 2>, 3> spans = {{{4, 12}, {28, 36}, {50, 60}}};
  for (int side = 0; side < 3; ++side) {
    SensorData f = Scene();
    Paint(&f, spans[side][0], spans[side][1], 14, 18, Info(config::BLUE).rgb);
    p.Process(f, &out);
    const int b = IndexOf(config::BLUE);
    for (int x = 0; x < 3; ++x) {
      EXPECT_EQ(out.vision[b][x], x == side ? 1.0 : 0.0) << "blob in third " << side;
    }
    EXPECT_EQ(out.pixels[b][side], (spans[side][1] - spans[side][0]) * 4);
    EXPECT_EQ(out.blobs[b], 1);
    for (size_t c = 0; c < kAll.size(); ++c) {
      if (static_cast<int>(c) == b) continue;
      EXPECT_EQ(out.vision[c], (std::array<double, 3>{0, 0, 0})) << "colour " << kAll[c];
    }
  }
}

TEST(PerceptionTest, BlobAcrossTwoThirdsAndTheThirdBoundaries) {
  Perception p({config::RED}, PerceptionParams{});
  Percept out;
  SensorData f = Scene();
  Paint(&f, 18, 24, 20, 22, Info(config::RED).rgb);  // columns 18..20 left, 21..23 centre
  p.Process(f, &out);
  EXPECT_EQ(out.pixels[0][kLeft], 6);
  EXPECT_EQ(out.pixels[0][kCentre], 6);
  EXPECT_EQ(out.pixels[0][kRight], 0);
  f = Scene();
  Paint(&f, 42, 44, 20, 21, Info(config::RED).rgb);  // column 42 centre, 43 right
  p.Process(f, &out);
  EXPECT_EQ(out.pixels[0][kCentre], 1);
  EXPECT_EQ(out.pixels[0][kRight], 1);
}

TEST(PerceptionTest, StimulusSaturatesAtTwoPixels) {
  Perception p({config::YELLOW}, PerceptionParams{});
  Percept out;
  SensorData f = Scene();
  Paint(&f, 30, 31, 20, 21, Info(config::YELLOW).rgb);  // one pixel
  p.Process(f, &out);
  EXPECT_EQ(out.vision[0][kCentre], 0.5);
  Paint(&f, 31, 32, 20, 21, Info(config::YELLOW).rgb);  // two
  p.Process(f, &out);
  EXPECT_EQ(out.vision[0][kCentre], 1.0);
}

TEST(PerceptionTest, NoFalsePositivesOnTheWorldsGreys) {
  Perception p(kAll, PerceptionParams{});
  Percept out;
  SensorData f = Scene();
  // Every grey level and slightly tinted greys (saturation below the 0.35 floor).
  for (int x = 0; x < kW; ++x) {
    const uint8_t g = static_cast<uint8_t>(x * 4);
    Paint(&f, x, x + 1, 24, 28, {g, g, g});
    Paint(&f, x, x + 1, 28, 32,
          {static_cast<uint8_t>(g * 0.7 + 60), static_cast<uint8_t>(g * 0.8 + 50),
           static_cast<uint8_t>(g * 0.75 + 60)});
  }
  p.Process(f, &out);
  for (size_t c = 0; c < kAll.size(); ++c) {
    EXPECT_EQ(out.vision[c], (std::array<double, 3>{0, 0, 0})) << "colour " << kAll[c];
    EXPECT_EQ(out.blobs[c], 0);
  }
  // Dark but saturated pixels (value below the 0.2 floor) do not count either.
  Paint(&f, 30, 34, 20, 22, {0, 0, 40});
  p.Process(f, &out);
  EXPECT_EQ(out.vision[IndexOf(config::BLUE)][kCentre], 0.0);
}

TEST(PerceptionTest, NeighbouringHuesAreDistinguished) {
  Perception p(kAll, PerceptionParams{});
  Percept out;
  // Each colour alone in the centre: only its own S&SM sees it.
  for (config::Colour shown :
       {config::BLUE, config::VIOLET, config::RED, config::ORANGE, config::YELLOW, config::GREEN}) {
    SensorData f = Scene();
    Paint(&f, 26, 38, 16, 20, Info(shown).rgb);
    p.Process(f, &out);
    for (size_t c = 0; c < kAll.size(); ++c) {
      EXPECT_EQ(out.vision[c][kCentre], kAll[c] == shown ? 1.0 : 0.0)
          << Info(shown).name << " seen as " << Info(kAll[c]).name;
    }
  }
  // Blue on the left and violet on the right at once.
  SensorData f = Scene();
  Paint(&f, 2, 10, 16, 20, Info(config::BLUE).rgb);
  Paint(&f, 50, 60, 16, 20, Info(config::VIOLET).rgb);
  p.Process(f, &out);
  EXPECT_EQ(out.vision[IndexOf(config::BLUE)], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(out.vision[IndexOf(config::VIOLET)], (std::array<double, 3>{0, 0, 1}));
}

TEST(PerceptionTest, EdgesBlendedWithTheFloorKeepTheirHue) {
  // Anti-aliased disc edges mix the colour with grey: the hue is unchanged, saturation drops.
  Perception p({config::ORANGE, config::RED}, PerceptionParams{});
  Percept out;
  SensorData f = Scene();
  Paint(&f, 30, 32, 20, 22, Info(config::ORANGE).rgb, 0.5);
  p.Process(f, &out);
  EXPECT_EQ(out.vision[0][kCentre], 1.0);
  EXPECT_EQ(out.vision[1][kCentre], 0.0);
  // Red, whose hue is 0 deg, is matched on both sides of the hue circle.
  f = Scene();
  Paint(&f, 30, 32, 20, 22, {230, 20, 40});  // hue about 354 deg
  Paint(&f, 4, 6, 20, 22, {230, 40, 20});    // hue about 5 deg
  p.Process(f, &out);
  EXPECT_EQ(out.vision[1][kCentre], 1.0);
  EXPECT_EQ(out.vision[1][kLeft], 1.0);
  EXPECT_EQ(out.vision[0][kLeft], 0.0);
}

TEST(PerceptionTest, SmallBlobsIgnoredWhenAsked) {
  PerceptionParams params;
  params.min_blob_px = 3;
  Perception p({config::GREEN}, params);
  Percept out;
  SensorData f = Scene();
  Paint(&f, 5, 6, 20, 21, Info(config::GREEN).rgb);    // an isolated pixel: noise
  Paint(&f, 30, 32, 20, 22, Info(config::GREEN).rgb);  // a 4 px blob
  p.Process(f, &out);
  EXPECT_EQ(out.blobs[0], 1);
  EXPECT_EQ(out.pixels[0][kLeft], 0);
  EXPECT_EQ(out.pixels[0][kCentre], 4);
}

TEST(PerceptionTest, DistancesContactsAndTargetSensor) {
  Perception p({config::BLUE, config::YELLOW}, PerceptionParams{});  // avoid within 0.25 m
  EXPECT_EQ(p.Proximity(0.6), 0.0);
  EXPECT_EQ(p.Proximity(0.25), 0.0);
  EXPECT_DOUBLE_EQ(p.Proximity(0.125), 0.5);
  EXPECT_EQ(p.Proximity(0.0), 1.0);
  EXPECT_EQ(p.Proximity(-0.01), 1.0);
  Percept out;
  SensorData f = Scene();
  f.range_m = {0.1f, 0.6f, 0.3f};
  f.contact = {false, true, false};
  f.ground_colour = config::YELLOW;
  p.Process(f, &out);
  EXPECT_NEAR(out.proximity[kLeft], 0.6, 1e-6);
  EXPECT_EQ(out.proximity[kCentre], 0.0);
  EXPECT_EQ(out.proximity[kRight], 0.0);
  EXPECT_EQ(out.contact, (std::array<double, 3>{0, 1, 0}));
  EXPECT_EQ(out.target, (std::vector<double>{0, 1}));
}

TEST(PerceptionTest, ImageOfTheWrongSizeIsAnError) {
  Perception p({config::BLUE}, PerceptionParams{});
  Percept out;
  SensorData f = Scene();
  f.rgb.pop_back();
  EXPECT_THROW(p.Process(f, &out), std::invalid_argument);
  // A frame without an image (width = height = 0) just shows nothing.
  SensorData empty;
  empty.range_m = {0.6f, 0.6f, 0.6f};
  p.Process(empty, &out);
  EXPECT_EQ(out.vision[0], (std::array<double, 3>{0, 0, 0}));
}

// The colour lookup table gives the masks of OpenCV's whole-image RGB -> HSV conversion and
// inRange, pixel for pixel, on frames of random colours (far more distinct values than a
// rendered frame holds, so the table also fills up and falls back to classifying afresh).
TEST(PerceptionTest, LookupTableMatchesWholeImageHsv) {
  Perception p(kAll, PerceptionParams{});
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    SensorData f = Scene();
    const int palette = trial < 10 ? 8 : 4000;  // few distinct values, then many
    std::vector<std::array<uint8_t, 3>> colours(palette);
    for (auto& c : colours) {
      for (auto& v : c) v = static_cast<uint8_t>(rng() & 0xff);
    }
    for (size_t k = 0; k < f.rgb.size(); k += 3) {
      const auto& c = colours[rng() % palette];
      for (int i = 0; i < 3; ++i) f.rgb[k + i] = c[i];
    }
    Percept out;
    p.Process(f, &out);
    const cv::Mat rgb(kH, kW, CV_8UC3, f.rgb.data());
    cv::Mat hsv;
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
    for (size_t i = 0; i < kAll.size(); ++i) {
      const double h = Info(kAll[i]).hue_deg / 2.0, tol = 10.0 / 2.0;
      const double lo = std::ceil(h - tol), hi = std::floor(h + tol);
      const cv::Scalar s_v(0, std::ceil(0.35 * 255), std::ceil(0.2 * 255));
      cv::Mat want, second;
      cv::inRange(hsv, cv::Scalar(std::max(lo, 0.0), s_v[1], s_v[2]),
                  cv::Scalar(std::min(hi, 179.0), 255, 255), want);
      if (lo < 0) {
        cv::inRange(hsv, cv::Scalar(180 + lo, s_v[1], s_v[2]), cv::Scalar(179, 255, 255), second);
        cv::bitwise_or(want, second, want);
      } else if (hi > 179) {
        cv::inRange(hsv, cv::Scalar(0, s_v[1], s_v[2]), cv::Scalar(hi - 180, 255, 255), second);
        cv::bitwise_or(want, second, want);
      }
      EXPECT_EQ(cv::countNonZero(want != p.mask(static_cast<int>(i))), 0)
          << "trial " << trial << ", colour " << i;
    }
  }
}

// The blobs are OpenCV's 8-connected components: on random scatters of one colour the blob count
// and the mask left after the small blobs are erased are those cv::connectedComponentsWithStats
// gives.
TEST(PerceptionTest, BlobsAreOpenCvsEightConnectedComponents) {
  PerceptionParams params;
  params.min_blob_px = 3;
  Perception p({config::GREEN}, params);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    SensorData f = Scene();
    const int density = 5 + trial % 40;  // percent of the pixels
    cv::Mat want(kH, kW, CV_8U, cv::Scalar(0));
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        if (static_cast<int>(rng() % 100) >= density) continue;
        Paint(&f, x, x + 1, y, y + 1, Info(config::GREEN).rgb);
        want.at<uint8_t>(y, x) = 255;
      }
    }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(want, labels, stats, centroids, 8, CV_32S);
    int kept = 0;
    for (int l = 1; l < n; ++l) kept += stats.at<int>(l, cv::CC_STAT_AREA) >= params.min_blob_px;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const int l = labels.at<int>(y, x);
        if (l > 0 && stats.at<int>(l, cv::CC_STAT_AREA) < params.min_blob_px) {
          want.at<uint8_t>(y, x) = 0;
        }
      }
    }
    Percept out;
    p.Process(f, &out);
    EXPECT_EQ(out.blobs[0], kept) << "trial " << trial;
    EXPECT_EQ(cv::countNonZero(want != p.mask(0)), 0) << "trial " << trial;
  }
}

}  // namespace
}  // namespace bioforage::agent
