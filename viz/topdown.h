// A top-down picture of the arena for people: walls, the target discs in their colours (the
// active one ringed), robots as oriented rectangles in their id's colour with the id written on
// them, and each robot's trail. Used by `bioforage render` and the launcher's --view and
// --snapshot-every.
#ifndef BIOFORAGE_VIZ_TOPDOWN_H_
#define BIOFORAGE_VIZ_TOPDOWN_H_

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/proto/config.pb.h"
#include "core/types.h"

namespace bioforage::viz {

struct TopDownStyle {
  double px_per_m = 200.0;  // scale
  int margin_px = 12;       // blank border around the outer face of the walls
  bool caption = true;      // reserve a band above the arena for TopDownState::caption
  int trail_thickness = 2;  // px
};

// What to draw. Vectors are indexed by robot id (poses, alive, trails) or by target index into
// config.target (retrieved_by); any of them may be empty.
struct TopDownState {
  std::vector<Pose2> poses;
  std::vector<bool> alive;                       // empty: all alive; dead robots are grey
  std::vector<std::vector<cv::Point2d>> trails;  // past centre positions, m, oldest first
  int active_target = -1;                        // ringed; -1 none
  std::vector<int> retrieved_by;                 // robot that took the target, -1 none
  std::string caption;                           // one line, drawn in the top band
};

// The size of the picture DrawTopDown makes for this arena and style (even width and height,
// as video codecs want).
cv::Size TopDownSize(const config::Experiment& config, const TopDownStyle& style);

// Draws the arena (BGR, 8 bits per channel, TopDownSize(config, style)).
cv::Mat DrawTopDown(const config::Experiment& config, const TopDownState& state,
                    const TopDownStyle& style = TopDownStyle());

// The colour (BGR) robot `id` is drawn in: a fixed palette of 10, then repeated.
cv::Scalar RobotColour(int id);

}  // namespace bioforage::viz

#endif  // BIOFORAGE_VIZ_TOPDOWN_H_
