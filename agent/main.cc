// agent --id N: one robot's controller, an independent process: the spiking brain, or the
// controller the config gives the robot (agent/controller.h). It knows only its own sensor
// frames and the global reward; it keeps no shared state and never reads another agent's
// topics. The DDS adapter is agent/node.h (its header lists the topics); the rules (learn every
// announced Rw before stepping; after a gap, resynchronise) are in agent/agent_step.h.
#include "agent/controller.h"
#include "agent/node.h"

int main(int argc, char** argv) {
  return bioforage::agent::RunAgentNode(
      argc, argv, bioforage::agent::MakeBuiltInController,
      "agent: one robot's controller (the config's: the spiking brain by default); learns from "
      "the global reward Rw");
}
