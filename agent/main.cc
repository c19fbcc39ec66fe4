// agent --id N: one robot's brain, an independent process. It knows only its own sensor frames
// and the global reward; it keeps no shared state and never reads another agent's topics.
//
// Reads:  bioforage_SensorFrame    (its own robot's frames only: partition "robot<N>")
//         bioforage_Reward         (the global Rw)
// Writes: bioforage_MotorCommand   (its wheel speeds for each tick; a hello at start)
//         bioforage_AgentTelemetry (thresholds and spike counts after each Rw, for observers)
//
// Each frame of tick k carries the number of Rw events before k; the agent first learns from
// every Rw up to that number (waiting for those Rw samples if they are late), then steps its
// brain on the frame and answers tick k. So learning happens at the same tick in every run.
#include <bioforage.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "agent/brain.h"
#include "core/config.h"
#include "transport/dds.h"
#include "process/process.h"
#include "transport/topics.h"

namespace bioforage::agent {
namespace {

constexpr char kUsage[] = "usage: agent --id N [--config FILE] [--domain D] [--state FILE]\n";

class AgentProcess {
 public:
  AgentProcess(const config::Experiment& cfg, int id, int domain, std::string state_path)
      : cfg_(cfg),
        id_(id),
        brain_(cfg, id),
        state_path_(std::move(state_path)),
        participant_(domain),
        frame_topic_(participant_, &bioforage_msg_SensorFrame_desc, topics::kSensorFrame),
        reward_topic_(participant_, &bioforage_msg_Reward_desc, topics::kReward),
        command_topic_(participant_, &bioforage_msg_MotorCommand_desc, topics::kMotorCommand),
        telemetry_topic_(participant_, &bioforage_msg_AgentTelemetry_desc, topics::kAgentTelemetry),
        frames_(participant_, frame_topic_, topics::SensorFrameQos(id)),
        rewards_(participant_, reward_topic_, topics::RewardQos()),
        commands_(participant_, command_topic_, topics::LockstepQos()),
        telemetry_(participant_, telemetry_topic_, topics::EventQos()),
        waitset_(participant_) {
    waitset_.Attach(frames_);
    waitset_.Attach(rewards_);
    std::random_device rd;
    session_ = (static_cast<uint64_t>(rd()) << 32) ^ rd();
    if (!state_path_.empty() && std::filesystem::exists(state_path_)) {
      std::ifstream in(state_path_);
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      brain_.LoadState(text);
      std::printf("agent %d: resumed learned state from %s\n", id_, state_path_.c_str());
    }
  }

  int Run() {
    Send(-1, WheelSpeeds{});  // hello: the world waits for every agent before tick 0
    std::printf("agent %d: up on domain %d, waiting for the world\n", id_, participant_.domain());
    std::fflush(stdout);
    double last_frame = NowSeconds();
    bool seen_frame = false;
    for (;;) {
      if (StopRequested()) {
        std::printf("agent %d: stopped by signal %d\n", id_, StopSignal());
        SaveState();
        return 130;
      }
      waitset_.Wait(std::chrono::milliseconds(100));
      DrainRewards();
      std::optional<SensorData> frame;
      int cycle = 0;
      bool finished = false;
      frames_.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds_sample_info_t&) {
        // The final frame repeats the last tick with `finished` set.
        if (f == nullptr || f->robot_id != id_) return;
        if (f->tick < last_tick_ || (f->tick == last_tick_ && !f->finished)) return;
        if (frame && f->tick < frame->tick) return;
        frame = ToSensorData(*f);
        cycle = f->cycle;
        finished = f->finished;
      });
      const double now = NowSeconds();
      if (!frame) {
        const double limit =
            seen_frame ? cfg_.timing().peer_timeout_s() : cfg_.timing().startup_timeout_s();
        if (now - last_frame > limit) {
          std::fprintf(stderr, "agent %d: no sensor frame for %.0f s; the world is gone, exiting\n",
                       id_, now - last_frame);
          SaveState();
          return 1;
        }
        continue;
      }
      if (!seen_frame) {
        // A naive or restarted agent does not learn from rewards it did not live through.
        learned_cycle_ = cycle;
        seen_frame = true;
        std::printf("agent %d: first frame at tick %lld (cycle %d)\n", id_,
                    static_cast<long long>(frame->tick), cycle);
        std::fflush(stdout);
      }
      last_frame = now;
      if (!CatchUpRewards(cycle)) return 1;
      if (finished) {
        std::printf("agent %d: the run is finished (tick %lld, %d Rw)\n", id_,
                    static_cast<long long>(frame->tick), learned_cycle_);
        SaveState();
        dds_wait_for_acks(telemetry_.handle(), DDS_SECS(2));
        return 0;
      }
      last_tick_ = frame->tick;
      Send(frame->tick, brain_.Step(*frame));
    }
  }

 private:
  static SensorData ToSensorData(const bioforage_msg_SensorFrame& f) {
    SensorData s;
    s.tick = f.tick;
    s.sim_time = f.sim_time;
    s.width = f.width;
    s.height = f.height;
    s.rgb.assign(f.image._buffer, f.image._buffer + f.image._length);
    for (int i = 0; i < 3; ++i) {
      s.range_m[i] = f.range_m[i];
      s.contact[i] = f.contact[i];
    }
    s.ground_colour = f.ground_colour;
    return s;
  }

  void DrainRewards() {
    rewards_.TakeAll([&](const bioforage_msg_Reward* r, const dds_sample_info_t&) {
      if (r != nullptr && r->cycle > learned_cycle_) pending_rewards_[r->cycle] = r->tick;
    });
  }

  // Learns from every Rw up to `cycle`, waiting for late Rw samples. False if they never come.
  bool CatchUpRewards(int cycle) {
    const double start = NowSeconds();
    while (learned_cycle_ < cycle) {
      DrainRewards();
      auto it = pending_rewards_.find(learned_cycle_ + 1);
      if (it == pending_rewards_.end()) {
        if (NowSeconds() - start > cfg_.timing().peer_timeout_s()) {
          std::fprintf(stderr, "agent %d: Rw %d announced but never received; exiting\n", id_,
                       learned_cycle_ + 1);
          return false;
        }
        rewards_.Wait(std::chrono::milliseconds(50));
        continue;
      }
      const int64_t tick = it->second;
      pending_rewards_.erase(it);
      ++learned_cycle_;
      // Telemetry holds what the cycle's STM was, then the thresholds after learning.
      const Telemetry before = brain_.telemetry();
      brain_.OnReward(learned_cycle_);
      PublishTelemetry(tick, before);
      SaveState();
    }
    return true;
  }

  void PublishTelemetry(int64_t tick, const Telemetry& before) {
    const Telemetry after = brain_.telemetry();
    std::vector<int16_t> colours(after.colours.begin(), after.colours.end());
    std::vector<float> thresholds = after.thresholds;
    std::vector<uint32_t> spikes = before.spikes;
    std::vector<int16_t> retrieved(before.retrieved.begin(), before.retrieved.end());
    bioforage_msg_AgentTelemetry t{};
    t.robot_id = id_;
    t.cycle = learned_cycle_;
    t.tick = tick;
    dds::Borrow(&t.colours, colours);
    dds::Borrow(&t.thresholds, thresholds);
    dds::Borrow(&t.spikes, spikes);
    dds::Borrow(&t.retrieved, retrieved);
    telemetry_.Write(t);
  }

  void Send(int64_t tick, WheelSpeeds speeds) {
    bioforage_msg_MotorCommand c{};
    c.robot_id = id_;
    c.tick = tick;
    c.left_mps = speeds.left;
    c.right_mps = speeds.right;
    c.session = session_;
    commands_.Write(c);
  }

  void SaveState() {
    if (state_path_.empty()) return;
    const std::string tmp = state_path_ + ".tmp";
    {
      std::ofstream out(tmp, std::ios::trunc);
      out << brain_.SaveState();
      if (!out) {
        std::fprintf(stderr, "agent %d: cannot write %s\n", id_, tmp.c_str());
        return;
      }
    }
    std::filesystem::rename(tmp, state_path_);
  }

  const config::Experiment& cfg_;
  int id_;
  Brain brain_;
  std::string state_path_;
  dds::Participant participant_;
  dds::Topic<bioforage_msg_SensorFrame> frame_topic_;
  dds::Topic<bioforage_msg_Reward> reward_topic_;
  dds::Topic<bioforage_msg_MotorCommand> command_topic_;
  dds::Topic<bioforage_msg_AgentTelemetry> telemetry_topic_;
  dds::Reader<bioforage_msg_SensorFrame> frames_;
  dds::Reader<bioforage_msg_Reward> rewards_;
  dds::Writer<bioforage_msg_MotorCommand> commands_;
  dds::Writer<bioforage_msg_AgentTelemetry> telemetry_;
  dds::WaitSet waitset_;
  uint64_t session_ = 0;
  int64_t last_tick_ = -1;
  int learned_cycle_ = 0;
  std::map<int, int64_t> pending_rewards_;  // Rw cycle -> tick
};

int Main(int argc, char** argv) {
  InstallStopHandlers();
  return GuardedMain("agent", kUsage, [&] {
    const Flags flags(argc, argv, {"id", "config", "domain", "state"}, {});
    if (!flags.Has("id")) throw UsageError("--id is required");
    const config::Experiment cfg =
        flags.Has("config") ? LoadExperiment(flags.Get("config")) : DefaultExperiment();
    const int id = static_cast<int>(flags.GetInt("id", 0));
    if (id < 0 || id >= cfg.robots()) {
      throw UsageError("--id must be in 0.." + std::to_string(cfg.robots() - 1) +
                       " for this config's " + std::to_string(cfg.robots()) + " robots");
    }
    const int domain = DomainFlag(flags);
    AgentProcess agent(cfg, id, domain, flags.Get("state"));
    return agent.Run();
  });
}

}  // namespace
}  // namespace bioforage::agent

int main(int argc, char** argv) { return bioforage::agent::Main(argc, argv); }
