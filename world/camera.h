// The robot's forward camera: a pinhole camera on the robot's front edge, rendered by projecting
// the few shapes of the scene (walls, other robots, the active target's disc) and filling them
// (world/raster.h: OpenCV's polygon filling, pixel for pixel, without its allocations). No ray is
// cast per pixel. See docs/world.md for the model.
#ifndef BIOFORAGE_WORLD_CAMERA_H_
#define BIOFORAGE_WORLD_CAMERA_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/arena.h"
#include "core/proto/config.pb.h"
#include "core/types.h"

namespace bioforage::world {

// Renders the camera image of one robot. Thread-compatible: Render is const and keeps no state.
class Camera {
 public:
  // Takes the camera model (config.sensors), the robot body (config.robot), the walls
  // (config.arena) and the targets from the config.
  explicit Camera(const config::Experiment& config);

  int width() const { return width_; }
  int height() const { return height_; }

  // Draws what robot `self` sees into rgb (width * height * 3 bytes, RGB, top row first):
  // sky, floor, walls, the other robots (boxes) and, if active_target >= 0, that target's disc in
  // its colour. Every pixel is exactly one of kSkyRgb, kFloorRgb, kWallRgb, kRobotRgb or the
  // active target's Info(colour).rgb.
  void Render(const std::vector<Pose2>& poses, int self, int active_target, uint8_t* rgb) const;

  // Projects a world point (m; z up from the floor) seen by a robot at `robot` into continuous
  // pixel coordinates (u to the right, v down, (0, 0) the top-left corner of the image). Returns
  // false if the point is behind the camera's near plane. For tests and debugging.
  bool Project(const Pose2& robot, double x, double y, double z, double* u, double* v) const;

 private:
  struct Frame;  // the camera's position and axes for one pose
  Frame MakeFrame(const Pose2& robot) const;
  // False when no part of the robot at `robot` can be in the image seen from `fr` (culling).
  bool MayBeInView(const Frame& fr, const Pose2& robot) const;

  int width_;
  int height_;
  double fx_;           // focal length, px (square pixels)
  double cx_, cy_;      // principal point, px
  double tilt_rad_;     // pitched down
  double cam_height_;   // m above the floor
  double cam_forward_;  // m ahead of the robot's centre (its front edge)
  double robot_length_, robot_width_, robot_height_;
  double robot_half_diagonal_;
  double bounding_radius_;  // of a robot's box, m
  std::vector<WallFace> walls_;
  double wall_height_;
  struct Disc {
    double x, y, r;
    std::array<uint8_t, 3> rgb;
  };
  std::vector<Disc> targets_;
};

// Writes a camera image (SensorData.rgb, width x height) as a PNG file, each pixel scaled up to
// scale x scale (nearest neighbour) so it can be looked at. Returns false, with what went wrong
// in *error (if given) for the caller to log, if the frame is empty or the file cannot be
// written; never throws.
bool SaveCameraPng(const SensorData& frame, const std::string& path, int scale = 1,
                   std::string* error = nullptr);

// Every robot's frame of `tick` as DIR/robot<N>-tick<K>.png (nothing if dir is empty); returns
// one message per frame that could not be written.
std::vector<std::string> SaveCameraPngs(const std::vector<SensorData>& frames,
                                        const std::string& dir, int64_t tick);

}  // namespace bioforage::world

#endif  // BIOFORAGE_WORLD_CAMERA_H_
