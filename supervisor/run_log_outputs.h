// The supervisor step's record, written into the run's folder: SupervisorStep::Outputs whose
// record entries go to a RunLog (events.csv, run.pb, cycles.jsonl, summary.json) and whose end
// writes stall.json for a stalled run. The samples (Reward, Ack) are left to the executor that
// derives from it: the supervisor node writes them on DDS (supervisor/main.cc), the one-process
// executor hands them to the world and the agents (app/cli/inproc_run.h).
#ifndef BIOFORAGE_SUPERVISOR_RUN_LOG_OUTPUTS_H_
#define BIOFORAGE_SUPERVISOR_RUN_LOG_OUTPUTS_H_

#include <string>

#include "supervisor/run_log.h"
#include "supervisor/supervisor_step.h"

namespace bioforage::supervisor {

class RunLogOutputs : public SupervisorStep::Outputs {
 public:
  // Creates the run's files in out_dir, or (`resume`) takes up those there (RunLog::Open).
  // Throws std::runtime_error if it cannot.
  RunLogOutputs(const std::string& out_dir, const config::Experiment& config, int domain,
                bool resume);

  void Tick(const TickRecord& t) override;
  void Retrieval(const RetrievalEvent& event) override { log_.OnRetrieval(event); }
  void Rw(const RwEvent& event) override { log_.OnRw(event); }
  void Liveness(int64_t tick, int robot, bool alive) override {
    log_.OnLiveness(tick, robot, alive);
  }
  void Fault(const FaultRecord& f) override;
  void Telemetry(const TelemetryEntry& telemetry) override { log_.OnTelemetry(telemetry); }
  // stall.json (if any), then the record's end and the final summary. A stall document that
  // cannot be written is logged; the run's end is still recorded.
  void End(const RunEnd& end) override;
  // A file of the run could not be written: the summary says so (RunLog::FinishWriteFailed).
  bool WriteFailed(const WriteError& error, int64_t ticks, double sim_time, double wall_s) {
    return log_.FinishWriteFailed(error, ticks, sim_time, wall_s);
  }

  // What the record held, for a resuming step; null for a new run.
  const RunLogResume* resume() const { return resumed_ ? &log_.resume() : nullptr; }
  const RunLog& log() const { return log_; }

 private:
  std::string out_dir_;
  bool resumed_;
  RunLog log_;
};

}  // namespace bioforage::supervisor

#endif  // BIOFORAGE_SUPERVISOR_RUN_LOG_OUTPUTS_H_
