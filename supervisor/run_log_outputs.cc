#include "supervisor/run_log_outputs.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <filesystem>

#include "core/util/atomic_file.h"

namespace bioforage::supervisor {

RunLogOutputs::RunLogOutputs(const std::string& out_dir, const config::Experiment& config,
                             int domain, bool resume)
    : out_dir_(out_dir),
      resumed_(resume),
      log_(out_dir, config, domain, RunLogOptions(),
           resume ? RunLog::Open::kResume : RunLog::Open::kCreate) {}

void RunLogOutputs::Tick(const TickRecord& t) {
  log_.OnTick(t.tick, t.sim_time, t.active_target, t.cycle, *t.robots, t.force_pose);
}

void RunLogOutputs::Fault(const FaultRecord& f) {
  log_.OnFault(f.action, f.process, f.cycle, f.tick, f.detail);
}

void RunLogOutputs::End(const RunEnd& end) {
  if (!end.stall_json.empty()) {
    try {
      WriteFileAtomically((std::filesystem::path(out_dir_) / "stall.json").string(),
                          end.stall_json);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }
  log_.Finish(end.reason, end.ticks, end.sim_time, end.wall_s);
}

}  // namespace bioforage::supervisor
