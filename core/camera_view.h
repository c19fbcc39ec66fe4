// What floor a robot's camera can see, from the config alone: the camera of world/camera.h, a
// pinhole on the robot's front edge (config.robot.length_m / 2 ahead of its centre),
// sensors.camera_height_m above the floor, pitched down by sensors.camera_tilt_deg, with square
// pixels (its vertical field follows from the horizontal one and the image's aspect).
#ifndef BIOFORAGE_CORE_CAMERA_VIEW_H_
#define BIOFORAGE_CORE_CAMERA_VIEW_H_

#include "core/proto/config.pb.h"

namespace bioforage {

// m from the robot's centre, along its heading, to the nearest floor point the camera sees (the
// lower edge of the image's bottom row): the floor closer than this, a disc the robot stands
// next to included, never enters its view. 0.29 m with the default camera.
double NearestFloorSeenM(const config::Experiment& config);

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_CAMERA_VIEW_H_
