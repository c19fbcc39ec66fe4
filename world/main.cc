// world: owns the Bullet world and renders every robot's sensor frame, in lockstep with the
// agents and the supervisor. The rules are in world/world_step.h; this file adapts them to DDS.
//
// Reads:  bioforage_MotorCommand   (every agent's wheel speeds for a tick, or its hello; one
//                                   reader per partition "robot<N>"; the step drops and logs a
//                                   sample for another robot than its partition's)
//         bioforage_TargetState    (the supervisor's active target; the tick's acknowledgement)
// Writes: bioforage_SensorFrame    (one per robot per tick, in the partition "robot<N>")
//         bioforage_WorldState     (ground truth per tick: poses, travelled distance, liveness)
//         bioforage_TargetContact  (a robot's centre entered the active target)
//
// Tick k: publish tick k; wait until the step says it is complete; step. No wall-clock sleep
// decides the outcome (--realtime only paces), so a run is deterministic for a config and seed.
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>

#include "core/util/clock.h"
#include "core/util/stage_stats.h"
#include "process/flags.h"
#include "process/log.h"
#include "process/network_flags.h"
#include "process/security_flags.h"
#include "process/signals.h"
#include "transport/convert.h"
#include "world/camera.h"
#include "world/checkpoint.h"
#include "world/world_step.h"

namespace bioforage::world {
namespace {

struct Options {
  std::string config;
  int domain = 0;
  bool realtime = false;
  std::string camera_dir;
  long long camera_every = 0;
  long long log_every = 2000;
  NetworkFlags net;
  SecureFlags secure;
  std::string stats;  // --stats FILE: stage timings at exit (core/util/stage_stats.h)
  std::string checkpoint;
  bool resume = false;
};

class WorldNode {
 public:
  WorldNode(const config::Experiment& cfg, const Options& opt)
      : cfg_(cfg),
        opt_(opt),
        step_(cfg, NowSeconds()),
        participant_(opt.domain, dds::OnNetwork(opt.net.resolved,
                                                {opt.secure.dir, opt.secure.IdentityOr("world")})),
        commands_(participant_, cfg.robots()),
        targets_(participant_),
        contacts_(participant_),
        states_(participant_),
        waitset_(participant_) {
    for (int r = 0; r < cfg.robots(); ++r) {
      frames_.push_back(
          std::make_unique<topics::Publication<topics::SensorFrameTopic>>(participant_, r));
    }
    commands_.AttachTo(waitset_);
    waitset_.Attach(targets_);
    if (opt.resume) {
      if (std::optional<WorldCheckpoint> cp = LoadCheckpoint(opt.checkpoint)) {
        step_.Resume(*cp);
        spdlog::info("resuming from {} (tick {}, {} Rw)", opt.checkpoint, cp->tick(), cp->cycle());
      } else {
        spdlog::warn("no checkpoint {}; starting afresh", opt.checkpoint);
      }
    }
  }

  int Run() {
    spdlog::info("{} robots, domain {}; waiting for the supervisor and the agents", cfg_.robots(),
                 opt_.domain);
    for (WorldStep::Start s = WorldStep::Start::kWaiting; s != WorldStep::Start::kStarted;) {
      if (StopRequested()) return ExitCodeForSignal(StopSignal());
      waitset_.Wait(std::chrono::milliseconds(50));
      LookAtClock();
      Drain();
      s = step_.TryStart(NowSeconds());
      LogNotes(step_.notes());
      if (s == WorldStep::Start::kNoSupervisor) return kExitFailure;
    }
    const double start = NowSeconds();
    const double first_tick_unix_s = stats::WallNow();
    for (;;) {
      Publish(/*finished=*/false);
      step_.BeginTick(NowSeconds());
      for (WorldStep::Wait w = WorldStep::Wait::kWaiting; w != WorldStep::Wait::kComplete;) {
        LookAtClock();
        Drain();
        if (StopRequested()) {
          spdlog::info("stopped by signal {} at tick {}", StopSignal(), step_.tick());
          return ExitCodeForSignal(StopSignal());
        }
        w = step_.Poll(NowSeconds());
        LogNotes(step_.notes());
        if (w == WorldStep::Wait::kSupervisorGone) return kExitFailure;
        if (w == WorldStep::Wait::kWaiting) {
          const stats::ScopedStage timed(stats::Stage::kWaitDds);
          waitset_.Wait(std::chrono::milliseconds(100));
        }
      }
      const int64_t tick = step_.tick();
      if (step_.finished()) break;
      if (!opt_.checkpoint.empty()) {
        if (std::optional<WorldCheckpoint> cp = step_.CheckpointDue()) {
          SaveCheckpoint(opt_.checkpoint, *cp);
        }
      }
      step_.ApplyAndStep();
      if (opt_.realtime) SleepUntilSimTime(start, step_.sim().sim_time());
      if (opt_.log_every > 0 && tick % opt_.log_every == 0) step_.NoteProgress(tick);
      LogNotes(step_.notes());
    }
    Publish(/*finished=*/true);
    const double loop_s = NowSeconds() - start;
    step_.NoteFinished(loop_s);
    LogNotes(step_.notes());
    const std::string stats_error =
        stats::WriteStageStats(opt_.stats, {{"node", "world"},
                                            {"robots", cfg_.robots()},
                                            {"ticks", step_.tick()},
                                            {"sim_time_s", step_.sim().sim_time()},
                                            {"loop_s", loop_s},
                                            {"first_tick_unix_s", first_tick_unix_s}});
    if (!stats_error.empty()) spdlog::warn("{}", stats_error);
    // Give the agents a moment to read the final frame before the writers go.
    for (auto& w : frames_) w->WaitForAcks(std::chrono::seconds(2));
    return kExitOk;
  }

 private:
  // Stopped and continued (SIGSTOP): the step knows it was the world that slept.
  void LookAtClock() {
    const double now = NowSeconds();
    if (const double slept = clock_.Look(now); slept > 0) step_.OnAsleep(slept, now);
  }

  void Publish(bool finished) {
    step_.Sense();
    if (opt_.camera_every > 0 && step_.tick() % opt_.camera_every == 0) {
      for (const std::string& e : SaveCameraPngs(step_.frames(), opt_.camera_dir, step_.tick())) {
        spdlog::warn("{}", e);
      }
    }
    const stats::ScopedStage timed(stats::Stage::kPublish);
    for (int r = 0; r < cfg_.robots(); ++r) {
      convert::Write(*frames_[r], r, step_.cycle(), finished, step_.frames()[r]);
    }
    if (finished) return;
    step_.State(&state_);
    convert::Write(states_, state_);
    for (const TargetContactMsg& c : step_.Contacts()) convert::Write(contacts_, c);
  }

  void Drain() {
    const stats::ScopedStage timed(stats::Stage::kTake);
    using Command = bioforage_msg_MotorCommand;
    commands_.TakeAll([&](int partition, const Command* c, const dds::SampleInfo& info,
                          const std::optional<Command>& gone) {
      if (c != nullptr) {
        step_.OnCommand(convert::FromSample(*c), info.publication_handle, NowSeconds(), partition);
      }
      if (gone) {  // its writer is gone or disposed it
        step_.OnAgentGone(gone->robot_id, info.publication_handle,
                          info.instance == dds::SampleInfo::Instance::kDisposed, partition,
                          NowSeconds());
      }
    });
    targets_.TakeAll([&](const bioforage_msg_TargetState* t, const dds::SampleInfo&) {
      if (t != nullptr) step_.OnTarget(convert::FromSample(*t));
    });
  }

  const config::Experiment& cfg_;
  const Options& opt_;
  WorldStep step_;
  dds::Participant participant_;
  std::vector<std::unique_ptr<topics::Publication<topics::SensorFrameTopic>>> frames_;
  topics::PerRobotSubscription<topics::MotorCommandTopic> commands_;
  topics::Subscription<topics::TargetStateTopic> targets_;
  topics::Publication<topics::TargetContactTopic> contacts_;
  topics::Publication<topics::WorldStateTopic> states_;
  WorldStateMsg state_;  // kept: written every tick without allocating
  dds::WaitSet waitset_;
  SleepWatch clock_{NowSeconds()};  // after the participant: its start-up is no sleep
};

}  // namespace
}  // namespace bioforage::world

int main(int argc, char** argv) {
  using namespace bioforage;
  flags::App app(
      "world: the Bullet world; renders every robot's sensor frame, in lockstep with the "
      "agents and the supervisor",
      "world");
  CommonFlags common;
  AddCommonFlags(app, "world", &common);
  world::Options opt;
  AddConfigFlag(app, &opt.config);
  AddDomainFlag(app, &opt.domain);
  AddNetworkFlags(app, &opt.net);
  app.add_flag("--realtime", opt.realtime, "Pace the ticks at the simulated rate (wall s = sim s)");
  app.add_option("--camera-png-dir", opt.camera_dir, "Folder for camera PNGs (none if empty)")
      ->type_name("DIR");
  auto ticks = [&](const char* name, long long* value, const char* help) {
    app.add_option(name, *value, help)
        ->type_name("K")
        ->check(flags::NonNegativeNumber)
        ->capture_default_str();
  };
  ticks("--camera-png-every", &opt.camera_every, "Save the camera PNGs every K ticks (0: never)");
  app.add_option("--stats", opt.stats,
                 "Write stage timings as JSON to FILE at exit (none if empty)")
      ->type_name("FILE");
  ticks("--log-every", &opt.log_every, "Log progress every K ticks (0: never)");
  app.add_option("--checkpoint", opt.checkpoint,
                 "Write the world's checkpoint here at the first tick and at each Rw (none if "
                 "empty)")
      ->type_name("FILE");
  app.add_flag("--resume", opt.resume,
               "Go on from the --checkpoint file (a restarted world) at the run's current tick");
  AddSecureFlags(app, &opt.secure);
  return RunApp(app, common, argc, argv, [&] {
    InstallStopHandlers();
    if (opt.resume && opt.checkpoint.empty()) throw UsageError("--resume needs --checkpoint FILE");
    const config::Experiment cfg = LoadConfigOrDefault(opt.config);
    world::WorldNode node(cfg, opt);
    return node.Run();
  });
}
