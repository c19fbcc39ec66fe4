#include "app/cli/faults.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

#include "core/config.h"
#include "core/proto/world_checkpoint.pb.h"
#include "core/record_io.h"
#include "core/util/atomic_file.h"
#include "process/flags.h"
#include "transport/convert.h"

namespace bioforage::cli {

using faults::Action;
using faults::Event;
using faults::Target;
using faults::Trigger;

void AddFaultFlags(flags::App& app, FaultFlags* f) {
  app.add_option("--faults", f->spec,
                 "Fault schedule, events separated by ';', e.g. \"kill agent-2 @cycle 10; restart "
                 "agent-2 @+1s; pause world @cycle 4 for 2s\" (docs/faults.md)")
      ->type_name("SPEC");
  app.add_option("--faults-file", f->file, "Fault schedule from a file, one event a line")
      ->type_name("FILE");
  app.add_option(
         "--chaos", f->chaos,
         "Kill a random agent after a random wait of mean MEAN_S s (default 30), restart it "
         "1 s later, and again, all drawn from SEED")
      ->type_name("SEED[:MEAN_S]");
  app.add_flag("--chaos-all", f->chaos_all,
               "With --chaos: the world and the supervisor are among those killed too");
  app.add_option("--kill-agent", f->kill_agent,
                 "Fault injection: SIGKILL agent ID once CYCLE Rw cycles are done (shorthand for "
                 "--faults \"kill agent-ID @cycle CYCLE\")")
      ->type_name("ID@CYCLE");
}

void WriteProcessList(const std::string& out_dir, ChildGroup& children) {
  std::string list;
  for (size_t i = 0; i < children.size(); ++i) {
    list += children.name(i) + " " + std::to_string(children.at(i).pid()) + "\n";
  }
  WriteFileAtomically(out_dir + "/processes.txt", list);
}

std::string AgentStatePath(const std::string& out_dir, int robot) {
  return out_dir + "/agent-" + std::to_string(robot) + ".state";
}
std::string WorldCheckpointPath(const std::string& out_dir) {
  return out_dir + "/world.checkpoint";
}

namespace {

// "agent 2" for "agent-2", as the processes' logs name an agent.
std::string Display(std::string process) {
  if (process.rfind("agent-", 0) == 0) process[5] = ' ';
  return process;
}

int RobotOf(const std::string& process) {
  return process.rfind("agent-", 0) == 0 ? std::stoi(process.substr(6)) : -1;
}

// Appends one line in one write(2) to a file other processes append to as well.
void AppendLine(const std::string& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || ::write(fd, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
    spdlog::error("cannot append to {}: {}", path, std::strerror(errno));
  }
  if (fd >= 0) ::close(fd);
}

}  // namespace

struct FaultExecutor::Impl {
  struct Scheduled {
    Event event;
    bool fired = false;
    double fired_at = 0.0;
  };
  config::Experiment cfg;
  std::string out;
  int domain = 0;
  std::vector<Scheduled> events;
  std::optional<faults::Chaos> chaos;
  std::optional<faults::Chaos::Fault> chaos_next;  // drawn, due at chaos_due
  double chaos_due = 0.0;
  std::string chaos_down;  // the process chaos killed, restarted at chaos_up
  double chaos_up = 0.0;
  std::map<std::string, bool> down;      // killed by a fault and not restarted
  std::map<std::string, double> paused;  // process -> wall time of its SIGCONT
  std::map<std::string, int> picked;     // target text -> the agent a kill or pause picked
  std::mt19937_64 rng;
  double start = -1.0;
  // agent-specialist-COLOUR: the latest telemetry thresholds per robot.
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<topics::Subscription<topics::AgentTelemetryTopic>> telemetry;
  std::map<int, TelemetryMsg> latest;

  bool Live(ChildGroup& children, const std::string& name) {
    for (size_t i = 0; i < children.size(); ++i) {
      if (children.name(i) == name) {
        return children.at(i).Running() && !down.count(name) && !paused.count(name);
      }
    }
    return false;
  }

  std::vector<int> LiveAgents(ChildGroup& children) {
    std::vector<int> out;
    for (int r = 0; r < cfg.robots(); ++r) {
      if (Live(children, faults::AgentName(r))) out.push_back(r);
    }
    return out;
  }

  // The process an event acts on now; empty if there is none.
  std::string Resolve(const Event& e, ChildGroup& children) {
    switch (e.target.kind) {
      case Target::Kind::kWorld:
        return "world";
      case Target::Kind::kSupervisor:
        return "supervisor";
      case Target::Kind::kAgent:
        return faults::AgentName(e.target.agent);
      default:
        break;
    }
    if (e.action == Action::kRestart) {
      const auto it = picked.find(e.target.text);
      return it == picked.end() ? "" : faults::AgentName(it->second);
    }
    const std::vector<int> live = LiveAgents(children);
    if (live.empty()) return "";
    int pick = live[0];
    if (e.target.kind == Target::Kind::kAgentRandom) {
      pick = live[rng() % live.size()];
    } else {
      DrainTelemetry();
      float best = -1e30f;
      for (int r : live) {
        const float v = Threshold(r, e.target.colour);
        if (v > best) best = v, pick = r;  // ties keep the lower id
      }
    }
    picked[e.target.text] = pick;
    return faults::AgentName(pick);
  }

  float Threshold(int robot, int colour) const {
    const auto it = latest.find(robot);
    if (it == latest.end()) return static_cast<float>(cfg.brain().vth_initial());
    for (size_t i = 0; i < it->second.colours.size() && i < it->second.thresholds.size(); ++i) {
      if (it->second.colours[i] == colour) return it->second.thresholds[i];
    }
    return static_cast<float>(cfg.brain().vth_initial());
  }

  void DrainTelemetry() {
    if (!telemetry) return;
    telemetry->TakeAll([&](const bioforage_msg_AgentTelemetry* t, const dds::SampleInfo&) {
      if (t == nullptr) return;
      TelemetryMsg m = convert::FromSample(*t);
      auto& slot = latest[m.robot];
      if (m.cycle >= slot.cycle) slot = std::move(m);
    });
  }

  // What the restarted process will resume from, for the record.
  std::string ResumeDetail(const std::string& name, bool fresh) const {
    if (name == "world") {
      const std::string path = WorldCheckpointPath(out);
      if (!std::filesystem::exists(path)) return "no world checkpoint: afresh";
      world::WorldCheckpoint cp;
      if (!cp.ParseFromString(ReadFileOrThrow(path))) return path + ": not a world checkpoint";
      return "from the world checkpoint of tick " + std::to_string(cp.tick()) + " (" +
             std::to_string(cp.cycle()) + " Rw)";
    }
    if (name == "supervisor") return "from its record " + out + "/run.pb";
    if (fresh) return "without its saved state";
    return std::filesystem::exists(AgentStatePath(out, RobotOf(name)))
               ? "from its state saved at the last Rw"
               : "no saved state yet: afresh";
  }

  void Restart(ChildGroup& children, const std::string& name, bool fresh, int cycle, long long tick,
               double now_s, const Spawn& spawn, const std::string& spec) {
    int i = -1;
    for (size_t k = 0; k < children.size(); ++k) {
      if (children.name(k) == name) i = static_cast<int>(k);
    }
    if (i < 0) return;
    Child& c = children.at(i);
    if (c.Running()) {
      down[name] = true;  // its end, if noticed, is ours
      c.Signal(SIGKILL);
      c.Wait(std::chrono::seconds(5));
    }
    paused.erase(name);
    const int robot = RobotOf(name);
    if (fresh && robot >= 0) std::filesystem::remove(AgentStatePath(out, robot));
    Note("restart", name, cycle, tick, now_s, spec, fresh, ResumeDetail(name, fresh));
    c = spawn(name);
    down.erase(name);
    WriteProcessList(out, children);
  }

  // A row of events.csv and a Fault entry of run.pb.
  void Note(const std::string& action, const std::string& process, int cycle, long long tick,
            double now_s, const std::string& spec, bool fresh = false,
            const std::string& detail = "") {
    const int robot = RobotOf(process);
    char row[256];
    std::snprintf(row, sizeof row, "%s:%s,%d,%lld,%.3f,%s,,,,\n", action.c_str(), process.c_str(),
                  cycle, tick,
                  static_cast<double>(std::max(0LL, tick)) * cfg.physics().control_period_s(),
                  robot >= 0 ? std::to_string(robot).c_str() : "");
    AppendLine(out + "/events.csv", row);
    record::RecordEntry entry;
    record::Fault* f = entry.mutable_fault();
    f->set_action(action);
    f->set_process(process);
    f->set_robot_id(robot);
    f->set_cycle(cycle);
    f->set_tick(tick);
    f->set_wall_time_s(now_s - start);
    f->set_spec(spec);
    f->set_fresh(fresh);
    if (!detail.empty()) f->set_detail(detail);
    try {
      RecordWriter(out + "/run.pb", RecordWriter::Mode::kAppend).Write(entry);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
    spdlog::info("fault: {} {} at cycle {}, tick {} ({}){}", action, process, cycle, tick, spec,
                 detail.empty() ? "" : "; " + detail);
  }
};

FaultExecutor::FaultExecutor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FaultExecutor::~FaultExecutor() = default;

std::unique_ptr<FaultExecutor> FaultExecutor::FromFlags(const FaultFlags& flags,
                                                        const config::Experiment& cfg,
                                                        const std::string& out_dir, int domain,
                                                        bool restarts) {
  auto impl = std::make_unique<Impl>();
  impl->cfg = cfg;
  impl->out = out_dir;
  impl->domain = domain;
  impl->rng.seed(cfg.seed() ^ 0x6661756c7473ULL);
  auto add = [&](const std::string& spec, const std::string& source) {
    try {
      std::vector<Event> events;
      if (source == "--kill-agent") {
        events.push_back(faults::ParseKillAgent(spec, "--kill-agent " + spec));
      } else {
        events = faults::ParseSchedule(spec, source);
      }
      faults::ValidateSchedule(events, cfg,
                               source == "--kill-agent" ? source + " " + spec : source);
      for (Event& e : events) impl->events.push_back({std::move(e)});
    } catch (const faults::FaultSpecError& e) {
      throw UsageError(e.what());
    }
  };
  if (!flags.kill_agent.empty()) add(flags.kill_agent, "--kill-agent");
  if (!flags.spec.empty()) add(flags.spec, "--faults");
  if (!flags.file.empty()) {
    std::string text;
    try {
      text = ReadFileOrThrow(flags.file);
    } catch (const std::exception& e) {
      throw UsageError("--faults-file " + flags.file + ": " + e.what());
    }
    add(text, flags.file);
  }
  if (flags.chaos_all && flags.chaos.empty()) throw UsageError("--chaos-all needs --chaos SEED");
  if (!flags.chaos.empty()) {
    try {
      faults::ChaosOptions o = faults::ParseChaos(flags.chaos);
      o.all = flags.chaos_all;
      impl->chaos.emplace(o, cfg.robots());
    } catch (const faults::FaultSpecError& e) {
      throw UsageError(e.what());
    }
  }
  if (impl->events.empty() && !impl->chaos && !restarts) return nullptr;
  for (const auto& s : impl->events) {
    if (s.event.target.kind == Target::Kind::kAgentSpecialist && !impl->telemetry) {
      impl->participant = std::make_unique<dds::Participant>(domain);
      impl->telemetry =
          std::make_unique<topics::Subscription<topics::AgentTelemetryTopic>>(*impl->participant);
    }
  }
  return std::unique_ptr<FaultExecutor>(new FaultExecutor(std::move(impl)));
}

void FaultExecutor::FitTiming(config::Experiment* cfg) const {
  std::vector<Event> events;
  for (const auto& s : impl_->events) events.push_back(s.event);
  const double wait = faults::LostWaitFor(events, cfg->timing());
  if (wait > cfg->timing().lost_wait_s()) {
    spdlog::info("timing.lost_wait_s raised to {:.0f} s for the schedule's longest pause", wait);
    cfg->mutable_timing()->set_lost_wait_s(wait);
  }
}

bool FaultExecutor::Expected(const std::string& name) const { return impl_->down.count(name) > 0; }

void FaultExecutor::Restart(ChildGroup& children, const std::string& name, int cycle,
                            long long tick, double now_s, const Spawn& spawn,
                            const std::string& spec) {
  if (impl_->start < 0) impl_->start = now_s;
  impl_->Restart(children, name, /*fresh=*/false, cycle, tick, now_s, spawn, spec);
}

void FaultExecutor::Note(const std::string& action, const std::string& name, int cycle,
                         long long tick, double now_s, const std::string& spec,
                         const std::string& detail) {
  if (impl_->start < 0) impl_->start = now_s;
  impl_->Note(action, name, cycle, tick, now_s, spec, /*fresh=*/false, detail);
}

void FaultExecutor::ContinuePaused(ChildGroup& children) {
  for (size_t i = 0; i < children.size(); ++i) {
    if (impl_->paused.count(children.name(i))) children.at(i).Signal(SIGCONT);
  }
  impl_->paused.clear();
}

void FaultExecutor::Poll(ChildGroup& children, int cycle, long long tick, double now_s,
                         const Spawn& spawn) {
  Impl& m = *impl_;
  if (m.start < 0) m.start = now_s;
  // Nothing before the supervisor has created the run's files (its events.csv, run.pb).
  if (!std::filesystem::exists(m.out + "/run.pb")) return;
  m.DrainTelemetry();
  auto index_of = [&](const std::string& name) -> int {
    for (size_t i = 0; i < children.size(); ++i) {
      if (children.name(i) == name) return static_cast<int>(i);
    }
    return -1;
  };
  auto kill = [&](const std::string& name, const std::string& spec) {
    const int i = index_of(name);
    if (i < 0) return;
    m.paused.erase(name);
    spdlog::info("killed {} (pid {}) after Rw {}", Display(name), children.at(i).pid(), cycle);
    children.at(i).Signal(SIGKILL);
    m.down[name] = true;
    ++injected_;
    m.Note("kill", name, cycle, tick, now_s, spec);
  };
  auto restart = [&](const std::string& name, bool fresh, const std::string& spec) {
    m.Restart(children, name, fresh, cycle, tick, now_s, spawn, spec);
  };
  auto pause = [&](const std::string& name, double for_s, const std::string& spec) {
    const int i = index_of(name);
    if (i < 0 || !children.at(i).Running()) return;
    children.at(i).Signal(SIGSTOP);
    m.paused[name] = now_s + for_s;
    ++injected_;
    m.Note("pause", name, cycle, tick, now_s, spec);
  };

  // The schedule, in its order (an @+ event counts from the one before it).
  for (size_t k = 0; k < m.events.size(); ++k) {
    Impl::Scheduled& s = m.events[k];
    if (s.fired) continue;
    const Event& e = s.event;
    bool due = false;
    if (e.trigger == Trigger::kCycle) due = cycle >= e.at;
    if (e.trigger == Trigger::kTick) due = tick >= e.at;
    if (e.trigger == Trigger::kAfter) {
      const double base =
          k == 0 ? m.start : (m.events[k - 1].fired ? m.events[k - 1].fired_at : -1);
      due = base >= 0 && now_s >= base + e.after_s;
    }
    if (!due) continue;
    s.fired = true;
    s.fired_at = now_s;
    const std::string name = m.Resolve(e, children);
    if (name.empty()) {
      spdlog::warn("fault {} ('{}'): no agent to act on; skipped", e.index, e.text);
      continue;
    }
    if (e.action == Action::kKill) kill(name, e.text);
    if (e.action == Action::kRestart) restart(name, e.fresh, e.text);
    if (e.action == Action::kPause) pause(name, e.for_s, e.text);
  }

  // Paused processes whose time is up.
  for (auto it = m.paused.begin(); it != m.paused.end();) {
    if (now_s < it->second) {
      ++it;
      continue;
    }
    const int i = index_of(it->first);
    if (i >= 0) children.at(i).Signal(SIGCONT);
    m.Note("continue", it->first, cycle, tick, now_s, "pause");
    it = m.paused.erase(it);
  }

  // Chaos: kill, then restart kChaosDownS later, then draw the next.
  if (m.chaos) {
    if (!m.chaos_next && m.chaos_down.empty()) {
      m.chaos_next = m.chaos->Next();
      m.chaos_due = now_s + m.chaos_next->wait_s;
    }
    if (!m.chaos_down.empty() && now_s >= m.chaos_up) {
      restart(m.chaos_down, false, "chaos");
      m.chaos_down.clear();
    } else if (m.chaos_next && now_s >= m.chaos_due) {
      kill(m.chaos_next->process, "chaos");
      m.chaos_down = m.chaos_next->process;
      m.chaos_up = now_s + faults::kChaosDownS;
      m.chaos_next.reset();
    }
  }
}

}  // namespace bioforage::cli
