// The robot's camera: where the active target appears, what is (not) drawn, and the PNG dump.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "core/camera_view.h"
#include "core/colours.h"
#include "core/config.h"
#include "tests/util/test_util.h"
#include "world/camera.h"
#include "world/world_sim.h"

namespace bioforage::world {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kW = 64, kH = 32;  // the default camera (config.proto)

using Rgb = std::array<uint8_t, 3>;

Rgb Pixel(const SensorData& s, int col, int row) {
  const size_t i = (static_cast<size_t>(row) * s.width + col) * 3;
  return {s.rgb[i], s.rgb[i + 1], s.rgb[i + 2]};
}

// Columns of the pixels with exactly this colour.
std::vector<int> ColumnsOf(const SensorData& s, const Rgb& rgb) {
  std::vector<int> cols;
  for (int r = 0; r < s.height; ++r) {
    for (int c = 0; c < s.width; ++c) {
      if (Pixel(s, c, r) == rgb) cols.push_back(c);
    }
  }
  return cols;
}

// Two targets (blue at +1, 0 and yellow at -1, -0.6), one robot per start, heading in degrees.
config::Experiment Scene(const std::vector<std::array<double, 3>>& starts) {
  std::string text =
      "arena { shape: RECTANGLE width_m: 3.0 height_m: 2.0 }\n"
      "target { colour: BLUE position { x: 1.0 y: 0.0 } }\n"
      "target { colour: YELLOW position { x: -1.0 y: -0.6 } }\n"
      "sequence: \"B-Y\"\n"
      "robots: " +
      std::to_string(starts.size()) + "\n";
  for (size_t i = 0; i < starts.size(); ++i) {
    text += "start { id: " + std::to_string(i) + " position { x: " + std::to_string(starts[i][0]) +
            " y: " + std::to_string(starts[i][1]) +
            " } heading_deg: " + std::to_string(starts[i][2]) + " }\n";
  }
  return ParseExperiment(text, "camera-test");
}

TEST(WorldCameraTest, TheActiveTargetAppearsInTheExpectedThird) {
  const Rgb blue = Info(config::BLUE).rgb;
  // The robot stands 1.1 m from the blue target, which lies at a bearing of 0, +32 or -32 deg
  // from its heading (left is +); the camera's 90 deg view spans +-45 deg, so the target's
  // image (about +-7 deg wide) falls in the centre, left or right third.
  struct Case {
    double bearing_deg;
    int third;  // 0 left, 1 centre, 2 right
  };
  for (const Case& c : {Case{0.0, 1}, Case{32.0, 0}, Case{-32.0, 2}}) {
    SCOPED_TRACE("bearing " + std::to_string(c.bearing_deg));
    const double heading = -c.bearing_deg;  // target due +x from the robot
    WorldSim sim(Scene({{-0.1, 0.0, heading}}));
    sim.SetActiveTarget(0);
    const SensorData s = sim.Sense(0);
    ASSERT_EQ(s.width, kW);
    ASSERT_EQ(s.height, kH);
    ASSERT_EQ(s.rgb.size(), static_cast<size_t>(kW * kH * 3));
    const std::vector<int> cols = ColumnsOf(s, blue);
    ASSERT_GE(cols.size(), 6u);
    for (int col : cols) {
      EXPECT_GE(col * 3, c.third * kW) << "column " << col;
      EXPECT_LT(col * 3, (c.third + 1) * kW) << "column " << col;
    }
    // And at the column the camera model projects the target's centre to.
    double u = 0, v = 0;
    Camera camera(sim.config());
    ASSERT_TRUE(camera.Project(sim.pose(0), 1.0, 0.0, 0.0, &u, &v));
    double mean = 0;
    for (int col : cols) mean += col + 0.5;
    mean /= cols.size();
    EXPECT_NEAR(mean, u, 1.5);
    // On the floor: below the horizon (16 - 32 tan 20 deg = 4.35 px for the 20 deg tilt).
    EXPECT_GT(v, kH / 2.0 - kW / 2.0 * std::tan(20 * kPi / 180));
    EXPECT_LT(v, kH);
  }
}

// The nearest floor the camera sees (core/camera_view.h, used by the stall diagnosis) is the
// floor point the camera projects onto the image's lower edge, for the default camera and for a
// higher, steeper one.
TEST(WorldCameraTest, TheNearestFloorSeenLiesOnTheImagesLowerEdge) {
  for (const auto& [height_m, tilt_deg] : {std::pair{0.15, 20.0}, std::pair{0.3, 35.0}}) {
    config::Experiment cfg = Scene({{0.0, 0.0, 0.0}});
    cfg.mutable_sensors()->set_camera_height_m(height_m);
    cfg.mutable_sensors()->set_camera_tilt_deg(tilt_deg);
    const Camera camera(cfg);
    const double near = NearestFloorSeenM(cfg);
    double u = 0, v = 0;
    ASSERT_TRUE(camera.Project({0.0, 0.0, 0.0}, near, 0.0, 0.0, &u, &v));
    EXPECT_NEAR(v, kH, 1e-9) << height_m;
    EXPECT_NEAR(u, kW / 2.0, 1e-9) << height_m;
    ASSERT_TRUE(camera.Project({0.0, 0.0, 0.0}, near + 0.01, 0.0, 0.0, &u, &v));
    EXPECT_LT(v, kH) << height_m;  // a little farther: in the image
  }
  EXPECT_NEAR(NearestFloorSeenM(DefaultExperiment()), 0.2920, 1e-4);
}

TEST(WorldCameraTest, AFarTargetStillCoversPixels) {
  // 2.6 m away the disc is a fraction of a pixel tall; it must not vanish.
  config::Experiment cfg = Scene({{-1.3, 0.0, 0.0}});
  cfg.mutable_target(0)->mutable_position()->set_x(1.3);
  WorldSim sim(cfg);
  sim.SetActiveTarget(0);
  EXPECT_GE(ColumnsOf(sim.Sense(0), Info(config::BLUE).rgb).size(), 2u);
}

TEST(WorldCameraTest, OnlyTheActiveTargetIsSeen) {
  WorldSim sim(Scene({{-0.1, 0.0, 0.0}}));  // facing the blue target
  sim.SetActiveTarget(-1);
  const SensorData none = sim.Sense(0);
  for (int colour = 1; colour <= kNumColours; ++colour) {
    EXPECT_TRUE(ColumnsOf(none, Info(colour).rgb).empty()) << Info(colour).name;
  }
  sim.SetActiveTarget(1);  // yellow, behind the robot
  const SensorData other = sim.Sense(0);
  EXPECT_TRUE(ColumnsOf(other, Info(config::BLUE).rgb).empty());
  EXPECT_TRUE(ColumnsOf(other, Info(config::YELLOW).rgb).empty());
  sim.SetActiveTarget(0);
  EXPECT_FALSE(ColumnsOf(sim.Sense(0), Info(config::BLUE).rgb).empty());
}

TEST(WorldCameraTest, WallsRobotsFloorAndSkyAreDrawn) {
  // Robot 0 faces the +x wall 1.2 m ahead of its camera; robot 1 stands crosswise 0.7 m ahead.
  WorldSim sim(Scene({{0.15, 0.6, 0.0}, {1.0, 0.6, 90.0}}));
  const SensorData s = sim.Sense(0);
  const int centre = kW / 2;
  // Robot 1 fills the centre column from the floor up to its top (below the camera height).
  int robot_rows = 0, wall_rows = 0, floor_rows = 0;
  for (int r = 0; r < kH; ++r) {
    const Rgb p = Pixel(s, centre, r);
    robot_rows += p == kRobotRgb;
    wall_rows += p == kWallRgb;
    floor_rows += p == kFloorRgb;
  }
  EXPECT_GE(robot_rows, 3);
  EXPECT_GE(wall_rows, 2);
  EXPECT_GE(floor_rows, 5);
  // Far left column: no robot, the wall above the floor.
  int wall_left = 0;
  for (int r = 0; r < kH; ++r) wall_left += Pixel(s, 0, r) == kWallRgb;
  EXPECT_GE(wall_left, 2);
  EXPECT_EQ(Pixel(s, 0, kH - 1), kFloorRgb);
  // The walls hide the horizon here (they rise above the camera); sky shows only above a low
  // wall.
  config::Experiment low = Scene({{0.15, 0.6, 0.0}});
  low.mutable_arena()->set_wall_height_m(0.02);
  const SensorData open = WorldSim(low).Sense(0);
  EXPECT_EQ(Pixel(open, centre, 0), kSkyRgb);
  EXPECT_NE(Pixel(s, centre, 0), kSkyRgb);
  // Every pixel is one of the scene's colours.
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) {
      const Rgb p = Pixel(s, c, r);
      EXPECT_TRUE(p == kRobotRgb || p == kWallRgb || p == kFloorRgb || p == kSkyRgb)
          << c << "," << r;
    }
  }
}

TEST(WorldCameraTest, ARobotInFrontHidesTheTarget) {
  // Robot 1 stands between robot 0 and the blue target, crosswise, close to robot 0.
  WorldSim sim(Scene({{-0.1, 0.0, 0.0}, {0.45, 0.0, 90.0}}));
  sim.SetActiveTarget(0);
  EXPECT_TRUE(ColumnsOf(sim.Sense(0), Info(config::BLUE).rgb).empty());
}

TEST(WorldCameraTest, ArenaWallFacesCloseTheArena) {
  config::Arena rect;
  rect.set_width_m(3.0);
  rect.set_height_m(2.0);
  const std::vector<WallFace> r = ArenaWallFaces(rect);
  ASSERT_EQ(r.size(), 4u);
  config::Arena circle;
  circle.set_shape(config::Arena::CIRCLE);
  circle.set_diameter_m(3.0);
  const std::vector<WallFace> c = ArenaWallFaces(circle);
  ASSERT_EQ(c.size(), static_cast<size_t>(kCircleWallSegments));
  for (const std::vector<WallFace>* faces : {&r, &c}) {
    for (size_t i = 0; i < faces->size(); ++i) {
      const WallFace& a = (*faces)[i];
      const WallFace& b = (*faces)[(i + 1) % faces->size()];
      EXPECT_NEAR(a.x1, b.x0, 1e-12);
      EXPECT_NEAR(a.y1, b.y0, 1e-12);
      // Counter-clockwise: the centre is on the left of every face.
      EXPECT_GT((a.x1 - a.x0) * (0 - a.y0) - (a.y1 - a.y0) * (0 - a.x0), 0);
    }
  }
  // The circle's faces touch the 1.5 m circle at their midpoints.
  for (const WallFace& f : c) {
    EXPECT_NEAR(std::hypot((f.x0 + f.x1) / 2, (f.y0 + f.y1) / 2), 1.5, 1e-12);
  }
}

TEST(WorldCameraTest, SavesACameraFrameAsPng) {
  testing::ScratchDir dir("camera");
  WorldSim sim(Scene({{-0.1, 0.0, 0.0}}));
  sim.SetActiveTarget(0);
  const SensorData s = sim.Sense(0);
  const std::string path = dir.path() + "/frame.png";
  ASSERT_TRUE(SaveCameraPng(s, path, 4));
  const cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, kW * 4);
  EXPECT_EQ(img.rows, kH * 4);
  // The saved pixel is the frame's (BGR on disk, RGB in the frame).
  const Rgb p = Pixel(s, 10, 20);
  const cv::Vec3b q = img.at<cv::Vec3b>(20 * 4 + 1, 10 * 4 + 2);
  EXPECT_EQ(q[0], p[2]);
  EXPECT_EQ(q[1], p[1]);
  EXPECT_EQ(q[2], p[0]);
  // A failure is told to the caller (who logs it), not printed.
  std::string error;
  EXPECT_FALSE(SaveCameraPng(SensorData{}, dir.path() + "/empty.png", 1, &error));
  EXPECT_NE(error.find("empty or malformed frame"), std::string::npos) << error;
  EXPECT_FALSE(SaveCameraPng(s, dir.path() + "/no/such/dir/x.png", 1, &error));
  EXPECT_NE(error.find("cannot write " + dir.path() + "/no/such/dir/x.png"), std::string::npos)
      << error;
  const std::vector<std::string> errors =
      SaveCameraPngs({s, SensorData{}}, dir.path() + "/frames", 7);
  ASSERT_EQ(errors.size(), 1u);  // robot 1's empty frame
  EXPECT_NE(errors[0].find("robot1-tick7.png"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace bioforage::world
