#include "app/cli/inproc_run.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "agent/agent_step.h"
#include "agent/calibration.h"
#include "agent/state_file.h"
#include "app/cli/faults.h"
#include "core/controller_choice.h"
#include "core/exit_codes.h"
#include "core/util/clock.h"
#include "core/util/stage_stats.h"
#include "process/flags.h"
#include "process/log.h"
#include "supervisor/run_log_outputs.h"
#include "supervisor/supervisor_step.h"
#include "world/world_step.h"

namespace bioforage::cli {
namespace {

// The steps' clock: no step waits here (every sample is handed over at once), so no silence
// ever counts and a constant time keeps every timeout out of the run.
constexpr double kNow = 0.0;
// A run's record names the DDS domain it ran on; this one ran on none.
constexpr int kNoDomain = -1;

}  // namespace

class InprocRun::Impl : public supervisor::RunLogOutputs {
 public:
  Impl(const config::Experiment& cfg, const std::string& out, const InprocOptions& options)
      : RunLogOutputs(out, cfg, kNoDomain, /*resume=*/false),
        cfg_(cfg),
        out_(out),
        options_(options),
        world_log_(FileLogger("world", out + "/logs/world.log")),
        supervisor_log_(FileLogger("supervisor", out + "/logs/supervisor.log")),
        world_(cfg, kNow),
        supervisor_(cfg, *this),
        watch_(cfg, options.view, out),
        frames_(cfg.robots()) {
    for (int r = 0; r < cfg.robots(); ++r) {
      const config::Controller& c = ControllerOf(cfg, r);
      if (c.kind() == config::Controller::CONTROLLER_PROGRAM) {
        throw UsageError("--executor inproc runs no process, so it cannot start robot " +
                         std::to_string(r) + "'s controller program \"" + c.program() +
                         "\" (docs/controllers.md); use --executor dds");
      }
    }
    const agent::ForagingParams calibrated = agent::CalibratedParamsOf(cfg);  // once for all
    for (int r = 0; r < cfg.robots(); ++r) {
      const std::string name = "agent-" + std::to_string(r);
      agent_logs_.push_back(
          FileLogger("agent " + std::to_string(r), out + "/logs/" + name + ".log"));
      agents_.push_back(std::make_unique<agent::AgentStep>(cfg, r, calibrated));
      frames_[r].robot = r;
      if (options.agent_state) {
        state_paths_.push_back(AgentStatePath(out, r));
        if (agent::LoadStateFile(*agents_[r], state_paths_[r])) {
          agent_logs_[r]->info("resumed learned state from {}", state_paths_[r]);
        }
      }
    }
    stats::Totals() = {};  // the steps' construction (calibration) is not a tick's cost
  }

  // The supervisor's samples, handed over at once.
  void Reward(const RewardMsg& rw) override {
    for (auto& a : agents_) a->OnReward(rw);
    rewards_.push_back(rw);
  }
  void Ack(const TargetStateMsg& t) override {
    world_.OnTarget(t);
    acks_.push_back(t);
  }

  int Run(const std::function<bool()>& after_tick) {
    world_.OnTarget(supervisor_.Ack(-1));  // the supervisor is up
    for (int r = 0; r < cfg_.robots(); ++r) {
      world_.OnCommand(MotorCommandMsg{r, -1, WheelSpeeds{}}, Writer(r), kNow, r);  // hello
    }
    if (world_.TryStart(kNow) != world::WorldStep::Start::kStarted) {
      throw std::logic_error("inproc: the world did not start with every agent and the supervisor");
    }
    Flush();
    const double start = NowSeconds();
    const double first_tick_unix_s = stats::WallNow();
    int code = -1;
    for (;;) {
      SenseAndHandOver(/*finished=*/false);
      if (world_.Poll(kNow) != world::WorldStep::Wait::kComplete) {
        throw std::logic_error("inproc: tick " + std::to_string(world_.tick()) +
                               " not complete after every step answered");
      }
      watch_.OnEvents(contacts_, acks_, rewards_);
      Flush();
      if (!after_tick()) {
        supervisor_.Abort("interrupted", NowSeconds() - start);
        Flush();
        return -1;
      }
      if (world_.finished()) break;
      const int64_t tick = world_.tick();
      world_.ApplyAndStep();
      if (options_.realtime) SleepUntilSimTime(start, world_.sim().sim_time());
      if (options_.log_every > 0 && tick % options_.log_every == 0) world_.NoteProgress(tick);
    }
    SenseAndHandOver(/*finished=*/true);
    const double loop_s = NowSeconds() - start;
    world_.NoteFinished(loop_s);
    code = supervisor_.Finish(NowSeconds() - start);
    Flush();
    WriteStats(loop_s, first_tick_unix_s);
    return code;
  }

  const RunProgress& progress() const { return watch_; }
  long long ticks() const { return world_.tick(); }

 private:
  // A robot's stand-in for a DDS writer handle (never 0: the lockstep's "any writer").
  static uint64_t Writer(int robot) { return static_cast<uint64_t>(robot) + 1; }

  // Steps 1 to 3 of a tick (inproc_run.h); `finished`: the final frame, which the agents only
  // learn from.
  void SenseAndHandOver(bool finished) {
    contacts_.clear();
    acks_.clear();
    rewards_.clear();
    world_.Sense();
    const int cycle = world_.cycle();  // of the ack of the tick before: what the frames announce
    if (!finished) {
      world_.BeginTick(kNow);  // the wait for the tick's answers starts
      world_.State(&state_);
      contacts_ = world_.Contacts();
      if (watch_.wants_states()) watch_.OnState(state_);
      if (supervisor_.Accepts(state_)) supervisor_.OnWorldTick(state_);
    }
    for (int r = 0; r < cfg_.robots(); ++r) {
      SensorFrameMsg& f = frames_[r];
      f.cycle = cycle;
      f.finished = finished;
      f.data = world_.frames()[r];
      agent::AgentStep& a = *agents_[r];
      if (!a.Accepts(f)) continue;
      a.OnFrame(f);
      while (std::optional<TelemetryMsg> t = a.LearnNext()) {
        supervisor_.OnTelemetry(*t);
        if (!state_paths_.empty()) agent::SaveStateFile(a, state_paths_[r]);
      }
      if (!a.CaughtUp()) {
        throw std::logic_error("inproc: agent " + std::to_string(r) +
                               " waits for an Rw never given");
      }
      if (finished) {
        if (!state_paths_.empty()) agent::SaveStateFile(a, state_paths_[r]);
        continue;
      }
      world_.OnCommand(a.Act(), Writer(r), kNow, r);
    }
  }

  void Flush() {
    LogNotes(world_.notes(), world_log_.get());
    LogNotes(supervisor_.notes(), supervisor_log_.get());
    for (size_t r = 0; r < agents_.size(); ++r) LogNotes(agents_[r]->notes(), agent_logs_[r].get());
  }

  void WriteStats(double loop_s, double first_tick_unix_s) const {
    if (!options_.stats) return;
    std::filesystem::create_directories(out_ + "/stats");
    const std::string e = stats::WriteStageStats(out_ + "/stats/inproc.json",
                                                 {{"node", "inproc"},
                                                  {"robots", cfg_.robots()},
                                                  {"ticks", world_.tick()},
                                                  {"sim_time_s", world_.sim().sim_time()},
                                                  {"loop_s", loop_s},
                                                  {"first_tick_unix_s", first_tick_unix_s}});
    if (!e.empty()) spdlog::warn("{}", e);
  }

  const config::Experiment& cfg_;
  std::string out_;
  InprocOptions options_;
  std::shared_ptr<spdlog::logger> world_log_;
  std::shared_ptr<spdlog::logger> supervisor_log_;
  std::vector<std::shared_ptr<spdlog::logger>> agent_logs_;
  world::WorldStep world_;
  supervisor::SupervisorStep supervisor_;
  std::vector<std::unique_ptr<agent::AgentStep>> agents_;
  std::vector<std::string> state_paths_;  // with --agent-state, per robot
  RunWatch watch_;
  std::vector<SensorFrameMsg> frames_;  // per robot, kept: no allocation per tick
  WorldStateMsg state_;                 // kept
  std::vector<TargetContactMsg> contacts_;
  std::vector<TargetStateMsg> acks_;
  std::vector<RewardMsg> rewards_;
};

InprocRun::InprocRun(const config::Experiment& config, const std::string& out,
                     const InprocOptions& options)
    : impl_(std::make_unique<Impl>(config, out, options)) {}
InprocRun::~InprocRun() = default;
int InprocRun::Run(const std::function<bool()>& after_tick) { return impl_->Run(after_tick); }
const RunProgress& InprocRun::progress() const { return impl_->progress(); }
long long InprocRun::ticks() const { return impl_->ticks(); }

}  // namespace bioforage::cli
