#include "supervisor/supervisor_step.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "core/exit_codes.h"

namespace bioforage::supervisor {

SupervisorStep::SupervisorStep(const config::Experiment& config, const std::string& out_dir,
                               int domain, bool resume)
    : cfg_(config),
      sequencer_(config),
      log_(out_dir, config, domain, resume ? RunLog::Open::kResume : RunLog::Open::kCreate),
      alive_(config.robots()),
      resumed_(resume) {
  if (!resume) return;
  sequencer_.Resume(log_.cycles(), log_.retrievals());
  last_tick_ = log_.last_tick() > 0 ? log_.last_tick() : -1;
  for (int r = 0; r < cfg_.robots(); ++r) alive_[r] = log_.last_robots()[r].alive;
  const std::string detail = "resumed from the record at tick " + std::to_string(last_tick_) +
                             ", " + std::to_string(sequencer_.cycles_completed()) +
                             " Rw counted, sequence position " +
                             std::to_string(sequencer_.sequence_pos());
  log_.OnResumed(sequencer_.cycles_completed(), last_tick_, detail);
  spdlog::info("{}", detail);
}

TargetStateMsg SupervisorStep::Ack(int64_t tick) const {
  return TargetStateMsg{tick,
                        sequencer_.cycles_completed(),
                        sequencer_.active_target(),
                        sequencer_.active_colour(),
                        sequencer_.sequence_pos(),
                        sequencer_.finished()};
}

bool SupervisorStep::Accepts(const WorldStateMsg& s) const {
  if (resumed_ && s.tick == last_tick_) return true;
  return s.tick > last_tick_ && !sequencer_.finished();
}

void SupervisorStep::OnWorldTick(const WorldStateMsg& s, Outputs& out) {
  if (s.tick == last_tick_) {  // resumed: recorded before, perhaps never acknowledged
    out.Ack(Ack(s.tick));
    return;
  }
  if (last_tick_ >= 0 && s.tick != last_tick_ + 1) {
    spdlog::info("world tick jumped from {} to {}", last_tick_, s.tick);
  }
  last_tick_ = s.tick;
  last_sim_time_ = s.sim_time;
  std::vector<double> travelled(cfg_.robots(), 0.0);
  std::vector<RobotTick> robots(cfg_.robots());
  for (const RobotStateMsg& r : s.robots) {
    if (r.robot < 0 || r.robot >= cfg_.robots()) continue;
    travelled[r.robot] = r.travelled_m;
    robots[r.robot] = RobotTick{r.pose, r.travelled_m, r.alive};
    if (alive_[r.robot] != r.alive) {
      alive_[r.robot] = r.alive;
      log_.OnLiveness(s.tick, r.robot, r.alive);
    }
  }
  const int active_before = sequencer_.active_target();
  const Sequencer::Result result = sequencer_.Step(s.tick, s.sim_time, s.on_target, travelled);
  log_.OnTick(s.tick, s.sim_time, active_before, sequencer_.cycles_completed(), robots,
              result.retrieval.has_value());
  if (result.retrieval) log_.OnRetrieval(*result.retrieval);
  if (result.rw) {
    const RwEvent& rw = *result.rw;
    log_.OnRw(rw);
    out.Reward(RewardMsg{rw.cycle, rw.tick, rw.sim_time, rw.rw_time_s});
    spdlog::info("Rw {} at tick {} ({:.1f} s after the last), space {:.2f}", rw.cycle, rw.tick,
                 rw.rw_time_s, rw.space);
  }
  out.Ack(Ack(s.tick));
}

void SupervisorStep::OnTelemetry(const TelemetryMsg& t) {
  if (t.robot < 0 || t.robot >= cfg_.robots()) return;
  log_.OnTelemetry(
      TelemetryEntry{t.robot, t.cycle, t.colours, t.thresholds, t.spikes, t.retrieved});
}

bool SupervisorStep::TelemetryComplete() const {
  for (int r = 0; r < cfg_.robots(); ++r) {
    if (alive_[r] && log_.telemetry_cycle(r) < sequencer_.cycles_completed()) return false;
  }
  return true;
}

void SupervisorStep::Abort(const std::string& reason, double wall_s) {
  log_.Finish(reason, ticks(), last_sim_time_, wall_s);
}

int SupervisorStep::Finish(double wall_s) {
  log_.Finish(sequencer_.end_reason(), ticks(), last_sim_time_, wall_s);
  spdlog::info("{}: {} Rw cycles in {} ticks, {:.1f} s simulated, {:.2f} s wall, {:.0f} ticks/s",
               sequencer_.end_reason(), sequencer_.cycles_completed(), ticks(), last_sim_time_,
               wall_s, ticks() / std::max(1e-9, wall_s));
  const bool stable =
      sequencer_.end_reason() == metrics::RunStatusReason(metrics::RunStatus::kStable);
  if (stable) {
    spdlog::info("the solution has held since Rw {} ({} Rw, --until-stable {})",
                 sequencer_.stability().since(), sequencer_.stability().length(),
                 sequencer_.stability().window());
  }
  return stable || sequencer_.cycles_completed() >= cfg_.cycles() ? kExitOk : kExitMaxSimTime;
}

}  // namespace bioforage::supervisor
