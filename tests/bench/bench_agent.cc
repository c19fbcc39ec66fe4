// Prints the agent's costs: microseconds per Perception::Process, per ForagingNetwork::Step (the
// spiking network alone, one control period) and per Brain::Step (both) on the default camera
// frame (64 x 32, a target blob in view), and the one-off construction time. Each figure is
// the best and the median of 7 rounds (the machine is shared: the best is the cost, the median
// shows the noise). Asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#include "agent/brain.h"
#include "agent/network.h"
#include "agent/perception.h"
#include "core/colours.h"
#include "core/config.h"

namespace {

using Clock = std::chrono::steady_clock;

double Micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

struct Timing {
  double best_us;
  double median_us;
};

// Microseconds per call of `run` (after 100 warm-up calls): best and median of 7 rounds.
Timing Time(int calls, const std::function<void()>& run) {
  for (int i = 0; i < 100; ++i) run();
  std::vector<double> rounds;
  for (int r = 0; r < 7; ++r) {
    const Clock::time_point t0 = Clock::now();
    for (int i = 0; i < calls; ++i) run();
    rounds.push_back(Micros(Clock::now() - t0) / calls);
  }
  std::sort(rounds.begin(), rounds.end());
  return {rounds.front(), rounds[rounds.size() / 2]};
}

bioforage::SensorData Frame(const bioforage::config::Experiment& cfg) {
  bioforage::SensorData f;
  f.width = cfg.sensors().camera_width_px();
  f.height = cfg.sensors().camera_height_px();
  f.rgb.resize(static_cast<size_t>(f.width) * f.height * 3);
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      uint8_t* p = &f.rgb[3 * (static_cast<size_t>(y) * f.width + x)];
      const auto& c = y < f.height / 4 ? bioforage::kSkyRgb : bioforage::kFloorRgb;
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
  }
  // A blue blob straddling the left and centre thirds, a dark robot on the right.
  const auto& blue = bioforage::Info(bioforage::config::BLUE).rgb;
  for (int y = 12; y < 16; ++y) {
    for (int x = 16; x < 28; ++x) {
      uint8_t* p = &f.rgb[3 * (static_cast<size_t>(y) * f.width + x)];
      p[0] = blue[0];
      p[1] = blue[1];
      p[2] = blue[2];
    }
    for (int x = 48; x < 56; ++x) {
      uint8_t* p = &f.rgb[3 * (static_cast<size_t>(y) * f.width + x)];
      p[0] = p[1] = p[2] = bioforage::kRobotRgb[0];
    }
  }
  f.range_m = {0.6f, 0.6f, 0.6f};
  return f;
}

}  // namespace

int main() {
  using namespace bioforage;
  const config::Experiment cfg = DefaultExperiment();
  const SensorData frame = Frame(cfg);

  std::vector<int> colours;
  for (const auto& t : cfg.target()) colours.push_back(t.colour());
  agent::Perception perception(colours, agent::PerceptionParams::FromConfig(cfg));
  agent::Percept percept;
  const Timing perception_us = Time(5000, [&] { perception.Process(frame, &percept); });

  Clock::time_point t0 = Clock::now();
  agent::Brain first(cfg, 0);
  const double construct_first_ms = Micros(Clock::now() - t0) / 1000.0;
  t0 = Clock::now();
  agent::Brain brain(cfg, 1);
  const double construct_ms = Micros(Clock::now() - t0) / 1000.0;

  agent::ForagingNetwork network = brain.network();  // a copy, fed the frame's percept
  agent::NetworkInputs inputs;
  inputs.vision = percept.vision;
  inputs.target = percept.target;
  inputs.proximity = percept.proximity;
  inputs.contact = percept.contact;
  double sink = 0;
  const Timing network_us = Time(2000, [&] { sink += network.Step(inputs)[0]; });
  const Timing step_us = Time(2000, [&] { sink += brain.Step(frame).left; });

  std::printf("camera %d x %d px, %d colours, %d neuron steps per Step\n", frame.width,
              frame.height, static_cast<int>(colours.size()),
              static_cast<int>(
                  cfg.physics().control_period_s() * 1000.0 / cfg.brain().neuron_dt_ms() + 0.5));
  std::printf("%d neurons, %d synapse gates\n", network.net().size(), network.net().gates());
  std::printf("                          best   median (us)\n");
  std::printf("perception:           %8.2f %8.2f per frame\n", perception_us.best_us,
              perception_us.median_us);
  std::printf("ForagingNetwork::Step: %7.2f %8.2f per control period (network only)\n",
              network_us.best_us, network_us.median_us);
  std::printf("Brain::Step:          %8.2f %8.2f per control period (perception + network)\n",
              step_us.best_us, step_us.median_us);
  std::printf("Brain():     %8.1f ms first (calibration), %.1f ms with the calibration cached\n",
              construct_first_ms, construct_ms);
  return sink == 12345.678 ? 1 : 0;
}
