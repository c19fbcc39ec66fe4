// supervisor: enforces the target activation sequence, broadcasts the global reward Rw, and
// writes the run's events, record and summary.
//
// Reads:  bioforage_WorldState     (ground truth of each tick: who is on the active target)
//         bioforage_AgentTelemetry (what each agent learned, for the record and summary only)
// Writes: bioforage_TargetState    (the active target for the next tick; the tick's ack)
//         bioforage_Reward         (the global Rw when the sequence is complete)
//
// For each world tick k, in order: the Sequencer decides whether the active target was
// retrieved and whether the sequence is complete (Rw); the Rw is written before the ack of k, and
// the world does not step until it has the ack, so every agent sees the Rw in time.
#include <bioforage.h>

#include <cstdio>
#include <filesystem>

#include "core/config.h"
#include "transport/dds.h"
#include "process/process.h"
#include "transport/topics.h"
#include "supervisor/run_log.h"
#include "supervisor/sequencer.h"

namespace bioforage::supervisor {
namespace {

constexpr char kUsage[] = "usage: supervisor --out DIR [--config FILE] [--domain D]\n";

class SupervisorProcess {
 public:
  SupervisorProcess(const config::Experiment& cfg, int domain, const std::string& out)
      : cfg_(cfg),
        sequencer_(cfg),
        log_(out, cfg, domain),
        participant_(domain),
        state_topic_(participant_, &bioforage_msg_WorldState_desc, topics::kWorldState),
        telemetry_topic_(participant_, &bioforage_msg_AgentTelemetry_desc, topics::kAgentTelemetry),
        target_topic_(participant_, &bioforage_msg_TargetState_desc, topics::kTargetState),
        reward_topic_(participant_, &bioforage_msg_Reward_desc, topics::kReward),
        states_(participant_, state_topic_, topics::LockstepQos()),
        telemetry_(participant_, telemetry_topic_, topics::EventQos()),
        targets_(participant_, target_topic_, topics::LockstepQos()),
        rewards_(participant_, reward_topic_, topics::RewardQos()),
        waitset_(participant_),
        alive_(cfg.robots(), false) {
    waitset_.Attach(states_);
    waitset_.Attach(telemetry_);
  }

  int Run() {
    double start = NowSeconds();  // reset at the first world tick: wall time counts the run
    PublishTarget(-1);            // up: the world may start
    std::printf("supervisor: domain %d, sequence %s, %d cycles; waiting for the world\n",
                participant_.domain(), cfg_.sequence().c_str(), cfg_.cycles());
    std::fflush(stdout);
    double last_state = NowSeconds();
    bool seen_world = false;
    while (!sequencer_.finished()) {
      if (StopRequested()) {
        std::printf("supervisor: stopped by signal %d\n", StopSignal());
        log_.Finish("interrupted", last_tick_ + 1, last_sim_time_, NowSeconds() - start);
        return 130;
      }
      waitset_.Wait(std::chrono::milliseconds(100));
      DrainTelemetry();
      bool progressed = false;
      states_.TakeAll([&](const bioforage_msg_WorldState* s, const dds_sample_info_t&) {
        if (s == nullptr || s->tick <= last_tick_ || sequencer_.finished()) return;
        if (last_tick_ >= 0 && s->tick != last_tick_ + 1) {
          std::printf("supervisor: world tick jumped from %lld to %lld\n",
                      static_cast<long long>(last_tick_), static_cast<long long>(s->tick));
        }
        OnWorldTick(*s);
        progressed = true;
      });
      const double now = NowSeconds();
      if (progressed) {
        if (!seen_world) start = now;
        last_state = now;
        seen_world = true;
        continue;
      }
      const double limit =
          seen_world ? cfg_.timing().peer_timeout_s() : cfg_.timing().startup_timeout_s();
      if (now - last_state > limit) {
        std::fprintf(stderr, "supervisor: no world state for %.0f s; the world is gone, exiting\n",
                     now - last_state);
        log_.Finish("world gone", last_tick_ + 1, last_sim_time_, now - start);
        return 1;
      }
    }
    // The final ack (finished) is out. Collect the telemetry of the last Rw from the live agents.
    const double wait_start = NowSeconds();
    while (NowSeconds() - wait_start < 3.0 && !TelemetryComplete()) {
      waitset_.Wait(std::chrono::milliseconds(50));
      DrainTelemetry();
    }
    const double wall = NowSeconds() - start;
    log_.Finish(sequencer_.end_reason(), last_tick_ + 1, last_sim_time_, wall);
    std::printf(
        "supervisor: %s: %d Rw cycles in %lld ticks, %.1f s simulated, %.2f s wall, "
        "%.0f ticks/s\n",
        sequencer_.end_reason().c_str(), sequencer_.cycles_completed(),
        static_cast<long long>(last_tick_ + 1), last_sim_time_, wall,
        (last_tick_ + 1) / std::max(1e-9, wall));
    // Exit 3: stopped by max_sim_time_s before the requested cycles were done.
    return sequencer_.cycles_completed() >= cfg_.cycles() ? 0 : 3;
  }

 private:
  void OnWorldTick(const bioforage_msg_WorldState& s) {
    last_tick_ = s.tick;
    last_sim_time_ = s.sim_time;
    std::vector<int> on_target(s.on_target._buffer, s.on_target._buffer + s.on_target._length);
    std::vector<double> travelled(cfg_.robots(), 0.0);
    std::vector<RobotTick> robots(cfg_.robots());
    for (uint32_t i = 0; i < s.robots._length; ++i) {
      const bioforage_msg_RobotState& r = s.robots._buffer[i];
      if (r.robot_id < 0 || r.robot_id >= cfg_.robots()) continue;
      travelled[r.robot_id] = r.travelled_m;
      robots[r.robot_id] = RobotTick{{r.pose.x, r.pose.y, r.pose.theta}, r.travelled_m, r.alive};
      if (alive_[r.robot_id] != r.alive) {
        alive_[r.robot_id] = r.alive;
        log_.OnLiveness(s.tick, r.robot_id, r.alive);
      }
    }
    const int active_before = sequencer_.active_target();
    const Sequencer::Result result = sequencer_.Step(s.tick, s.sim_time, on_target, travelled);
    log_.OnTick(s.tick, s.sim_time, active_before, sequencer_.cycles_completed(), robots,
                result.retrieval.has_value());
    if (result.retrieval) log_.OnRetrieval(*result.retrieval);
    if (result.rw) {
      log_.OnRw(*result.rw);
      bioforage_msg_Reward rw{};
      rw.cycle = result.rw->cycle;
      rw.tick = result.rw->tick;
      rw.sim_time = result.rw->sim_time;
      rw.rw_time = result.rw->rw_time_s;
      rewards_.Write(rw);
      std::printf("supervisor: Rw %d at tick %lld (%.1f s after the last), space %.2f\n", rw.cycle,
                  static_cast<long long>(rw.tick), rw.rw_time, result.rw->space);
      std::fflush(stdout);
    }
    PublishTarget(s.tick);
  }

  void PublishTarget(int64_t tick) {
    bioforage_msg_TargetState t{};
    t.tick = tick;
    t.cycle = sequencer_.cycles_completed();
    t.active_target = sequencer_.active_target();
    t.active_colour = static_cast<int16_t>(sequencer_.active_colour());
    t.sequence_pos = sequencer_.sequence_pos();
    t.finished = sequencer_.finished();
    targets_.Write(t);
  }

  void DrainTelemetry() {
    telemetry_.TakeAll([&](const bioforage_msg_AgentTelemetry* t, const dds_sample_info_t&) {
      if (t == nullptr || t->robot_id < 0 || t->robot_id >= cfg_.robots()) return;
      TelemetryEntry e;
      e.robot = t->robot_id;
      e.cycle = t->cycle;
      e.colours.assign(t->colours._buffer, t->colours._buffer + t->colours._length);
      e.thresholds.assign(t->thresholds._buffer, t->thresholds._buffer + t->thresholds._length);
      e.spikes.assign(t->spikes._buffer, t->spikes._buffer + t->spikes._length);
      e.retrieved.assign(t->retrieved._buffer, t->retrieved._buffer + t->retrieved._length);
      log_.OnTelemetry(e);
    });
  }

  bool TelemetryComplete() const {
    for (int r = 0; r < cfg_.robots(); ++r) {
      if (alive_[r] && log_.telemetry_cycle(r) < sequencer_.cycles_completed()) return false;
    }
    return true;
  }

  const config::Experiment& cfg_;
  Sequencer sequencer_;
  RunLog log_;
  dds::Participant participant_;
  dds::Topic<bioforage_msg_WorldState> state_topic_;
  dds::Topic<bioforage_msg_AgentTelemetry> telemetry_topic_;
  dds::Topic<bioforage_msg_TargetState> target_topic_;
  dds::Topic<bioforage_msg_Reward> reward_topic_;
  dds::Reader<bioforage_msg_WorldState> states_;
  dds::Reader<bioforage_msg_AgentTelemetry> telemetry_;
  dds::Writer<bioforage_msg_TargetState> targets_;
  dds::Writer<bioforage_msg_Reward> rewards_;
  dds::WaitSet waitset_;
  std::vector<bool> alive_;
  int64_t last_tick_ = -1;
  double last_sim_time_ = 0.0;
};

int Main(int argc, char** argv) {
  InstallStopHandlers();
  return GuardedMain("supervisor", kUsage, [&] {
    const Flags flags(argc, argv, {"config", "domain", "out"}, {});
    if (!flags.Has("out")) throw UsageError("--out DIR is required");
    const config::Experiment cfg =
        flags.Has("config") ? LoadExperiment(flags.Get("config")) : DefaultExperiment();
    const int domain = DomainFlag(flags);
    SupervisorProcess supervisor(cfg, domain, flags.Get("out"));
    return supervisor.Run();
  });
}

}  // namespace
}  // namespace bioforage::supervisor

int main(int argc, char** argv) { return bioforage::supervisor::Main(argc, argv); }
