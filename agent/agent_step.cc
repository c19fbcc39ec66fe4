#include "agent/agent_step.h"

#include <fmt/format.h>

#include "agent/calibration.h"

namespace bioforage::agent {

AgentStep::AgentStep(const config::Experiment& config, int robot_id,
                     const ForagingParams& calibrated)
    : AgentStep(robot_id, MakeBuiltInController(config, robot_id, calibrated)) {}

AgentStep::AgentStep(const config::Experiment& config, int robot_id)
    : AgentStep(config, robot_id, CalibratedParamsOf(config)) {}

AgentStep::AgentStep(int robot_id, std::unique_ptr<Controller> controller)
    : id_(robot_id), controller_(std::move(controller)) {}

void AgentStep::OnReward(const RewardMsg& reward) {
  if (reward.cycle > learned_cycle_) pending_rewards_[reward.cycle] = reward.tick;
}

bool AgentStep::Accepts(const SensorFrameMsg& f) const {
  if (f.robot != id_) return false;
  return f.data.tick > last_tick_ || (f.data.tick == last_tick_ && f.finished);
}

void AgentStep::OnFrame(const SensorFrameMsg& frame) {
  rejoin_ = Rejoin{};
  frame_ = frame;
  if (seen_frame_) {
    if (last_tick_ >= 0 && frame.data.tick > last_tick_ + 1) Resync();
    return;
  }
  // A naive or restarted agent does not learn from rewards it did not live through.
  learned_cycle_ = frame.cycle;
  seen_frame_ = true;
  notes_.Info(fmt::format("first frame at tick {} (cycle {})", frame.data.tick, frame.cycle));
}

std::optional<TelemetryMsg> AgentStep::LearnNext() {
  if (CaughtUp()) return std::nullopt;
  auto it = pending_rewards_.find(learned_cycle_ + 1);
  if (it == pending_rewards_.end()) return std::nullopt;
  const int64_t tick = it->second;
  pending_rewards_.erase(it);
  ++learned_cycle_;
  // Telemetry holds what the cycle's STM was, then the thresholds after learning.
  const Telemetry before = controller_->telemetry();
  controller_->OnReward(learned_cycle_);
  const Telemetry after = controller_->telemetry();
  return TelemetryMsg{id_,           learned_cycle_,  tick, after.colours, after.thresholds,
                      before.spikes, before.retrieved};
}

void AgentStep::Resync() {
  rejoin_.gap_ticks = frame_.data.tick - last_tick_ - 1;
  rejoin_.last_answered = last_tick_;
  rejoin_.skipped_from = learned_cycle_ + 1;
  rejoin_.skipped_to = frame_.cycle;
  if (frame_.cycle > learned_cycle_) learned_cycle_ = frame_.cycle;
  pending_rewards_.erase(pending_rewards_.begin(), pending_rewards_.upper_bound(learned_cycle_));
}

MotorCommandMsg AgentStep::Act() {
  last_tick_ = frame_.data.tick;
  return MotorCommandMsg{id_, frame_.data.tick, controller_->Step(frame_.data)};
}

}  // namespace bioforage::agent
