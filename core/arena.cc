#include "core/arena.h"

#include <cmath>
#include <numbers>

namespace bioforage {

std::vector<WallFace> ArenaWallFaces(const config::Arena& arena) {
  std::vector<WallFace> faces;
  if (arena.shape() == config::Arena::CIRCLE) {
    const int n = kCircleWallSegments;
    const double apothem = arena.diameter_m() / 2.0;
    const double half = std::numbers::pi / n;
    const double rv = apothem / std::cos(half);  // vertex radius
    faces.reserve(n);
    for (int i = 0; i < n; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / n;
      faces.push_back({rv * std::cos(phi - half), rv * std::sin(phi - half),
                       rv * std::cos(phi + half), rv * std::sin(phi + half)});
    }
  } else {
    const double w = arena.width_m() / 2.0;
    const double h = arena.height_m() / 2.0;
    faces = {{-w, -h, w, -h}, {w, -h, w, h}, {w, h, -w, h}, {-w, h, -w, -h}};
  }
  return faces;
}

}  // namespace bioforage
