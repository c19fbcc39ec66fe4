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
// Reads / writes: bioforage_SensorFrame and bioforage_MotorCommand (both in partition robot0).
#include <algorithm>
#include <chrono>
#include <cstdio>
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

int Pong(int domain) {
  dds::Participant participant(domain);
  topics::Subscription<topics::SensorFrameTopic> frames(participant, 0);
  topics::Publication<topics::MotorCommandTopic> commands(participant);
  convert::Write(commands, MotorCommandMsg{0, -1, WheelSpeeds{}});  // hello
  const double deadline = NowSeconds() + 60.0;
  while (!StopRequested() && NowSeconds() < deadline) {
    frames.Wait(milliseconds(200));
    bool finished = false;
    frames.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds_sample_info_t&) {
      if (f == nullptr) return;
      if (f->finished) finished = true;
      convert::Write(commands, MotorCommandMsg{0, f->tick, WheelSpeeds{}});
    });
    if (finished) return kExitOk;
  }
  return kExitFailure;
}

int Ping(int domain, int count, int warmup) {
  const config::Experiment cfg = LoadConfigOrDefault("");
  SensorData frame = Frame(cfg);
  dds::Participant participant(domain);
  topics::Publication<topics::SensorFrameTopic> frames(participant, 0);
  topics::Subscription<topics::MotorCommandTopic> commands(participant);
  // The pong's hello: discovery is done both ways.
  bool up = false;
  for (const double until = NowSeconds() + 30.0; !up && NowSeconds() < until;) {
    if (StopRequested()) return kExitFailure;
    commands.Wait(milliseconds(100));
    commands.TakeAll([&](const bioforage_msg_MotorCommand* c, const dds_sample_info_t&) {
      if (c != nullptr && c->tick == -1) up = true;
    });
  }
  if (!up) {
    std::fprintf(stderr, "bench_pingpong: no pong on domain %d after 30 s\n", domain);
    return kExitFailure;
  }
  std::vector<double> rtt;
  rtt.reserve(count);
  for (int k = 0; k < warmup + count; ++k) {
    frame.tick = k;
    const double t0 = NowSeconds();
    convert::Write(frames, 0, 0, false, frame);
    for (bool answered = false; !answered;) {
      if (!commands.Wait(std::chrono::seconds(5))) {
        std::fprintf(stderr, "bench_pingpong: no answer to tick %d\n", k);
        return kExitFailure;
      }
      commands.TakeAll([&](const bioforage_msg_MotorCommand* c, const dds_sample_info_t&) {
        if (c != nullptr && c->tick == k) answered = true;
      });
    }
    if (k >= warmup) rtt.push_back(1e6 * (NowSeconds() - t0));
  }
  convert::Write(frames, 0, 0, true, frame);  // the pong may go
  dds_wait_for_acks(frames.handle(), DDS_SECS(2));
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
  int domain = 0, count = 2000, warmup = 200;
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
  return RunApp(app, common, argc, argv, [&] {
    InstallStopHandlers();
    return role == "ping" ? Ping(domain, count, warmup) : Pong(domain);
  });
}
