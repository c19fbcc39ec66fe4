// Which controller drives each robot (config::Controller, docs/controllers.md): the robot's
// robot_controller entry, else the experiment's controller. Read by the agents' factory, the
// launcher (which program to start), the summary and the report.
#ifndef BIOFORAGE_CORE_CONTROLLER_CHOICE_H_
#define BIOFORAGE_CORE_CONTROLLER_CHOICE_H_

#include <string>
#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage {

// The controller of robot `robot` (the last robot_controller naming it wins; validation allows
// one).
const config::Controller& ControllerOf(const config::Experiment& e, int robot);
// Its name in summaries and reports: Controller.name if set, else "spiking",
// "response-threshold" (reinforced), "response-threshold-fixed", or the program's file name.
std::string ControllerName(const config::Controller& c);
// Per robot 0 .. robots - 1.
std::vector<std::string> ControllerNames(const config::Experiment& e);
// "spiking x2, response-threshold x2" (in order of first robot), or the one name for a uniform
// team.
std::string TeamDescription(const config::Experiment& e);

// The executable that drives robot `robot` in a DDS run: BIN_DIR/agent for a built-in controller;
// for CONTROLLER_PROGRAM its program, a bare name (no '/') taken from BIN_DIR, a path as given.
std::string AgentProgram(const config::Experiment& e, int robot, const std::string& bin_dir);

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_CONTROLLER_CHOICE_H_
