// Where the robots start (docs/world.md, "Start poses"): config.start where given, the others
// drawn from config.seed. Pure geometry on the config, in core so that the config's validation
// (core/config.cc) draws the same placement the world will, and refuses a config whose robots
// cannot be placed before any process starts.
#ifndef BIOFORAGE_CORE_START_POSES_H_
#define BIOFORAGE_CORE_START_POSES_H_

#include <vector>

#include "core/proto/config.pb.h"
#include "core/types.h"

namespace bioforage {

inline constexpr double kStartWallMarginM = 0.02;  // between a start footprint and the walls
inline constexpr double kStartGapM = 0.02;         // between two start footprints

// The start poses WorldSim uses for a config. Throws std::runtime_error if 10000 draws cannot
// place a robot.
std::vector<Pose2> StartPoses(const config::Experiment& config);

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_START_POSES_H_
