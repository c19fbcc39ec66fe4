// The agent node: one robot's controller as a process over DDS, made reusable so that a user's own
// controller is a main of a few lines (docs/controllers.md, examples/random_forager.cc). It parses
// the agent's flags (--id, --config, --domain, --state, --calibration, --peers, --secure, ...),
// reads the robot's own sensor frames and the global Rw, drives the controller through AgentStep
// (agent/agent_step.h: the lockstep's rules) and writes its wheel speeds and telemetry.
//
// Reads:  bioforage_SensorFrame    (its own robot's frames only: partition "robot<N>")
//         bioforage_Reward         (the global Rw)
// Writes: bioforage_MotorCommand   (its wheel speeds for each tick; a hello at start)
//         bioforage_AgentTelemetry (thresholds after each Rw, for observers)
#ifndef BIOFORAGE_AGENT_NODE_H_
#define BIOFORAGE_AGENT_NODE_H_

#include <string>

#include "agent/controller.h"

namespace bioforage::agent {

// Runs the node until the run ends; returns the process's exit code (core/exit_codes.h).
// `factory` makes the robot's controller; `description` is the first line of --help.
int RunAgentNode(int argc, char** argv, const ControllerFactory& factory,
                 const std::string& description);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_NODE_H_
