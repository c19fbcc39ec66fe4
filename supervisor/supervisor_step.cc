#include "supervisor/supervisor_step.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/colours.h"
#include "core/exit_codes.h"
#include "core/util/atomic_file.h"

namespace bioforage::supervisor {

SupervisorStep::SupervisorStep(const config::Experiment& config, const std::string& out_dir,
                               int domain, bool resume)
    : cfg_(config),
      sequencer_(config),
      log_(out_dir, config, domain, RunLogOptions(),
           resume ? RunLog::Open::kResume : RunLog::Open::kCreate),
      out_dir_(out_dir),
      alive_(config.robots()),
      thresholds_(config.robots()),
      thresholds_cycle_(config.robots(), -1),
      resumed_(resume) {
  if (!resume) return;
  const RunLogResume& from = log_.resume();
  sequencer_.Resume(from.cycles, from.open_retrievals);
  last_tick_ = from.last_tick > 0 ? from.last_tick : -1;
  if (!from.cycles.empty()) last_rw_sim_time_ = from.cycles.back().sim_time;
  for (int r = 0; r < cfg_.robots(); ++r) alive_[r] = from.last_robots[r].alive;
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
                        finished()};
}

bool SupervisorStep::Accepts(const WorldStateMsg& s) const {
  if ((resumed_ || woke_) && s.tick == last_tick_) return true;
  return s.tick > last_tick_ && !finished();
}

void SupervisorStep::OnWorldLost(double silent_s) {
  char detail[160];
  std::snprintf(detail, sizeof detail,
                "no world state for %.1f s (peer_timeout_s %.1f); waiting up to %.0f s more",
                silent_s, cfg_.timing().peer_timeout_s(), cfg_.timing().lost_wait_s());
  log_.OnFault("lost", "world", sequencer_.cycles_completed(), last_tick_, detail);
  spdlog::warn("the world is lost: {}", detail);
}

void SupervisorStep::OnWorldBack(double silent_s) {
  char detail[96];
  std::snprintf(detail, sizeof detail, "a world state again after %.1f s", silent_s);
  log_.OnFault("rejoined", "world", sequencer_.cycles_completed(), last_tick_, detail);
  spdlog::warn("the world is back: {}", detail);
}

void SupervisorStep::OnAsleep(double slept_s) {
  if (slept_s <= cfg_.timing().peer_timeout_s()) {
    spdlog::info("the supervisor was asleep for {:.1f} s; within peer_timeout_s", slept_s);
    return;
  }
  woke_ = true;
  char detail[160];
  std::snprintf(detail, sizeof detail,
                "the supervisor was asleep for %.1f s (peer_timeout_s %.1f) after tick %lld",
                slept_s, cfg_.timing().peer_timeout_s(), static_cast<long long>(last_tick_));
  log_.OnFault("lost", "supervisor", sequencer_.cycles_completed(), last_tick_, detail);
  log_.OnFault("rejoined", "supervisor", sequencer_.cycles_completed(), last_tick_,
               "continued; it acknowledges the world's current tick");
  spdlog::warn("{}; the world had lost it, it rejoins", detail);
}

void SupervisorStep::OnWorldTick(const WorldStateMsg& s, Outputs& out) {
  if (s.tick == last_tick_) {  // resumed or woken: recorded before, perhaps never acknowledged
    out.Ack(Ack(s.tick));
    return;
  }
  if (last_tick_ >= 0 && s.tick != last_tick_ + 1) {
    spdlog::info("world tick jumped from {} to {}", last_tick_, s.tick);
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
      log_.OnLiveness(s.tick, r.robot, r.alive);
    }
  }
  const int active_before = sequencer_.active_target();
  const Sequencer::Result result = sequencer_.Step(s.tick, s.sim_time, s.on_target, travelled_);
  log_.OnTick(s.tick, s.sim_time, active_before, sequencer_.cycles_completed(), robots_,
              result.retrieval.has_value());
  if (result.retrieval) log_.OnRetrieval(*result.retrieval);
  if (result.rw) {
    const RwEvent& rw = *result.rw;
    log_.OnRw(rw);
    out.Reward(RewardMsg{rw.cycle, rw.tick, rw.sim_time, rw.rw_time_s});
    spdlog::info("Rw {} at tick {} ({:.1f} s after the last), space {:.2f}", rw.cycle, rw.tick,
                 rw.rw_time_s, rw.space);
    last_rw_sim_time_ = rw.sim_time;
  }
  CheckStall(s);
  out.Ack(Ack(s.tick));
}

void SupervisorStep::CheckStall(const WorldStateMsg& s) {
  const double limit = cfg_.stall_time_s();
  if (limit <= 0 || sequencer_.finished() || s.sim_time - last_rw_sim_time_ < limit) return;
  stalled_ = true;
  spdlog::warn("{}", StallReason());
}

std::vector<int> SupervisorStep::UnattractedColours() const {
  std::vector<int> out;
  const double i_ina = cfg_.brain().i_ina();
  for (int c = 0; c < cfg_.target_size(); ++c) {
    bool attracted = false;
    for (int r = 0; r < cfg_.robots() && !attracted; ++r) {
      if (!alive_[r]) continue;
      const std::vector<float>& v = thresholds_[r];
      const double vth = c < static_cast<int>(v.size()) ? v[c] : cfg_.brain().vth_initial();
      attracted = vth >= i_ina;
    }
    if (!attracted) out.push_back(cfg_.target(c).colour());
  }
  return out;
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
  if (t.robot < 0 || t.robot >= cfg_.robots()) return;
  if (t.cycle >= thresholds_cycle_[t.robot] && t.colours.size() == t.thresholds.size()) {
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
  if (stalled_) return FinishStalled(wall_s);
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

int SupervisorStep::FinishStalled(double wall_s) {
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
  try {
    WriteFileAtomically((std::filesystem::path(out_dir_) / "stall.json").string(),
                        stall.dump(2) + "\n");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
  log_.Finish(metrics::RunStatus::kStalled, ticks(), last_sim_time_, wall_s);
  spdlog::warn("{}; {} Rw cycles of {} in {} ticks, {:.1f} s simulated", StallReason(),
               sequencer_.cycles_completed(), cfg_.cycles(), ticks(), last_sim_time_);
  return kExitStalled;
}

}  // namespace bioforage::supervisor
