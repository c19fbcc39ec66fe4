// Arena geometry shared by the physics, the camera and the pictures: the inner faces of the walls.
#ifndef BIOFORAGE_CORE_ARENA_H_
#define BIOFORAGE_CORE_ARENA_H_

#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage {

// A wall's inner face, seen from inside the arena, from (x0, y0) to (x1, y1), m.
struct WallFace {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};

// Number of straight wall segments that approximate a circular arena.
constexpr int kCircleWallSegments = 64;

// The inner faces of the arena's walls, counter-clockwise: 4 for a rectangle; for a circle, the
// 64 sides of the regular polygon whose inscribed circle is the arena's circle. The Bullet walls
// (world/world_sim.cc), the camera (world/camera.cc) and the top-down view (viz/) all use these faces.
std::vector<WallFace> ArenaWallFaces(const config::Arena& arena);

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_ARENA_H_
