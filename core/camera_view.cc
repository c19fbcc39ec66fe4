#include "core/camera_view.h"

#include <cmath>
#include <numbers>

namespace bioforage {

double NearestFloorSeenM(const config::Experiment& config) {
  const config::Sensors& s = config.sensors();
  const double hfov = s.camera_fov_deg() * std::numbers::pi / 180.0;
  const double fx = (s.camera_width_px() / 2.0) / std::tan(hfov / 2.0);
  // The bottom row's lower edge, below the optical axis by half the image's height.
  const double down =
      s.camera_tilt_deg() * std::numbers::pi / 180.0 + std::atan((s.camera_height_px() / 2.0) / fx);
  const double ahead = config.robot().length_m() / 2.0;
  if (down >= std::numbers::pi / 2) return ahead;  // it sees the floor straight below it
  return ahead + s.camera_height_m() / std::tan(down);
}

}  // namespace bioforage
