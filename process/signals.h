// Stop signals, the same in every process: SIGINT and SIGTERM set a flag that loops poll (the
// process then saves what it has and exits ExitCodeForSignal(sig)); a second signal exits at
// once (but for the parent's death signal repeated, process/child.h's die_with_parent). SIGPIPE
// is ignored.
#ifndef BIOFORAGE_PROCESS_SIGNALS_H_
#define BIOFORAGE_PROCESS_SIGNALS_H_

namespace bioforage {

void InstallStopHandlers();
bool StopRequested();
int StopSignal();  // the signal that asked to stop, 0 if none

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_SIGNALS_H_
