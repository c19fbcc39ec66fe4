// bench_pingpong: the bare DDS round trip of one lockstep tick, between two processes, with the
// project's own transport: the loopback Cyclone config of transport/dds.h, the SensorFrame and
// MotorCommand topics with their QoS and partition (transport/topics.h), a frame of the config's
// camera size, and the same waitset wake-up as the nodes. `ping` plays the world (writes frame k,
// waits for command k), `pong` an agent (answers each frame). No physics, no perception: what
// is left is the floor under a tick. `bioforage bench` starts both.
//
//   bench_pingpong pong --domain D
//   bench_pingpong ping --domain D [--count N] [--warmup W]
//       prints one line: "rtt_us MEDIAN p10 P10 p90 P90 n N" (a full round trip, microseconds)
//
// The batching trial (issue 12, docs/performance.md): with --agents A, ping plays a world of A
// robots and waits for A pongs (`pong --id I`, I < A) to answer each tick; by default it writes
// one frame per robot, each in its robot's partition (what the world does); with --batched it
// writes one sample per tick holding all A frames, which every pong reads.
//
// Reads / writes: bioforage_SensorFrame and bioforage_MotorCommand (partition robot<I>; with
// --batched the frames all in partition robot0).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "core/util/clock.h"
#include "process/flags.h"
#include "process/signals.h"
#include "transport/convert.h"

namespace bioforage {
namespace {

using std::chrono::milliseconds;

SensorData Frame(const config::Experiment& cfg) {
  SensorData f;
  f.width = cfg.sensors().camera_width_px();
  f.height = cfg.sensors().camera_height_px();
  f.rgb.assign(static_cast<size_t>(f.width) * f.height * 3, 128);
  return f;
}

struct Trial {
  int agents = 1;        // pongs answering each tick
  bool batched = false;  // one frames sample for all of them
};

int Pong(int domain, int id, const Trial& trial) {
  dds::Participant participant(domain);
  topics::Subscription<topics::SensorFrameTopic> frames(participant, trial.batched ? 0 : id);
  topics::Publication<topics::MotorCommandTopic> commands(participant, id);
  convert::Write(commands, MotorCommandMsg{id, -1, WheelSpeeds{}});  // hello
  const double deadline = NowSeconds() + 60.0;
  while (!StopRequested() && NowSeconds() < deadline) {
    frames.Wait(milliseconds(200));
    bool finished = false;
    frames.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds_sample_info_t&) {
      if (f == nullptr) return;
      if (f->finished) finished = true;
      convert::Write(commands, MotorCommandMsg{id, f->tick, WheelSpeeds{}});
    });
    if (finished) return kExitOk;
  }
  return kExitFailure;
}

// Waits until every pong's command with `tick` has come (-1: the hellos); false after `timeout`.
bool AwaitCommands(topics::PerRobotSubscription<topics::MotorCommandTopic>& commands,
                   dds::WaitSet& waitset, int agents, long long tick, double timeout_s) {
  int answered = 0;
  for (const double until = NowSeconds() + timeout_s; answered < agents;) {
    if (StopRequested() || NowSeconds() > until) return false;
    waitset.Wait(milliseconds(100));
    using Command = bioforage_msg_MotorCommand;
    commands.TakeAll(
        [&](int, const Command* c, const dds_sample_info_t&, const std::optional<Command>&) {
          if (c != nullptr && c->tick == tick) ++answered;
        });
  }
  return true;
}

int Ping(int domain, int count, int warmup, const Trial& trial) {
  const config::Experiment cfg = LoadConfigOrDefault("");
  SensorData frame = Frame(cfg);
  const size_t frame_bytes = frame.rgb.size();
  const int writers = trial.batched ? 1 : trial.agents;
  if (trial.batched) frame.rgb.resize(frame_bytes * trial.agents, 128);
  dds::Participant participant(domain);
  std::vector<std::unique_ptr<topics::Publication<topics::SensorFrameTopic>>> frames;
  for (int r = 0; r < writers; ++r) {
    frames.push_back(
        std::make_unique<topics::Publication<topics::SensorFrameTopic>>(participant, r));
  }
  topics::PerRobotSubscription<topics::MotorCommandTopic> commands(participant, trial.agents);
  dds::WaitSet waitset(participant);
  commands.AttachTo(waitset);
  // The pongs' hellos: discovery is done both ways.
  if (!AwaitCommands(commands, waitset, trial.agents, -1, 30.0)) {
    std::fprintf(stderr, "bench_pingpong: not all %d pongs on domain %d after 30 s\n", trial.agents,
                 domain);
    return kExitFailure;
  }
  std::vector<double> rtt;
  rtt.reserve(count);
  for (int k = 0; k < warmup + count; ++k) {
    frame.tick = k;
    const double t0 = NowSeconds();
    for (int r = 0; r < writers; ++r) convert::Write(*frames[r], r, 0, false, frame);
    if (!AwaitCommands(commands, waitset, trial.agents, k, 5.0)) {
      std::fprintf(stderr, "bench_pingpong: not every answer to tick %d\n", k);
      return kExitFailure;
    }
    if (k >= warmup) rtt.push_back(1e6 * (NowSeconds() - t0));
  }
  for (int r = 0; r < writers; ++r) {
    convert::Write(*frames[r], r, 0, true, frame);  // the pongs may go
    dds_wait_for_acks(frames[r]->handle(), DDS_SECS(2));
  }
  std::sort(rtt.begin(), rtt.end());
  auto at = [&](double q) { return rtt[static_cast<size_t>(q * (rtt.size() - 1))]; };
  std::printf("rtt_us %.1f p10 %.1f p90 %.1f n %zu bytes %zu\n", at(0.5), at(0.1), at(0.9),
              rtt.size(), frame.rgb.size());
  return kExitOk;
}

}  // namespace
}  // namespace bioforage

int main(int argc, char** argv) {
  using namespace bioforage;
  CLI::App app("bench_pingpong: the bare DDS round trip of one lockstep tick", "bench_pingpong");
  CommonFlags common;
  AddCommonFlags(app, "bench_pingpong", &common);
  std::string role;
  int domain = 0, count = 2000, warmup = 200, id = 0;
  Trial trial;
  app.add_option("role", role, "ping (the world's side, prints the figures) or pong")
      ->required()
      ->check(CLI::IsMember({"ping", "pong"}));
  AddDomainFlag(app, &domain);
  app.add_option("--count", count, "Round trips measured")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", warmup, "Round trips before measuring")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--agents", trial.agents, "ping: pongs that answer each tick (ids 0..A-1)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--id", id, "pong: its robot id (partition robot<ID>)")
      ->check(CLI::Range(0, 255))
      ->capture_default_str();
  app.add_flag("--batched", trial.batched,
               "One frames sample per tick for every pong instead of one per robot (both roles)");
  return RunApp(app, common, argc, argv, [&] {
    InstallStopHandlers();
    return role == "ping" ? Ping(domain, count, warmup, trial) : Pong(domain, id, trial);
  });
}
