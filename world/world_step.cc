#include "world/world_step.h"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "world/checkpoint.h"

namespace bioforage::world {

WorldStep::WorldStep(const config::Experiment& config, double now_s)
    : cfg_(config),
      sim_(config),
      lockstep_(config.robots(), config.timing().agent_timeout_s()),
      supervisor_(config.timing().startup_timeout_s(), config.timing().peer_timeout_s(), now_s,
                  config.timing().lost_wait_s()),
      start_s_(now_s),
      frames_(config.robots()),
      left_at_(config.robots(), -1) {
  ack_.tick = -2;  // nothing from the supervisor yet
}

void WorldStep::SetAlive(int robot, bool alive) {
  sim_.SetEnabled(robot, alive);
  if (cfg_.dead_robot() == config::Experiment::DEAD_ROBOT_REMOVED) sim_.SetPresent(robot, alive);
}

void WorldStep::OnCommand(const MotorCommandMsg& c, uint64_t writer, double now_s, int partition) {
  const auto result = lockstep_.OnCommand(c.robot, c.tick, writer, c.speeds, now_s, partition);
  switch (result) {
    case Lockstep::CommandResult::kJoined:
      if (left_at_[c.robot] >= 0) {
        notes_.Info(fmt::format(
            "agent {} joined at tick {}: back after {} ticks away (since tick {}); its robot "
            "moves",
            c.robot, lockstep_.tick(), lockstep_.tick() - left_at_[c.robot], left_at_[c.robot]));
      } else {
        notes_.Info(fmt::format("agent {} joined at tick {}", c.robot, lockstep_.tick()));
      }
      SetAlive(c.robot, true);
      break;
    case Lockstep::CommandResult::kAccepted:
    case Lockstep::CommandResult::kHello:
      break;
    default:
      if (++warnings_ <= 50) {
        notes_.Info(fmt::format("dropped a command from robot {} for tick {} at tick {}: {}{}",
                                c.robot, c.tick, lockstep_.tick(), ToString(result),
                                result == Lockstep::CommandResult::kWrongPartition
                                    ? " (robot" + std::to_string(partition) + ")"
                                    : ""));
      }
  }
}

void WorldStep::OnAgentGone(int robot, uint64_t writer, bool disposed, int partition,
                            double now_s) {
  if (now_s < grace_until_) {
    if (lockstep_.live(robot)) {
      notes_.Info(
          fmt::format("agent {}: DDS says its writer is gone, but the world was the one asleep; "
                      "it stays live (grace until {:.1f} s from now)",
                      robot, grace_until_ - now_s));
    }
    return;
  }
  if (!lockstep_.OnAgentGone(robot, writer, partition)) return;
  notes_.Info(fmt::format("agent {} is gone (DDS: {}) at tick {}; its robot stops", robot,
                          disposed ? "disposed" : "no writers", lockstep_.tick()));
  left_at_[robot] = lockstep_.tick();
  SetAlive(robot, false);
}

void WorldStep::OnAsleep(double slept_s, double now_s) {
  supervisor_.Excuse(slept_s);
  grace_until_ = now_s + kRejoinGraceS;
  lockstep_.RestartWait(grace_until_);
  notes_.Warn(fmt::format(
      "the world was asleep for {:.1f} s (stopped and continued) at tick {}; its peers get {:.0f} "
      "s to find it again before any silence counts",
      slept_s, sim_.tick(), kRejoinGraceS));
}

void WorldStep::HeardSupervisor(double now_s) {
  if (supervisor_.Heard(now_s)) {
    notes_.Warn(fmt::format("the supervisor is back at tick {}; the run goes on", sim_.tick()));
  }
}

void WorldStep::OnTarget(const TargetStateMsg& t) {
  if (t.tick < ack_.tick) return;
  ack_.tick = t.tick;
  ack_.cycle = t.cycle;
  ack_.finished = t.finished;
  if (t.active_target >= -1 && t.active_target < cfg_.target_size()) {
    ack_.active_target = t.active_target;
  }
  supervisor_up_ = true;
  lockstep_.OnSupervisorAck(t.tick);
}

void WorldStep::Resume(const WorldCheckpoint& checkpoint) {
  ApplyCheckpoint(checkpoint, &sim_);
  resumed_from_ = checkpoint.tick();
  checkpoint_cycle_ = checkpoint.cycle();
  checkpoint_tick_ = checkpoint.tick();
}

std::optional<WorldCheckpoint> WorldStep::CheckpointDue() {
  const int cycle = std::max(0, ack_.cycle);
  if (cycle <= checkpoint_cycle_ && sim_.tick() - checkpoint_tick_ < kCheckpointEveryTicks) {
    return std::nullopt;
  }
  checkpoint_cycle_ = cycle;
  checkpoint_tick_ = sim_.tick();
  return MakeCheckpoint(sim_, cycle);
}

WorldStep::Start WorldStep::TryStart(double now_s) {
  const double waited = now_s - start_s_;
  const bool agents = lockstep_.live_count() == cfg_.robots();
  const double join_wait =
      resumed_from_ ? cfg_.timing().agent_timeout_s() : cfg_.timing().join_wait_s();
  if (supervisor_up_ && (agents || waited >= join_wait)) {
    if (resumed_from_) {
      // The run's tick goes on: the supervisor has acknowledged ack_.tick already.
      sim_.SetTick(std::max<int64_t>(*resumed_from_, ack_.tick + 1));
      notes_.Info(fmt::format("resumed at tick {} (cycle {}) from the checkpoint of tick {}",
                              sim_.tick(), ack_.cycle, *resumed_from_));
    }
    notes_.Info(fmt::format("starting with {} of {} agents after {:.2f} s", lockstep_.live_count(),
                            cfg_.robots(), waited));
    sim_.SetActiveTarget(ack_.active_target);
    for (int r = 0; r < cfg_.robots(); ++r) SetAlive(r, lockstep_.live(r));
    return Start::kStarted;
  }
  if (!supervisor_.Gone(now_s)) return Start::kWaiting;
  notes_.Error(fmt::format("no supervisor after {:.0f} s; exiting", waited));
  return Start::kNoSupervisor;
}

void WorldStep::Sense() {
  // A robot whose agent is gone is only an obstacle: it retrieves nothing.
  on_target_.clear();
  for (int r : sim_.RobotsOnActiveTarget()) {
    if (lockstep_.live(r)) on_target_.push_back(r);
  }
  // The first of on_target_ (the robot the supervisor credits) is the one whose frame shows the
  // colour under it: WorldSim leaves disabled robots out as lockstep_ leaves dead ones.
  for (int r = 0; r < cfg_.robots(); ++r) sim_.Sense(r, &frames_[r]);
}

WorldStateMsg WorldStep::State() const {
  WorldStateMsg ws;
  State(&ws);
  return ws;
}

void WorldStep::State(WorldStateMsg* out) const {
  out->tick = sim_.tick();
  out->sim_time = sim_.sim_time();
  out->active_target = sim_.active_target();
  out->robots.resize(cfg_.robots());
  for (int r = 0; r < cfg_.robots(); ++r) {
    out->robots[r] = RobotStateMsg{r, sim_.pose(r), sim_.travelled(r), lockstep_.live(r)};
  }
  out->on_target.assign(on_target_.begin(), on_target_.end());
}

std::vector<TargetContactMsg> WorldStep::Contacts() const {
  std::vector<TargetContactMsg> out;
  const int target = sim_.active_target();
  const int colour = target >= 0 ? cfg_.target(target).colour() : 0;
  for (int r : on_target_) out.push_back(TargetContactMsg{sim_.tick(), r, target, colour, cycle()});
  return out;
}

void WorldStep::BeginTick(double now_s) {
  lockstep_.BeginTick(sim_.tick(), std::max(now_s, grace_until_));
  HeardSupervisor(now_s);  // the supervisor's silence counts from the start of each tick
}

WorldStep::Wait WorldStep::Poll(double now_s) {
  if (lockstep_.Complete()) return Wait::kComplete;
  for (int r : lockstep_.ExpireSilent(now_s)) {
    notes_.Info(fmt::format("agent {} silent for {:.1f} s at tick {}; its robot stops", r,
                            cfg_.timing().agent_timeout_s(), sim_.tick()));
    left_at_[r] = sim_.tick();
    SetAlive(r, false);
  }
  if (lockstep_.supervisor_acked()) {
    HeardSupervisor(now_s);
  } else if (supervisor_.Gone(now_s)) {
    notes_.Error(
        fmt::format("the supervisor has not acknowledged tick {} for {:.0f} s; it is gone, exiting",
                    sim_.tick(), supervisor_.silent_s(now_s)));
    return Wait::kSupervisorGone;
  } else if (supervisor_.TakeLost(now_s)) {
    notes_.Warn(fmt::format(
        "the supervisor has not acknowledged tick {} for {:.0f} s; it is lost, waiting up to "
        "{:.0f} s more for it (or a restarted one)",
        sim_.tick(), supervisor_.silent_s(now_s), supervisor_.lost_wait_s()));
  }
  return lockstep_.Complete() ? Wait::kComplete : Wait::kWaiting;
}

void WorldStep::ApplyAndStep() {
  for (int r = 0; r < cfg_.robots(); ++r) {
    if (lockstep_.live(r) && lockstep_.answered(r)) {
      const WheelSpeeds c = lockstep_.command(r);
      if (!sim_.SetCommand(r, c) && ++clamped_ <= 5) {
        notes_.Info(fmt::format(
            "clamped robot {}'s command ({:.3f}, {:.3f}) to the top speed at tick {}{}", r, c.left,
            c.right, sim_.tick(), clamped_ == 5 ? " (further clamps are only counted)" : ""));
      }
    } else {
      sim_.SetCommand(r, WheelSpeeds{});  // a robot that did not answer holds still
    }
  }
  sim_.SetActiveTarget(ack_.active_target);
  sim_.Step();
}

void WorldStep::NoteProgress(int64_t tick) {
  notes_.Info(fmt::format("tick {}, sim {:.1f} s, cycle {}, {} agents live, {} dropped", tick,
                          sim_.sim_time(), cycle(), lockstep_.live_count(), lockstep_.dropped()));
}

void WorldStep::NoteFinished(double wall_s) {
  notes_.Info(fmt::format(
      "the supervisor reports the run finished at tick {} ({} Rw); {:.1f} ticks/s; {} commands "
      "clamped, {} samples dropped",
      sim_.tick(), cycle(), sim_.tick() / std::max(1e-9, wall_s), clamped_, lockstep_.dropped()));
}

}  // namespace bioforage::world
