// The agent node (see agent/node.h): the DDS adapter of one robot's controller.
//
// Reads:  bioforage_SensorFrame    (its own robot's frames only: partition "robot<N>")
//         bioforage_Reward         (the global Rw)
// Writes: bioforage_MotorCommand   (its wheel speeds for each tick; a hello at start; in its
//                                   robot's partition "robot<N>")
//         bioforage_AgentTelemetry (thresholds and spike counts after each Rw, for observers)
#include "agent/node.h"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <iterator>
#include <optional>

#include "agent/agent_claim.h"
#include "agent/agent_step.h"
#include "agent/calibration_file.h"
#include "agent/state_file.h"
#include "core/util/clock.h"
#include "core/util/peer_watch.h"
#include "core/util/stage_stats.h"
#include "process/flags.h"
#include "process/log.h"
#include "process/network_flags.h"
#include "process/security_flags.h"
#include "process/signals.h"
#include "transport/convert.h"
#include "transport/participant_directory.h"

namespace bioforage::agent {
namespace {

class AgentNode {
 public:
  AgentNode(const config::Experiment& cfg, int id, int domain, std::string state_path,
            const std::string& calibration, const NetworkFlags& net, std::string stats_path,
            const SecureFlags& secure, const ControllerFactory& factory)
      : cfg_(cfg),
        net_(net),
        step_(id, factory(cfg, id, CalibratedParamsFromFile(cfg, calibration))),
        state_path_(std::move(state_path)),
        stats_path_(std::move(stats_path)),
        // Past the DDS lease (3 s), so a killed agent's restart is not refused.
        claim_(MyClaim(id), cfg.timing().agent_timeout_s() + 3.0),
        participant_(domain, Options(net, claim_.mine(),
                                     {secure.dir, secure.IdentityOr(dds::AgentIdentity(id))})),
        directory_(participant_),
        frames_(participant_, id),
        rewards_(participant_),
        commands_(participant_, id),
        telemetry_(participant_),
        waitset_(participant_) {
    waitset_.Attach(frames_);
    waitset_.Attach(rewards_);
    if (!state_path_.empty() && LoadStateFile(step_, state_path_)) {
      spdlog::info("resumed learned state from {}", state_path_);
    }
    stats::Totals() = {};  // the brain's construction (calibration) is not a tick's cost
  }

  ~AgentNode() {
    const std::string e = stats::WriteStageStats(
        stats_path_, {{"node", "agent"}, {"id", step_.id()}, {"frames", frames_seen_}});
    if (!e.empty()) spdlog::warn("{}", e);
  }

  int Run() {
    spdlog::info("up on domain {}, waiting for the world", participant_.domain());
    if (const int refused = WaitForSupervisor(); refused >= 0) return refused;
    // Hello: the world waits for every agent before tick 0.
    convert::Write(commands_, MotorCommandMsg{step_.id(), -1, WheelSpeeds{}});
    const auto& t = cfg_.timing();
    PeerWatch world(t.startup_timeout_s(), t.peer_timeout_s(), NowSeconds(), t.lost_wait_s());
    SleepWatch clock(NowSeconds());
    WaitingNotice waiting("world", participant_.domain(), net_);
    bool unanswered = false;  // a frame has come that is not answered yet
    double rw_wait_since = 0;
    for (;;) {
      if (StopRequested()) {
        spdlog::info("stopped by signal {}", StopSignal());
        SaveState();
        return ExitCodeForSignal(StopSignal());
      }
      {
        const stats::ScopedStage timed(stats::Stage::kWaitDds);
        waitset_.Wait(std::chrono::milliseconds(unanswered ? 50 : 100));
      }
      bool frame = false;
      {
        const stats::ScopedStage timed(stats::Stage::kTake);
        DrainRewards();
        frame = TakeNewestFrame();
      }
      const double now = NowSeconds();
      const double slept = clock.Look(now);
      world.Excuse(slept);  // its own sleep is not the world's silence
      rw_wait_since += slept;
      if (const int refused = CheckClaim(now, false); refused >= 0) return refused;
      if (frame) {
        if (world.Heard(now)) spdlog::warn("the world is back (tick {})", frame_.data.tick);
        ++frames_seen_;
        step_.OnFrame(frame_);
        LogNotes(step_.notes());
        if (step_.rejoined()) LogRejoin();
        unanswered = true;
        rw_wait_since = now;
      } else if (!unanswered) {
        if (!world.heard()) waiting.Poll(now);
        if (world.TakeLost(now)) {
          spdlog::warn(
              "no sensor frame for {:.0f} s; the world is lost, waiting up to {:.0f} s more",
              world.silent_s(now), t.lost_wait_s());
        }
        if (!world.Gone(now)) continue;
        SaveState();
        if (!world.heard()) {
          return NeverHeard("world", participant_.domain(), net_, world.silent_s(now));
        }
        spdlog::error("no sensor frame for {:.0f} s; the world is gone, exiting",
                      world.silent_s(now));
        return kExitFailure;
      }
      LearnArrived();
      if (!step_.CaughtUp()) {
        // Waiting for a late Rw; a newer frame (the world went on without this agent) ends it.
        if (now - rw_wait_since <= t.peer_timeout_s() + t.lost_wait_s()) continue;
        spdlog::error("Rw {} announced but never received; exiting", step_.learned_cycle() + 1);
        return kExitFailure;
      }
      if (step_.frame().finished) {
        spdlog::info("the run is finished (tick {}, {} Rw)", step_.frame().data.tick,
                     step_.learned_cycle());
        SaveState();
        telemetry_.WaitForAcks(std::chrono::seconds(2));
        return kExitOk;
      }
      // Before the first answer, look again: another agent with this id is known by now.
      if (const int refused = CheckClaim(now, !answered_once_); refused >= 0) return refused;
      if (claim_verdict_ != ClaimWatch::Verdict::kFree) continue;  // another agent drives it
      answered_once_ = true;
      const MotorCommandMsg command = step_.Act();
      unanswered = false;
      const stats::ScopedStage timed(stats::Stage::kPublish);
      convert::Write(commands_, command);
    }
  }

 private:
  static AgentClaim MyClaim(int id) {
    AgentClaim c;
    c.id = id;
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    c.host = host;
    c.pid = getpid();
    c.since_s =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    return c;
  }

  // Whether process `pid` of this host runs (a zombie, ended but not reaped, does not).
  static bool ProcessRuns(long pid) {
    if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const size_t paren = text.rfind(')');
    return paren == std::string::npos || paren + 2 >= text.size() || text[paren + 2] != 'Z';
  }

  static dds::ParticipantOptions Options(const NetworkFlags& net, const AgentClaim& claim,
                                         dds::SecurityOptions security) {
    dds::ParticipantOptions o = dds::OnNetwork(net.resolved, std::move(security));
    o.user_data = claim.ToText();
    return o;
  }

  // Another agent with this id (agent_claim.h): returns the exit code when this one is refused,
  // else -1. Looks at the directory at most every 0.25 s, or now if `force`.
  int CheckClaim(double now, bool force) {
    if (!force && now - claim_checked_ < 0.25) return -1;
    claim_checked_ = now;
    const ClaimWatch::Verdict before = claim_verdict_;
    claim_verdict_ = claim_.Check(directory_.OthersUserData(), now, [&](const AgentClaim& c) {
      // An agent of this host that has ended (killed, restarted): its participant lingers.
      return c.host == claim_.mine().host && !ProcessRuns(c.pid);
    });
    for (const AgentClaim& r : claim_.TakeNewlyRefused()) {
      spdlog::warn(
          "a second agent {} ({}) was started; it is refused, this one ({}) keeps robot {}",
          claim_.mine().id, r.Describe(), claim_.mine().Describe(), claim_.mine().id);
    }
    if (claim_verdict_ == ClaimWatch::Verdict::kRefused) {
      spdlog::error("refused: agent {} already runs on {}; this one ({}) exits", claim_.mine().id,
                    claim_.holder().Describe(), claim_.mine().Describe());
      return kExitBadInput;
    }
    if (claim_verdict_ == ClaimWatch::Verdict::kWait && before != claim_verdict_) {
      spdlog::warn("agent {} already runs on {}; this one ({}) waits for it to go",
                   claim_.mine().id, claim_.holder().Describe(), claim_.mine().Describe());
    }
    return -1;
  }

  // Says hello only once the supervisor's Rw writer is matched (up to the startup timeout), so
  // the world never starts with an agent that cannot hear the Rw yet: with DDS Security each
  // pair of participants first completes an authentication handshake, which with many
  // participants on a loaded machine can take seconds.
  // Meanwhile it says every few seconds what it waits for and watches for a second agent with its
  // id; returns the exit code when this one is refused, else -1.
  int WaitForSupervisor() {
    const double start = NowSeconds();
    WaitingNotice waiting("supervisor", participant_.domain(), net_);
    while (rewards_.MatchedWriters() == 0 && !StopRequested()) {
      const double now = NowSeconds();
      if (const int refused = CheckClaim(now, false); refused >= 0) return refused;
      if (now - start > cfg_.timing().startup_timeout_s()) {
        spdlog::warn("no Rw writer matched after {:.0f} s; saying hello anyway", now - start);
        return -1;
      }
      waiting.Poll(now);
      rewards_.Wait(std::chrono::milliseconds(20));
    }
    return -1;
  }

  void DrainRewards() {
    rewards_.TakeAll([&](const bioforage_msg_Reward* r, const dds::SampleInfo&) {
      if (r != nullptr) step_.OnReward(convert::FromSample(*r));
    });
  }

  // The newest of this robot's frames that arrived and are to be acted on, if any.
  // The newest acceptable frame into frame_ (true if one came). Samples are converted into
  // buffers kept across ticks (taken_, frame_), so a tick allocates nothing.
  bool TakeNewestFrame() {
    bool got = false;
    frames_.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds::SampleInfo&) {
      if (f == nullptr) return;
      convert::FromSample(*f, &taken_);
      if (!step_.Accepts(taken_) || (got && taken_.data.tick < frame_.data.tick)) return;
      std::swap(frame_, taken_);
      got = true;
    });
    return got;
  }

  // Learns every announced Rw that has arrived, in order.
  void LearnArrived() {
    while (std::optional<TelemetryMsg> t = step_.LearnNext()) {
      convert::Write(telemetry_, *t);
      SaveState();
    }
  }

  // Back after the world went on without this agent (agent_step.h, Rejoin).
  void LogRejoin() {
    const AgentStep::Rejoin& r = step_.rejoin();
    spdlog::info(
        "back at tick {} (cycle {}) after {} ticks without this agent (last answered: tick {}); "
        "{}thresholds kept, learning from Rw {} on",
        step_.frame().data.tick, step_.frame().cycle, r.gap_ticks, r.last_answered,
        r.skipped_from <= r.skipped_to
            ? fmt::format("Rw {}..{} given meanwhile skipped, ", r.skipped_from, r.skipped_to)
            : std::string(),
        step_.learned_cycle() + 1);
  }

  void SaveState() {
    if (!state_path_.empty()) SaveStateFile(step_, state_path_);
  }

  const config::Experiment& cfg_;
  const NetworkFlags& net_;
  AgentStep step_;
  std::string state_path_;
  std::string stats_path_;
  long long frames_seen_ = 0;
  SensorFrameMsg frame_;  // the newest frame taken (TakeNewestFrame)
  SensorFrameMsg taken_;  // a sample being converted
  ClaimWatch claim_;
  ClaimWatch::Verdict claim_verdict_ = ClaimWatch::Verdict::kFree;
  double claim_checked_ = -1e9;
  bool answered_once_ = false;
  dds::Participant participant_;
  dds::ParticipantDirectory directory_;
  topics::Subscription<topics::SensorFrameTopic> frames_;
  topics::Subscription<topics::RewardTopic> rewards_;
  topics::Publication<topics::MotorCommandTopic> commands_;
  topics::Publication<topics::AgentTelemetryTopic> telemetry_;
  dds::WaitSet waitset_;
};

}  // namespace

int RunAgentNode(int argc, char** argv, const ControllerFactory& factory,
                 const std::string& description) {
  flags::App app(description, "agent");
  CommonFlags common;
  AddCommonFlags(app, "agent", &common);
  int id = 0, domain = 0;
  std::string config, state, stats_path, calibration;
  app.add_option("--id", id, "The robot this agent drives, 0 .. robots - 1")
      ->required()
      ->type_name("N");
  AddConfigFlag(app, &config);
  AddDomainFlag(app, &domain);
  NetworkFlags net;
  AddNetworkFlags(app, &net);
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
    AgentNode node(cfg, id, domain, state, calibration, net, stats_path, secure, factory);
    return node.Run();
  });
}

}  // namespace bioforage::agent
