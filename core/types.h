// Plain data exchanged between the pure-logic classes (world, agent, supervisor). The process
// mains convert between these and the DDS samples of idl/bioforage.idl.
#ifndef BIOFORAGE_TYPES_H_
#define BIOFORAGE_TYPES_H_

#include <array>
#include <cstdint>
#include <vector>

namespace bioforage {

// Sides of the robot, in the paper's order of the x in C_x, D_x, T_x, V_x.
enum Side { kLeft = 0, kCentre = 1, kRight = 2 };

// One robot's sensor frame (what the world renders and the agent perceives).
struct SensorData {
  int64_t tick = 0;
  double sim_time = 0.0;           // s
  int width = 0;                   // camera px
  int height = 0;                  // camera px
  std::vector<uint8_t> rgb;        // width * height * 3, row-major, top row first
  std::array<float, 3> range_m{};  // D_L, D_C, D_R: nearest hit per side, max range if none
  std::array<bool, 3> contact{};   // C_L, C_C, C_R
  int ground_colour = 0;           // T: config::Colour of the active target underfoot, 0 none
};

// Wheel speeds (m/s) commanded by an agent.
struct WheelSpeeds {
  double left = 0.0;
  double right = 0.0;
};

struct Pose2 {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, counter-clockwise from +x
};

}  // namespace bioforage

#endif  // BIOFORAGE_TYPES_H_
