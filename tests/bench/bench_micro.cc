// bench_micro: Google Benchmark micro-benchmarks of the hot functions of a tick, the figures
// behind docs/performance.md's per-stage costs. Prints; asserts nothing.
//
//   bench_micro [--benchmark_filter=Camera] [--config-dir configs/bench]
//
// Team sizes 4, 16 and 64 use configs/bench/teamN.textproto when found (the bench's arenas),
// else the default experiment with that many robots in a proportionally larger arena.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "agent/brain.h"
#include "agent/network.h"
#include "agent/perception.h"
#include "core/config.h"
#include "world/camera.h"
#include "world/world_sim.h"

namespace {

using bioforage::SensorData;
using bioforage::config::Experiment;

std::string g_config_dir = "configs/bench";

Experiment Team(int robots) {
  const std::string path = g_config_dir + "/team" + std::to_string(robots) + ".textproto";
  if (std::filesystem::exists(path)) return bioforage::LoadExperiment(path);
  Experiment cfg = bioforage::DefaultExperiment();
  const double scale = std::sqrt(robots / 4.0);
  cfg.set_robots(robots);
  cfg.mutable_arena()->set_width_m(cfg.arena().width_m() * scale);
  cfg.mutable_arena()->set_height_m(cfg.arena().height_m() * scale);
  for (auto& t : *cfg.mutable_target()) {
    t.mutable_position()->set_x(t.position().x() * scale);
    t.mutable_position()->set_y(t.position().y() * scale);
  }
  return cfg;
}

// One robot's camera frame, every robot of the team in turn.
void BM_CameraRender(benchmark::State& state) {
  const Experiment cfg = Team(static_cast<int>(state.range(0)));
  bioforage::world::WorldSim sim(cfg);
  sim.SetActiveTarget(0);
  bioforage::world::Camera camera(cfg);
  std::vector<uint8_t> rgb(static_cast<size_t>(camera.width()) * camera.height() * 3);
  int r = 0;
  for (auto _ : state) {
    camera.Render(sim.poses(), r, 0, rgb.data());
    benchmark::DoNotOptimize(rgb.data());
    r = (r + 1) % cfg.robots();
  }
}
BENCHMARK(BM_CameraRender)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);

// One robot's distance rays.
void BM_Rays(benchmark::State& state) {
  const Experiment cfg = Team(static_cast<int>(state.range(0)));
  bioforage::world::WorldSim sim(cfg);
  SensorData out;
  int r = 0;
  for (auto _ : state) {
    sim.MeasureRanges(r, &out);
    benchmark::DoNotOptimize(out.range_m);
    r = (r + 1) % cfg.robots();
  }
}
BENCHMARK(BM_Rays)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);

// One control period of Bullet for the whole team, wheels turning.
void BM_PhysicsStep(benchmark::State& state) {
  const Experiment cfg = Team(static_cast<int>(state.range(0)));
  bioforage::world::WorldSim sim(cfg);
  for (int r = 0; r < cfg.robots(); ++r) sim.SetCommand(r, {0.05, 0.04});
  for (auto _ : state) sim.Step();
}
BENCHMARK(BM_PhysicsStep)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);

// A whole WorldSim::Sense (camera, rays, contacts) of one robot.
void BM_Sense(benchmark::State& state) {
  const Experiment cfg = Team(static_cast<int>(state.range(0)));
  bioforage::world::WorldSim sim(cfg);
  sim.SetActiveTarget(0);
  SensorData out;
  int r = 0;
  for (auto _ : state) {
    sim.Sense(r, &out);
    benchmark::DoNotOptimize(out.rgb.data());
    r = (r + 1) % cfg.robots();
  }
}
BENCHMARK(BM_Sense)->Arg(4)->Arg(64)->Unit(benchmark::kMicrosecond);

// Perception of a real rendered frame (robot 0 of 4, the blue target active).
void BM_Perception(benchmark::State& state) {
  const Experiment cfg = Team(4);
  bioforage::world::WorldSim sim(cfg);
  sim.SetActiveTarget(0);
  const SensorData frame = sim.Sense(0);
  std::vector<int> colours;
  for (const auto& t : cfg.target()) colours.push_back(t.colour());
  bioforage::agent::Perception perception(colours,
                                          bioforage::agent::PerceptionParams::FromConfig(cfg));
  bioforage::agent::Percept percept;
  for (auto _ : state) {
    perception.Process(frame, &percept);
    benchmark::DoNotOptimize(percept.vision.data());
  }
}
BENCHMARK(BM_Perception)->Unit(benchmark::kMicrosecond);

// A whole control period of the brain (perception, network, read-out) on that frame.
void BM_BrainStep(benchmark::State& state) {
  const Experiment cfg = Team(4);
  bioforage::world::WorldSim sim(cfg);
  sim.SetActiveTarget(0);
  const SensorData frame = sim.Sense(0);
  bioforage::agent::Brain brain(cfg, 0);
  for (auto _ : state) benchmark::DoNotOptimize(brain.Step(frame));
}
BENCHMARK(BM_BrainStep)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--config-dir") g_config_dir = argv[i + 1];
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
