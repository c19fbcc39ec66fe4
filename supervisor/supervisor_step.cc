#include "supervisor/supervisor_step.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/colours.h"
#include "core/exit_codes.h"
#include "core/metrics.h"

namespace bioforage::supervisor {

SupervisorStep::SupervisorStep(const config::Experiment& config, Outputs& out,
                               const RunLogResume* resume)
    : cfg_(config),
      out_(out),
      sequencer_(config),
      alive_(config.robots()),
      thresholds_(config.robots()),
      thresholds_cycle_(config.robots(), -1),
      telemetry_cycle_(config.robots(), -1),
      resumed_(resume != nullptr) {
  if (resume != nullptr) Resume(*resume);
}

void SupervisorStep::Resume(const RunLogResume& from) {
  sequencer_.Resume(from.cycles, from.open_retrievals);
  last_tick_ = from.last_tick > 0 ? from.last_tick : -1;
  if (!from.cycles.empty()) last_rw_sim_time_ = from.cycles.back().sim_time;
  for (int r = 0; r < cfg_.robots(); ++r) {
    if (r < static_cast<int>(from.last_robots.size())) alive_[r] = from.last_robots[r].alive;
    if (r < static_cast<int>(from.telemetry_cycles.size())) {
      telemetry_cycle_[r] = from.telemetry_cycles[r];
    }
  }
  const std::string detail =
      fmt::format("resumed from the record at tick {}, {} Rw counted, sequence position {}",
                  last_tick_, sequencer_.cycles_completed(), sequencer_.sequence_pos());
  out_.Fault(
      FaultRecord{"resumed", "supervisor", sequencer_.cycles_completed(), last_tick_, detail});
  notes_.Info(detail);
}

TargetStateMsg SupervisorStep::Ack(int64_t tick) const {
  return TargetStateMsg{tick,
                        sequencer_.cycles_completed(),
                        sequencer_.active_target(),
                        sequencer_.active_colour(),
                        sequencer_.sequence_pos(),
                        finished()};
}

bool SupervisorStep::Accepts(const WorldStateMsg& s) const {
  if ((resumed_ || woke_) && s.tick == last_tick_) return true;
  return s.tick > last_tick_ && !finished();
}

void SupervisorStep::OnWorldLost(double silent_s) {
  const std::string detail = fmt::format(
      "no world state for {:.1f} s (peer_timeout_s {:.1f}); waiting up to {:.0f} s more", silent_s,
      cfg_.timing().peer_timeout_s(), cfg_.timing().lost_wait_s());
  out_.Fault(FaultRecord{"lost", "world", sequencer_.cycles_completed(), last_tick_, detail});
  notes_.Warn("the world is lost: " + detail);
}

void SupervisorStep::OnWorldBack(double silent_s) {
  const std::string detail = fmt::format("a world state again after {:.1f} s", silent_s);
  out_.Fault(FaultRecord{"rejoined", "world", sequencer_.cycles_completed(), last_tick_, detail});
  notes_.Warn("the world is back: " + detail);
}

void SupervisorStep::OnAsleep(double slept_s) {
  if (slept_s <= cfg_.timing().peer_timeout_s()) {
    notes_.Info(
        fmt::format("the supervisor was asleep for {:.1f} s; within peer_timeout_s", slept_s));
    return;
  }
  woke_ = true;
  const std::string detail =
      fmt::format("the supervisor was asleep for {:.1f} s (peer_timeout_s {:.1f}) after tick {}",
                  slept_s, cfg_.timing().peer_timeout_s(), last_tick_);
  const int cycle = sequencer_.cycles_completed();
  out_.Fault(FaultRecord{"lost", "supervisor", cycle, last_tick_, detail});
  out_.Fault(FaultRecord{"rejoined", "supervisor", cycle, last_tick_,
                         "continued; it acknowledges the world's current tick"});
  notes_.Warn(detail + "; the world had lost it, it rejoins");
}

void SupervisorStep::OnWorldTick(const WorldStateMsg& s) {
  if (s.tick == last_tick_) {  // resumed or woken: recorded before, perhaps never acknowledged
    out_.Ack(Ack(s.tick));
    return;
  }
  if (last_tick_ >= 0 && s.tick != last_tick_ + 1) {
    notes_.Info(fmt::format("world tick jumped from {} to {}", last_tick_, s.tick));
  }
  last_tick_ = s.tick;
  last_sim_time_ = s.sim_time;
  // Into kept vectors: no allocation per tick.
  travelled_.assign(cfg_.robots(), 0.0);
  robots_.assign(cfg_.robots(), RobotTick{});
  for (const RobotStateMsg& r : s.robots) {
    if (r.robot < 0 || r.robot >= cfg_.robots()) continue;
    travelled_[r.robot] = r.travelled_m;
    robots_[r.robot] = RobotTick{r.pose, r.travelled_m, r.alive};
    if (alive_[r.robot] != r.alive) {
      alive_[r.robot] = r.alive;
      out_.Liveness(s.tick, r.robot, r.alive);
    }
  }
  const int active_before = sequencer_.active_target();
  const Sequencer::Result result = sequencer_.Step(s.tick, s.sim_time, s.on_target, travelled_);
  out_.Tick(TickRecord{s.tick, s.sim_time, active_before, sequencer_.cycles_completed(), &robots_,
                       result.retrieval.has_value()});
  if (result.retrieval) out_.Retrieval(*result.retrieval);
  if (result.rw) {
    const RwEvent& rw = *result.rw;
    out_.Rw(rw);
    out_.Reward(RewardMsg{rw.cycle, rw.tick, rw.sim_time, rw.rw_time_s});
    notes_.Info(fmt::format("Rw {} at tick {} ({:.1f} s after the last), space {:.2f}", rw.cycle,
                            rw.tick, rw.rw_time_s, rw.space));
    last_rw_sim_time_ = rw.sim_time;
  }
  CheckStall(s);
  out_.Ack(Ack(s.tick));
}

void SupervisorStep::CheckStall(const WorldStateMsg& s) {
  const double limit = cfg_.stall_time_s();
  if (limit <= 0 || sequencer_.finished() || s.sim_time - last_rw_sim_time_ < limit) return;
  stalled_ = true;
  notes_.Warn(StallReason());
}

std::vector<int> SupervisorStep::UnattractedColours() const {
  // Each live robot's thresholds per target (vth_initial before its first telemetry); a dead
  // robot attracts nothing.
  std::vector<int> targets;
  for (const config::Target& t : cfg_.target()) targets.push_back(t.colour());
  std::vector<std::vector<int>> colours(static_cast<size_t>(cfg_.robots()));
  metrics::Thresholds thresholds(colours.size());
  for (size_t r = 0; r < colours.size(); ++r) {
    if (!alive_[r]) continue;
    colours[r] = targets;
    thresholds[r] = thresholds_[r];
    thresholds[r].resize(targets.size(), static_cast<float>(cfg_.brain().vth_initial()));
  }
  return metrics::UnattractedColours(
      targets, metrics::ActiveSets(colours, thresholds, cfg_.brain().i_ina()));
}

std::string SupervisorStep::StallReason() const {
  if (!stalled_) return "";
  std::string why = fmt::format(
      "stalled: no Rw for {:.0f} s of simulated time (stall_time_s) "
      "since Rw {} at {:.1f} s; ",
      last_sim_time_ - last_rw_sim_time_, sequencer_.cycles_completed(), last_rw_sim_time_);
  const std::vector<int> colours = UnattractedColours();
  if (colours.empty()) return why + "every colour still attracts some live robot";
  std::string names;
  for (int c : colours) {
    names += (names.empty() ? "" : ", ") + config::Colour_Name(static_cast<config::Colour>(c)) +
             " (" + Letter(c) + ")";
  }
  return why + "no live robot is attracted to " + names +
         fmt::format(" (every live robot's threshold below I_ina = {:g})", cfg_.brain().i_ina());
}

void SupervisorStep::OnTelemetry(const TelemetryMsg& t) {
  if (t.robot >= 0 && t.robot < cfg_.robots()) {
    telemetry_cycle_[t.robot] = std::max(telemetry_cycle_[t.robot], t.cycle);
  }
  if (t.robot >= 0 && t.robot < cfg_.robots() && t.cycle >= thresholds_cycle_[t.robot] &&
      t.colours.size() == t.thresholds.size()) {
    // Thresholds in the config's target order, whatever order the agent sent its colours in.
    std::vector<float> v(cfg_.target_size(), static_cast<float>(cfg_.brain().vth_initial()));
    for (size_t i = 0; i < t.colours.size(); ++i) {
      for (int c = 0; c < cfg_.target_size(); ++c) {
        if (cfg_.target(c).colour() == t.colours[i]) v[c] = t.thresholds[i];
      }
    }
    thresholds_[t.robot] = v;
    thresholds_cycle_[t.robot] = t.cycle;
  }
  out_.Telemetry(TelemetryEntry{t.robot, t.cycle, t.colours, t.thresholds, t.spikes, t.retrieved});
}

bool SupervisorStep::TelemetryComplete() const {
  for (int r = 0; r < cfg_.robots(); ++r) {
    if (alive_[r] && telemetry_cycle_[r] < sequencer_.cycles_completed()) return false;
  }
  return true;
}

void SupervisorStep::Abort(const std::string& reason, double wall_s) {
  out_.End(RunEnd{reason, ticks(), last_sim_time_, wall_s, ""});
}

int SupervisorStep::Finish(double wall_s) {
  if (stalled_) return FinishStalled(wall_s);
  out_.End(RunEnd{sequencer_.end_reason(), ticks(), last_sim_time_, wall_s, ""});
  notes_.Info(
      fmt::format("{}: {} Rw cycles in {} ticks, {:.1f} s simulated, {:.2f} s wall, {:.0f} ticks/s",
                  sequencer_.end_reason(), sequencer_.cycles_completed(), ticks(), last_sim_time_,
                  wall_s, ticks() / std::max(1e-9, wall_s)));
  const bool stable =
      sequencer_.end_reason() == metrics::RunStatusReason(metrics::RunStatus::kStable);
  if (stable) {
    notes_.Info(fmt::format("the solution has held since Rw {} ({} Rw, --until-stable {})",
                            sequencer_.stability().since(), sequencer_.stability().length(),
                            sequencer_.stability().window()));
  }
  return stable || sequencer_.cycles_completed() >= cfg_.cycles() ? kExitOk : kExitMaxSimTime;
}

std::string SupervisorStep::StallJson() const {
  nlohmann::ordered_json stall;
  stall["reason"] = metrics::RunStatusReason(metrics::RunStatus::kStalled);
  stall["stall_time_s"] = cfg_.stall_time_s();
  stall["last_rw_cycle"] = sequencer_.cycles_completed();
  stall["last_rw_sim_time_s"] = last_rw_sim_time_;
  stall["sim_time_s"] = last_sim_time_;
  nlohmann::ordered_json colours = nlohmann::ordered_json::array();
  for (int c : UnattractedColours()) colours.push_back(std::string(1, Letter(c)));
  stall["unattracted"] = colours;
  nlohmann::ordered_json live = nlohmann::ordered_json::array();
  for (int r = 0; r < cfg_.robots(); ++r) {
    if (alive_[r]) live.push_back(r);
  }
  stall["live_robots"] = live;
  stall["message"] = StallReason();
  return stall.dump(2) + "\n";
}

int SupervisorStep::FinishStalled(double wall_s) {
  out_.End(RunEnd{metrics::RunStatusReason(metrics::RunStatus::kStalled), ticks(), last_sim_time_,
                  wall_s, StallJson()});
  notes_.Warn(fmt::format("{}; {} Rw cycles of {} in {} ticks, {:.1f} s simulated", StallReason(),
                          sequencer_.cycles_completed(), cfg_.cycles(), ticks(), last_sim_time_));
  return kExitStalled;
}

}  // namespace bioforage::supervisor
