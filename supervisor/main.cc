// supervisor: enforces the target activation sequence, broadcasts the global reward Rw, and
// writes the run's events, record and summary. The rules are in supervisor/supervisor_step.h.
//
// Reads:  bioforage_WorldState     (ground truth of each tick: who is on the active target)
//         bioforage_AgentTelemetry (what each agent learned, for the record and summary only)
// Writes: bioforage_TargetState    (the active target for the next tick; the tick's ack)
//         bioforage_Reward         (the global Rw when the sequence is complete)
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <string>
#include <thread>

#include "core/util/clock.h"
#include "core/util/peer_watch.h"
#include "core/util/stage_stats.h"
#include "process/flags.h"
#include "process/log.h"
#include "process/network_flags.h"
#include "process/paths.h"
#include "process/security_flags.h"
#include "process/signals.h"
#include "supervisor/run_log_outputs.h"
#include "supervisor/supervisor_step.h"
#include "transport/convert.h"

namespace bioforage::supervisor {
namespace {

// How long the supervisor waits, after the final ack, for the telemetry of the last Rw.
constexpr double kTelemetryWaitS = 3.0;

// Whether `parent` (the launcher) is gone: this process was handed to another, or the parent is
// a zombie. A parent killed outright sends its death signal (SIGTERM) while it exits, maybe
// before either shows: after a SIGTERM it is looked at for up to 1 s.
bool ParentGone(pid_t parent, int signal) {
  const double until = NowSeconds() + (signal == SIGTERM ? 1.0 : 0.0);
  for (;;) {
    if (getppid() != parent) return true;
    std::ifstream in("/proc/" + std::to_string(parent) + "/stat");
    std::string stat;
    std::getline(in, stat);
    const size_t paren = stat.rfind(')');
    if (paren == std::string::npos || paren + 2 >= stat.size()) return true;  // no such process
    const char state = stat[paren + 2];
    if (state == 'Z' || state == 'X') return true;
    if (NowSeconds() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

class SupervisorNode : public RunLogOutputs {
 public:
  SupervisorNode(const config::Experiment& cfg, int domain, const std::string& out,
                 const NetworkFlags& net, std::string stats_path, bool resume,
                 const SecureFlags& secure)
      : RunLogOutputs(out, cfg, domain, resume),
        cfg_(cfg),
        net_(net),
        stats_path_(std::move(stats_path)),
        step_(cfg, *this, this->resume()),
        participant_(domain,
                     dds::OnNetwork(net.resolved, {secure.dir, secure.IdentityOr("supervisor")})),
        states_(participant_),
        telemetry_(participant_),
        targets_(participant_),
        rewards_(participant_),
        waitset_(participant_) {
    waitset_.Attach(states_);
    waitset_.Attach(telemetry_);
    LogNotes(step_.notes());
  }

  void Reward(const RewardMsg& rw) override { convert::Write(rewards_, rw); }
  void Ack(const TargetStateMsg& t) override { convert::Write(targets_, t); }

  // The run, until it ends; a file that cannot be written (a full disk) ends it with the
  // summary saying which and why (kExitWriteFailed: the launcher does not restart it).
  int Run() {
    double start = NowSeconds();
    try {
      return Follow(start);
    } catch (const WriteError& e) {
      spdlog::error("{}; ending the run", e.what());
      if (!WriteFailed(e, step_.ticks(), step_.sim_time(), NowSeconds() - start)) {
        spdlog::error("summary.json could not say so either");
      }
      return kExitWriteFailed;
    }
  }

 private:
  // `start` is reset at the first world tick: wall time counts the run.
  int Follow(double& start) {
    // Up: the world may start. Resumed, at the tick the record ends with: a world resumed from
    // its checkpoint as well (bioforage run --resume) goes on after it, not from its checkpoint's.
    Ack(step_.Ack(resume() != nullptr ? step_.ticks() - 1 : -1));
    spdlog::info("domain {}, sequence {}, {} cycles; waiting for the world", participant_.domain(),
                 cfg_.sequence(), cfg_.cycles());
    const config::Timing& t = cfg_.timing();
    PeerWatch world(t.startup_timeout_s(), t.peer_timeout_s(), start, t.lost_wait_s());
    SleepWatch clock(start);
    WaitingNotice waiting("world", participant_.domain(), net_);
    while (!step_.finished()) {
      if (StopRequested()) {
        // Its parent gone (bioforage run killed, this process sent SIGTERM as it died): says so.
        const bool orphaned = ParentGone(parent_, StopSignal());
        spdlog::info("stopped by signal {}{}", StopSignal(),
                     orphaned ? ": the launcher is gone" : "");
        step_.Abort(metrics::RunStatusReason(orphaned ? metrics::RunStatus::kLauncherKilled
                                                      : metrics::RunStatus::kInterrupted),
                    NowSeconds() - start);
        LogNotes(step_.notes());
        return ExitCodeForSignal(StopSignal());
      }
      {
        const stats::ScopedStage timed(stats::Stage::kWaitDds);
        waitset_.Wait(std::chrono::milliseconds(100));
      }
      if (const double slept = clock.Look(NowSeconds()); slept > 0) {
        world.Excuse(slept);  // its own sleep is not the world's silence
        step_.OnAsleep(slept);
      }
      DrainTelemetry();
      bool progressed = false;
      states_.TakeAll([&](const bioforage_msg_WorldState* s, const dds::SampleInfo&) {
        if (s == nullptr) return;
        convert::FromSample(*s, &state_);  // reuses state_'s storage: no allocation per tick
        if (!step_.Accepts(state_)) return;
        step_.OnWorldTick(state_);
        progressed = true;
      });
      LogNotes(step_.notes());
      const double now = NowSeconds();
      if (progressed) {
        if (!world.heard()) start = now;
        const double silent = world.silent_s(now);
        if (world.Heard(now)) step_.OnWorldBack(silent);
      } else if (!world.heard() && world.Gone(now)) {
        step_.Abort("world gone", now - start);
        return NeverHeard("world", participant_.domain(), net_, world.silent_s(now));
      } else if (!world.heard()) {
        waiting.Poll(now);
      } else if (world.Gone(now)) {
        spdlog::error("no world state for {:.0f} s; the world is gone, exiting",
                      world.silent_s(now));
        step_.Abort("world gone", now - start);
        return kExitFailure;
      } else if (world.TakeLost(now)) {
        step_.OnWorldLost(world.silent_s(now));
      }
      LogNotes(step_.notes());
    }
    // The final ack (finished) is out. Collect the telemetry of the last Rw from the live agents.
    const double wait_start = NowSeconds();
    while (NowSeconds() - wait_start < kTelemetryWaitS && !step_.TelemetryComplete()) {
      waitset_.Wait(std::chrono::milliseconds(50));
      DrainTelemetry();
    }
    if (const std::string e = stats::WriteStageStats(stats_path_, {{"node", "supervisor"}});
        !e.empty()) {
      spdlog::warn("{}", e);
    }
    const int code = step_.Finish(NowSeconds() - start);
    LogNotes(step_.notes());
    return code;
  }

  void DrainTelemetry() {
    telemetry_.TakeAll([&](const bioforage_msg_AgentTelemetry* t, const dds::SampleInfo&) {
      if (t != nullptr) step_.OnTelemetry(convert::FromSample(*t));
    });
  }

  const config::Experiment& cfg_;
  const NetworkFlags& net_;
  const pid_t parent_ = getppid();
  std::string stats_path_;
  WorldStateMsg state_;  // the last world state taken, its storage reused each tick
  SupervisorStep step_;
  dds::Participant participant_;
  topics::Subscription<topics::WorldStateTopic> states_;
  topics::Subscription<topics::AgentTelemetryTopic> telemetry_;
  topics::Publication<topics::TargetStateTopic> targets_;
  topics::Publication<topics::RewardTopic> rewards_;
  dds::WaitSet waitset_;
};

}  // namespace
}  // namespace bioforage::supervisor

int main(int argc, char** argv) {
  using namespace bioforage;
  flags::App app(
      "supervisor: the target activation sequence and the global reward Rw; writes the "
      "run's events.csv, run.pb and summary.json",
      "supervisor");
  CommonFlags common;
  AddCommonFlags(app, "supervisor", &common);
  std::string config, out, stats_path;
  int domain = 0;
  bool resume = false;
  AddConfigFlag(app, &config);
  AddDomainFlag(app, &domain);
  NetworkFlags net;
  AddNetworkFlags(app, &net);
  app.add_option("--out", out, "Folder for the run's events.csv, run.pb and summary.json")
      ->required()
      ->type_name("DIR");
  app.add_flag("--resume", resume,
               "Take up the run whose events.csv and run.pb are in --out (a restarted "
               "supervisor): its Rw count, sequence position and record");
  app.add_option("--stats", stats_path,
                 "Write stage timings as JSON to FILE at exit (none if empty)")
      ->type_name("FILE");
  SecureFlags secure;
  AddSecureFlags(app, &secure);
  return RunApp(app, common, argc, argv, [&] {
    InstallStopHandlers();
    // Past a file-size limit a write fails (EFBIG, said in the summary) instead of killing.
    std::signal(SIGXFSZ, SIG_IGN);
    const config::Experiment cfg = LoadConfigOrDefault(config);
    // A new run's folder is made (or found writable) here, exit 2 with the reason if it cannot
    // be; a resumed run's exists.
    if (!resume) CreateOutputDir(out, "--out");
    supervisor::SupervisorNode node(cfg, domain, out, net, stats_path, resume, secure);
    return node.Run();
  });
}
