// An agent's learned state (AgentStep::SaveState, Brain::SaveState) in a file, for the agent
// process (--state FILE) and the one-process executor (--agent-state): written whole or not at
// all (through a temporary and a rename), read back if the file exists.
#ifndef BIOFORAGE_AGENT_STATE_FILE_H_
#define BIOFORAGE_AGENT_STATE_FILE_H_

#include <string>

#include "agent/agent_step.h"

namespace bioforage::agent {

// Writes the step's state to `path`; a failure is logged (the run goes on: the state is saved
// again at the next Rw) and returns false.
bool SaveStateFile(const AgentStep& step, const std::string& path);

// Loads the step's state from `path` if the file exists (false if it does not); throws
// ConfigError (a bad state: exit 2) or std::runtime_error (unreadable).
bool LoadStateFile(AgentStep& step, const std::string& path);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_STATE_FILE_H_
