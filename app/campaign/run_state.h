// Whether a campaign's run is done: the state of its folder's record against the run the spec
// asks for (the runner's resume and the Slurm status read it).
#ifndef BIOFORAGE_APP_CAMPAIGN_RUN_STATE_H_
#define BIOFORAGE_APP_CAMPAIGN_RUN_STATE_H_

#include <string>

#include "app/campaign/spec.h"

namespace bioforage::campaign {

enum class RunState {
  kMissing,   // no run.pb (never started)
  kPartial,   // a record without End, or with fewer cycles than asked, or for another run
  kComplete,  // End with cycles_completed == cycles (or ended by max sim time)
};
// The state of run `run` in its folder `run_dir` (which holds run.pb).
RunState CheckRun(const std::string& run_dir, const Run& run);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_RUN_STATE_H_
