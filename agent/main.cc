// agent --id N: one robot's brain, an independent process. It knows only its own sensor frames
// and the global reward; it keeps no shared state and never reads another agent's topics. The
// rules (learn every announced Rw before stepping) are in agent/agent_step.h.
//
// Reads:  bioforage_SensorFrame    (its own robot's frames only: partition "robot<N>")
//         bioforage_Reward         (the global Rw)
// Writes: bioforage_MotorCommand   (its wheel speeds for each tick; a hello at start; in its
//                                   robot's partition "robot<N>")
//         bioforage_AgentTelemetry (thresholds and spike counts after each Rw, for observers)
#include <spdlog/spdlog.h>

#include <optional>

#include "agent/agent_step.h"
#include "agent/calibration_file.h"
#include "core/util/clock.h"
#include "core/util/peer_watch.h"
#include "core/util/stage_stats.h"
#include "process/flags.h"
#include "process/log.h"
#include "process/security_flags.h"
#include "process/signals.h"
#include "transport/convert.h"

namespace bioforage::agent {
namespace {

class AgentNode {
 public:
  AgentNode(const config::Experiment& cfg, int id, int domain, std::string state_path,
            std::string stats_path, const SecureFlags& secure)
      : cfg_(cfg),
        step_(cfg, id),
        state_path_(std::move(state_path)),
        stats_path_(std::move(stats_path)),
        participant_(domain, {{secure.dir, secure.IdentityOr(dds::AgentIdentity(id))}}),
        frames_(participant_, id),
        rewards_(participant_),
        commands_(participant_, id),
        telemetry_(participant_),
        waitset_(participant_) {
    waitset_.Attach(frames_);
    waitset_.Attach(rewards_);
    if (!state_path_.empty() && step_.LoadStateFrom(state_path_)) {
      spdlog::info("resumed learned state from {}", state_path_);
    }
    stats::Totals() = {};  // the brain's construction (calibration) is not a tick's cost
  }

  ~AgentNode() {
    stats::WriteStageStats(stats_path_,
                           {{"node", "agent"}, {"id", step_.id()}, {"frames", frames_seen_}});
  }

  int Run() {
    WaitForSupervisor();
    // Hello: the world waits for every agent before tick 0.
    convert::Write(commands_, MotorCommandMsg{step_.id(), -1, WheelSpeeds{}});
    spdlog::info("up on domain {}, waiting for the world", participant_.domain());
    const auto& t = cfg_.timing();
    PeerWatch world(t.startup_timeout_s(), t.peer_timeout_s(), NowSeconds());
    for (;;) {
      if (StopRequested()) {
        spdlog::info("stopped by signal {}", StopSignal());
        SaveState();
        return ExitCodeForSignal(StopSignal());
      }
      {
        const stats::ScopedStage timed(stats::Stage::kWaitDds);
        waitset_.Wait(std::chrono::milliseconds(100));
      }
      std::optional<SensorFrameMsg> frame;
      {
        const stats::ScopedStage timed(stats::Stage::kTake);
        DrainRewards();
        frames_.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds_sample_info_t&) {
          if (f == nullptr) return;
          SensorFrameMsg m = convert::FromSample(*f);
          if (step_.Accepts(m) && (!frame || m.data.tick >= frame->data.tick)) frame = std::move(m);
        });
      }
      if (!frame) {
        if (!world.Gone(NowSeconds())) continue;
        spdlog::error("no sensor frame for {:.0f} s; the world is gone, exiting",
                      world.silent_s(NowSeconds()));
        SaveState();
        return kExitFailure;
      }
      world.Heard(NowSeconds());
      ++frames_seen_;
      step_.OnFrame(*frame);
      if (!CatchUpRewards()) return kExitFailure;
      if (frame->finished) {
        spdlog::info("the run is finished (tick {}, {} Rw)", frame->data.tick,
                     step_.learned_cycle());
        SaveState();
        dds_wait_for_acks(telemetry_.handle(), DDS_SECS(2));
        return kExitOk;
      }
      const MotorCommandMsg command = step_.Act();
      const stats::ScopedStage timed(stats::Stage::kPublish);
      convert::Write(commands_, command);
    }
  }

 private:
  // Says hello only once the supervisor's Rw writer is matched (up to the startup timeout), so
  // the world never starts with an agent that cannot hear the Rw yet: with DDS Security each
  // pair of participants first completes an authentication handshake, which with many
  // participants on a loaded machine can take seconds.
  void WaitForSupervisor() {
    const double start = NowSeconds();
    while (rewards_.MatchedWriters() == 0 && !StopRequested()) {
      if (NowSeconds() - start > cfg_.timing().startup_timeout_s()) {
        spdlog::warn("no Rw writer matched after {:.0f} s; saying hello anyway",
                     NowSeconds() - start);
        return;
      }
      rewards_.Wait(std::chrono::milliseconds(20));
    }
  }

  void DrainRewards() {
    rewards_.TakeAll([&](const bioforage_msg_Reward* r, const dds_sample_info_t&) {
      if (r != nullptr) step_.OnReward(convert::FromSample(*r));
    });
  }

  // Learns every Rw the frame announces, waiting for late ones. False if they never come.
  bool CatchUpRewards() {
    const double timeout = cfg_.timing().peer_timeout_s();
    const PeerWatch supervisor(timeout, timeout, NowSeconds());
    while (!step_.CaughtUp()) {
      DrainRewards();
      if (std::optional<TelemetryMsg> t = step_.LearnNext()) {
        convert::Write(telemetry_, *t);
        SaveState();
        continue;
      }
      if (supervisor.Gone(NowSeconds())) {
        spdlog::error("Rw {} announced but never received; exiting", step_.learned_cycle() + 1);
        return false;
      }
      rewards_.Wait(std::chrono::milliseconds(50));
    }
    return true;
  }

  void SaveState() {
    if (!state_path_.empty()) step_.SaveStateTo(state_path_);
  }

  const config::Experiment& cfg_;
  AgentStep step_;
  std::string state_path_;
  std::string stats_path_;
  long long frames_seen_ = 0;
  dds::Participant participant_;
  topics::Subscription<topics::SensorFrameTopic> frames_;
  topics::Subscription<topics::RewardTopic> rewards_;
  topics::Publication<topics::MotorCommandTopic> commands_;
  topics::Publication<topics::AgentTelemetryTopic> telemetry_;
  dds::WaitSet waitset_;
};

}  // namespace
}  // namespace bioforage::agent

int main(int argc, char** argv) {
  using namespace bioforage;
  CLI::App app("agent: one robot's spiking controller; learns from the global reward Rw", "agent");
  CommonFlags common;
  AddCommonFlags(app, "agent", &common);
  int id = 0, domain = 0;
  std::string config, state, stats_path, calibration;
  app.add_option("--id", id, "The robot this agent drives, 0 .. robots - 1")
      ->required()
      ->type_name("N");
  AddConfigFlag(app, &config);
  AddDomainFlag(app, &domain);
  app.add_option("--state", state,
                 "File of the learned state: resumed from if it exists, saved after each Rw and "
                 "at exit (none if empty)")
      ->type_name("FILE");
  app.add_option("--calibration", calibration,
                 "The network's calibration: read from FILE if it holds one for this config, "
                 "else computed and written there (bioforage run writes it once for all agents)")
      ->type_name("FILE");
  app.add_option("--stats", stats_path,
                 "Write stage timings as JSON to FILE at exit (none if empty)")
      ->type_name("FILE");
  SecureFlags secure;
  AddSecureFlags(app, &secure);
  return RunApp(app, common, argc, argv, [&] {
    InstallStopHandlers();
    const config::Experiment cfg = LoadConfigOrDefault(config);
    if (id < 0 || id >= cfg.robots()) {
      throw UsageError("--id must be in 0.." + std::to_string(cfg.robots() - 1) +
                       " for this config's " + std::to_string(cfg.robots()) + " robots");
    }
    SetupLogging("agent " + std::to_string(id), common.log_level);  // "agent 2: ..."
    agent::SetCalibrationFile(calibration);
    agent::AgentNode node(cfg, id, domain, state, stats_path, secure);
    return node.Run();
  });
}
