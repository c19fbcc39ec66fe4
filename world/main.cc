// world: owns the Bullet world and renders every robot's sensor frame, in lockstep with the
// agents and the supervisor.
//
// Reads:  bioforage_MotorCommand   (every agent's wheel speeds for a tick, or its hello)
//         bioforage_TargetState    (the supervisor's active target; the tick's acknowledgement)
// Writes: bioforage_SensorFrame    (one per robot per tick, in the partition "robot<N>")
//         bioforage_WorldState     (ground truth per tick: poses, travelled distance, liveness)
//         bioforage_TargetContact  (a robot's centre entered the active target)
//
// Tick k: publish the frames and the world state of tick k; wait until every live agent has
// answered tick k and the supervisor has acknowledged it; apply the commands and the active
// target; step one control period. No wall-clock sleep decides the outcome (--realtime only
// paces the ticks), so a run is deterministic for a given config and seed.
#include <bioforage.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "core/config.h"
#include "transport/dds.h"
#include "world/lockstep.h"
#include "process/process.h"
#include "transport/topics.h"
#include "world/camera.h"
#include "world/world_sim.h"

namespace bioforage::world {
namespace {

constexpr char kUsage[] =
    "usage: world [--config FILE] [--domain D] [--realtime] [--camera-png-dir DIR]\n"
    "             [--camera-png-every K] [--log-every K]\n";

struct TargetAck {
  int64_t tick = -2;
  int cycle = 0;
  int active_target = -1;
  bool finished = false;
};

class WorldProcess {
 public:
  WorldProcess(const config::Experiment& cfg, int domain, const Flags& flags)
      : cfg_(cfg),
        sim_(cfg),
        lockstep_(cfg.robots(), cfg.timing().agent_timeout_s()),
        participant_(domain),
        frame_topic_(participant_, &bioforage_msg_SensorFrame_desc, topics::kSensorFrame),
        command_topic_(participant_, &bioforage_msg_MotorCommand_desc, topics::kMotorCommand),
        target_topic_(participant_, &bioforage_msg_TargetState_desc, topics::kTargetState),
        contact_topic_(participant_, &bioforage_msg_TargetContact_desc, topics::kTargetContact),
        state_topic_(participant_, &bioforage_msg_WorldState_desc, topics::kWorldState),
        commands_(participant_, command_topic_, topics::LockstepQos()),
        targets_(participant_, target_topic_, topics::LockstepQos()),
        contacts_(participant_, contact_topic_, topics::EventQos()),
        states_(participant_, state_topic_, topics::LockstepQos()),
        waitset_(participant_),
        realtime_(flags.Has("realtime")),
        camera_dir_(flags.Get("camera-png-dir")),
        camera_every_(flags.GetInt("camera-png-every", 0)),
        log_every_(flags.GetInt("log-every", 2000)) {
    for (int r = 0; r < cfg.robots(); ++r) {
      frames_.push_back(std::make_unique<dds::Writer<bioforage_msg_SensorFrame>>(
          participant_, frame_topic_, topics::SensorFrameQos(r)));
    }
    waitset_.Attach(commands_);
    waitset_.Attach(targets_);
    sensed_.resize(cfg.robots());
    if (!camera_dir_.empty()) std::filesystem::create_directories(camera_dir_);
  }

  int Run() {
    if (!WaitForPeers()) return 1;
    const double start = NowSeconds();
    for (;;) {
      const int64_t tick = sim_.tick();
      PublishTick(tick, /*finished=*/false);
      lockstep_.BeginTick(tick, NowSeconds());
      const int rc = WaitForTick(tick);
      if (rc >= 0) return rc;
      if (ack_.finished) {
        PublishTick(tick, /*finished=*/true);
        std::printf(
            "world: the supervisor reports the run finished at tick %lld (%d Rw); "
            "%.1f ticks/s; %lld commands clamped, %lld samples dropped\n",
            static_cast<long long>(tick), ack_.cycle, tick / std::max(1e-9, NowSeconds() - start),
            clamped_, static_cast<long long>(lockstep_.dropped()));
        // Give the agents a moment to read the final frame before the writers go.
        for (auto& w : frames_) dds_wait_for_acks(w->handle(), DDS_SECS(2));
        return 0;
      }
      ApplyAndStep();
      if (realtime_) {
        const double due =
            start + static_cast<double>(sim_.tick()) * cfg_.physics().control_period_s();
        const double wait = due - NowSeconds();
        if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      }
      if (log_every_ > 0 && tick % log_every_ == 0) {
        std::printf("world: tick %lld, sim %.1f s, cycle %d, %d agents live, %lld dropped\n",
                    static_cast<long long>(tick), sim_.sim_time(), ack_.cycle,
                    lockstep_.live_count(), static_cast<long long>(lockstep_.dropped()));
        std::fflush(stdout);
      }
    }
  }

 private:
  // Waits for the supervisor and the agents before tick 0. Returns false on a fatal timeout.
  bool WaitForPeers() {
    const double start = NowSeconds();
    std::printf("world: %d robots, domain %d; waiting for the supervisor and the agents\n",
                cfg_.robots(), participant_.domain());
    std::fflush(stdout);
    for (;;) {
      if (StopRequested()) return false;
      waitset_.Wait(std::chrono::milliseconds(50));
      DrainCommands();
      DrainTargets();
      const double waited = NowSeconds() - start;
      const bool supervisor = ack_.tick >= -1;
      const bool agents = lockstep_.live_count() == cfg_.robots();
      if (supervisor && (agents || waited >= cfg_.timing().join_wait_s())) {
        std::printf("world: starting with %d of %d agents after %.2f s\n", lockstep_.live_count(),
                    cfg_.robots(), waited);
        std::fflush(stdout);
        sim_.SetActiveTarget(ack_.active_target);
        for (int r = 0; r < cfg_.robots(); ++r) SetAlive(r, lockstep_.live(r));
        return true;
      }
      if (waited >= cfg_.timing().startup_timeout_s()) {
        std::fprintf(stderr, "world: no supervisor on domain %d after %.0f s; exiting\n",
                     participant_.domain(), waited);
        return false;
      }
    }
  }

  // A robot whose agent is gone stops; by default it is also taken out of the arena.
  void SetAlive(int robot, bool alive) {
    sim_.SetEnabled(robot, alive);
    if (cfg_.dead_robot() == config::Experiment::DEAD_ROBOT_REMOVED) {
      sim_.SetPresent(robot, alive);
    }
  }

  // Returns -1 once the tick is complete, or an exit code.
  int WaitForTick(int64_t tick) {
    double last_progress = NowSeconds();
    for (;;) {
      DrainCommands();
      DrainTargets();
      if (lockstep_.Complete()) return -1;
      if (StopRequested()) {
        std::printf("world: stopped by signal %d at tick %lld\n", StopSignal(),
                    static_cast<long long>(tick));
        return 130;
      }
      const double now = NowSeconds();
      for (int r : lockstep_.ExpireSilent(now)) {
        std::printf("world: agent %d silent for %.1f s at tick %lld; its robot stops\n", r,
                    cfg_.timing().agent_timeout_s(), static_cast<long long>(tick));
        std::fflush(stdout);
        SetAlive(r, false);
      }
      if (lockstep_.supervisor_acked()) {
        last_progress = now;
      } else if (now - last_progress > cfg_.timing().peer_timeout_s()) {
        std::fprintf(stderr,
                     "world: the supervisor has not acknowledged tick %lld for %.0f s; it is "
                     "gone, exiting\n",
                     static_cast<long long>(tick), now - last_progress);
        return 1;
      }
      if (lockstep_.Complete()) return -1;
      waitset_.Wait(std::chrono::milliseconds(100));
    }
  }

  void DrainCommands() {
    commands_.TakeAll([&](const bioforage_msg_MotorCommand* c, const dds_sample_info_t& info) {
      const int robot = c != nullptr ? c->robot_id : -1;
      if (c == nullptr) {
        // No valid data: the instance was disposed or lost its writer (agent gone).
        if (info.instance_state != DDS_IST_ALIVE) {
          bioforage_msg_MotorCommand key{};
          if (dds_instance_get_key(commands_.handle(), info.instance_handle, &key) ==
                  DDS_RETCODE_OK &&
              lockstep_.OnAgentGone(key.robot_id, info.publication_handle)) {
            std::printf(
                "world: agent %d is gone (DDS: %s) at tick %lld; its robot stops\n", key.robot_id,
                info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? "disposed" : "no writers",
                static_cast<long long>(lockstep_.tick()));
            std::fflush(stdout);
            SetAlive(key.robot_id, false);
          }
        }
        return;
      }
      const auto result = lockstep_.OnCommand(robot, c->tick, info.publication_handle,
                                              WheelSpeeds{c->left_mps, c->right_mps}, NowSeconds());
      switch (result) {
        case Lockstep::CommandResult::kJoined:
          std::printf("world: agent %d joined at tick %lld\n", robot,
                      static_cast<long long>(lockstep_.tick()));
          std::fflush(stdout);
          SetAlive(robot, true);
          break;
        case Lockstep::CommandResult::kAccepted:
        case Lockstep::CommandResult::kHello:
          break;
        default:
          if (++warnings_ <= 50) {
            std::printf("world: dropped a command from robot %d for tick %lld at tick %lld: %s\n",
                        robot, static_cast<long long>(c->tick),
                        static_cast<long long>(lockstep_.tick()), ToString(result));
            std::fflush(stdout);
          }
      }
    });
  }

  void DrainTargets() {
    targets_.TakeAll([&](const bioforage_msg_TargetState* t, const dds_sample_info_t&) {
      if (t == nullptr || t->tick < ack_.tick) return;
      ack_.tick = t->tick;
      ack_.cycle = t->cycle;
      ack_.finished = t->finished;
      if (t->active_target >= -1 && t->active_target < cfg_.target_size()) {
        ack_.active_target = t->active_target;
      }
      lockstep_.OnSupervisorAck(t->tick);
    });
  }

  void PublishTick(int64_t tick, bool finished) {
    // A robot whose agent is gone is only an obstacle: it retrieves nothing.
    std::vector<int> on_target;
    for (int r : sim_.RobotsOnActiveTarget()) {
      if (lockstep_.live(r)) on_target.push_back(r);
    }
    for (int r = 0; r < cfg_.robots(); ++r) {
      SensorData& s = sensed_[r];
      sim_.Sense(r, &s);
      bioforage_msg_SensorFrame f{};
      f.robot_id = r;
      f.tick = tick;
      f.sim_time = sim_.sim_time();
      f.cycle = ack_.cycle;
      f.finished = finished;
      f.width = static_cast<uint16_t>(s.width);
      f.height = static_cast<uint16_t>(s.height);
      dds::Borrow(&f.image, s.rgb);
      for (int i = 0; i < 3; ++i) {
        f.range_m[i] = s.range_m[i];
        f.contact[i] = s.contact[i];
      }
      f.ground_colour = static_cast<int16_t>(s.ground_colour);
      frames_[r]->Write(f);
      if (camera_every_ > 0 && tick % camera_every_ == 0 && !camera_dir_.empty()) {
        SaveCameraPng(s, camera_dir_ + "/robot" + std::to_string(r) + "-tick" +
                             std::to_string(tick) + ".png");
      }
    }
    if (finished) return;
    bioforage_msg_WorldState ws{};
    ws.tick = tick;
    ws.sim_time = sim_.sim_time();
    ws.active_target = sim_.active_target();
    std::vector<bioforage_msg_RobotState> robots(cfg_.robots());
    for (int r = 0; r < cfg_.robots(); ++r) {
      const Pose2 p = sim_.pose(r);
      robots[r].robot_id = r;
      robots[r].pose = {p.x, p.y, p.theta};
      robots[r].travelled_m = sim_.travelled(r);
      robots[r].alive = lockstep_.live(r);
    }
    std::vector<int32_t> on(on_target.begin(), on_target.end());
    dds::Borrow(&ws.robots, robots);
    dds::Borrow(&ws.on_target, on);
    states_.Write(ws);
    for (int r : on_target) {
      bioforage_msg_TargetContact c{};
      c.tick = tick;
      c.robot_id = r;
      c.target = sim_.active_target();
      c.colour = static_cast<int16_t>(
          sim_.active_target() >= 0 ? cfg_.target(sim_.active_target()).colour() : 0);
      c.cycle = ack_.cycle;
      contacts_.Write(c);
    }
  }

  void ApplyAndStep() {
    for (int r = 0; r < cfg_.robots(); ++r) {
      if (lockstep_.live(r) && lockstep_.answered(r)) {
        if (!sim_.SetCommand(r, lockstep_.command(r)) && ++clamped_ <= 5) {
          std::printf(
              "world: clamped robot %d's command (%.3f, %.3f) to the top speed at tick "
              "%lld%s\n",
              r, lockstep_.command(r).left, lockstep_.command(r).right,
              static_cast<long long>(sim_.tick()),
              clamped_ == 5 ? " (further clamps are only counted)" : "");
        }
      } else {
        sim_.SetCommand(r, WheelSpeeds{});
      }
    }
    sim_.SetActiveTarget(ack_.active_target);
    sim_.Step();
  }

  const config::Experiment& cfg_;
  WorldSim sim_;
  Lockstep lockstep_;
  dds::Participant participant_;
  dds::Topic<bioforage_msg_SensorFrame> frame_topic_;
  dds::Topic<bioforage_msg_MotorCommand> command_topic_;
  dds::Topic<bioforage_msg_TargetState> target_topic_;
  dds::Topic<bioforage_msg_TargetContact> contact_topic_;
  dds::Topic<bioforage_msg_WorldState> state_topic_;
  std::vector<std::unique_ptr<dds::Writer<bioforage_msg_SensorFrame>>> frames_;
  dds::Reader<bioforage_msg_MotorCommand> commands_;
  dds::Reader<bioforage_msg_TargetState> targets_;
  dds::Writer<bioforage_msg_TargetContact> contacts_;
  dds::Writer<bioforage_msg_WorldState> states_;
  dds::WaitSet waitset_;
  TargetAck ack_;
  std::vector<SensorData> sensed_;
  bool realtime_;
  std::string camera_dir_;
  long long camera_every_;
  long long log_every_;
  int warnings_ = 0;
  long long clamped_ = 0;
};

int Main(int argc, char** argv) {
  InstallStopHandlers();
  return GuardedMain("world", kUsage, [&] {
    const Flags flags(argc, argv,
                      {"config", "domain", "camera-png-dir", "camera-png-every", "log-every"},
                      {"realtime"});
    const config::Experiment cfg =
        flags.Has("config") ? LoadExperiment(flags.Get("config")) : DefaultExperiment();
    const int domain = DomainFlag(flags);
    WorldProcess world(cfg, domain, flags);
    return world.Run();
  });
}

}  // namespace
}  // namespace bioforage::world

int main(int argc, char** argv) { return bioforage::world::Main(argc, argv); }
