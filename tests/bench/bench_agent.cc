// Prints the agent's costs: microseconds per Perception::Process and per Brain::Step on the
// default camera frame (64 x 32, a target blob in view), and the one-off construction time.
// Asserts nothing.
#include <chrono>
#include <cstdio>

#include "agent/brain.h"
#include "agent/perception.h"
#include "core/colours.h"
#include "core/config.h"

namespace {

using Clock = std::chrono::steady_clock;

double Micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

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
  constexpr int kPerceptionRuns = 20000;
  for (int i = 0; i < 100; ++i) perception.Process(frame, &percept);
  Clock::time_point t0 = Clock::now();
  for (int i = 0; i < kPerceptionRuns; ++i) perception.Process(frame, &percept);
  const double perception_us = Micros(Clock::now() - t0) / kPerceptionRuns;

  t0 = Clock::now();
  agent::Brain first(cfg, 0);
  const double construct_first_ms = Micros(Clock::now() - t0) / 1000.0;
  t0 = Clock::now();
  agent::Brain brain(cfg, 1);
  const double construct_ms = Micros(Clock::now() - t0) / 1000.0;

  constexpr int kSteps = 5000;
  for (int i = 0; i < 100; ++i) brain.Step(frame);
  t0 = Clock::now();
  double sink = 0;
  for (int i = 0; i < kSteps; ++i) sink += brain.Step(frame).left;
  const double step_us = Micros(Clock::now() - t0) / kSteps;

  std::printf("camera %d x %d px, %d colours, %d neuron steps per Step\n", frame.width,
              frame.height, static_cast<int>(colours.size()),
              static_cast<int>(
                  cfg.physics().control_period_s() * 1000.0 / cfg.brain().neuron_dt_ms() + 0.5));
  std::printf("perception:  %8.2f us per frame\n", perception_us);
  std::printf("Brain::Step: %8.2f us per control period (perception + network)\n", step_us);
  std::printf("Brain():     %8.1f ms first (calibration), %.1f ms with the calibration cached\n",
              construct_first_ms, construct_ms);
  return sink == 12345.678 ? 1 : 0;
}
