// bench_world: the world's cost per tick, split into physics (Step), camera rendering and
// distance rays, for 4 and 20 robots (or --robots N,M,...). Prints figures; asserts nothing.
//
//   bench_world [--config FILE] [--robots 4,20] [--ticks 3000]
//   bench_world --record FILE [--config FILE] [--robots N] [--cycles K]
//       writes a run record of a synthetic run (robots steered straight at the active target by
//       their ground-truth pose, nudged off obstacles) that `bioforage render` can draw; it is how
//       docs/img/a1.png is made.
//   bench_world --camera-png DIR [--config FILE]
//       saves every robot's camera frame at the start (scaled x8) for a look.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/colours.h"
#include "core/config.h"
#include "core/record_io.h"
#include "world/camera.h"
#include "world/world_sim.h"

namespace {

using bioforage::Pose2;
using bioforage::SensorData;
using bioforage::WheelSpeeds;
using bioforage::world::WorldSim;
namespace config = bioforage::config;
namespace record = bioforage::record;
using Clock = std::chrono::steady_clock;

double Us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

// Steers toward the active target; backs off and turns when blocked. Deterministic.
WheelSpeeds Drive(const WorldSim& sim, int r, const SensorData& s) {
  const config::Experiment& cfg = sim.config();
  const double b = cfg.robot().wheel_base_m();
  const int t = sim.active_target();
  if (t < 0) return {0.15, -0.15};
  if (s.contact[bioforage::kCentre] || s.range_m[bioforage::kCentre] < 0.03) {
    return (r % 2 == 0) ? WheelSpeeds{-0.15, 0.05} : WheelSpeeds{0.05, -0.15};
  }
  const Pose2 p = sim.pose(r);
  const double tx = cfg.target(t).position().x(), ty = cfg.target(t).position().y();
  const double e = std::remainder(std::atan2(ty - p.y, tx - p.x) - p.theta, 2 * std::numbers::pi);
  const double v = 0.3 * std::max(0.0, std::cos(e));
  double w = std::clamp(3.0 * e, -2.0, 2.0);
  if (s.range_m[bioforage::kLeft] < 0.08) w -= 1.0;
  if (s.range_m[bioforage::kRight] < 0.08) w += 1.0;
  return {v - w * b / 2, v + w * b / 2};
}

std::vector<int> ParseList(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

int Bench(config::Experiment cfg, const std::vector<int>& counts, int ticks) {
  std::printf("bench_world: arena %s, %d ticks per run, control period %.3f s, %d substeps\n",
              cfg.arena().name().c_str(), ticks, cfg.physics().control_period_s(),
              cfg.physics().substeps());
  std::printf("%7s %12s %12s %12s %12s %14s %14s %12s\n", "robots", "physics_us", "camera_us",
              "rays_us", "total_us", "camera_us/rob", "rays_us/rob", "ticks/s");
  for (int n : counts) {
    cfg.set_robots(n);
    WorldSim sim(cfg);
    const std::vector<int> seq = [&] {
      std::vector<int> s;
      for (config::Colour c : bioforage::ParseSequence(cfg.sequence())) {
        for (int i = 0; i < cfg.target_size(); ++i) {
          if (cfg.target(i).colour() == c) s.push_back(i);
        }
      }
      return s;
    }();
    size_t pos = 0;
    sim.SetActiveTarget(seq[pos]);
    std::vector<SensorData> frames(n);
    Clock::duration physics{}, camera{}, rays{};
    int retrievals = 0;
    for (int k = 0; k < ticks; ++k) {
      const auto t0 = Clock::now();
      for (int r = 0; r < n; ++r) sim.RenderCamera(r, &frames[r]);
      const auto t1 = Clock::now();
      for (int r = 0; r < n; ++r) sim.MeasureRanges(r, &frames[r]);
      const auto t2 = Clock::now();
      for (int r = 0; r < n; ++r) {
        frames[r].contact = sim.contacts(r);
        sim.SetCommand(r, Drive(sim, r, frames[r]));
      }
      const auto t3 = Clock::now();
      sim.Step();
      const auto t4 = Clock::now();
      camera += t1 - t0;
      rays += t2 - t1;
      physics += t4 - t3;
      if (!sim.RobotsOnActiveTarget().empty()) {
        ++retrievals;
        pos = (pos + 1) % seq.size();
        sim.SetActiveTarget(seq[pos]);
      }
    }
    const double ph = Us(physics) / ticks, ca = Us(camera) / ticks, ra = Us(rays) / ticks;
    const double total = ph + ca + ra;
    std::printf("%7d %12.1f %12.1f %12.1f %12.1f %14.2f %14.2f %12.0f   (%d retrievals)\n", n, ph,
                ca, ra, total, ca / n, ra / n, 1e6 / total, retrievals);
  }
  std::printf(
      "physics = WorldSim::Step (all substeps, contacts); camera = RenderCamera for every\n"
      "robot; rays = MeasureRanges (%d rays) for every robot; us per tick.\n",
      1 + 2 * cfg.sensors().rays_per_side());
  return 0;
}

int Record(config::Experiment cfg, const std::string& path, int robots, int cycles) {
  if (robots > 0) cfg.set_robots(robots);
  if (cycles > 0) cfg.set_cycles(cycles);
  bioforage::RecordWriter out(path);
  record::RecordEntry e;
  e.mutable_header()->set_format("bioforage-record/1");
  *e.mutable_header()->mutable_config() = cfg;
  out.Write(e);
  WorldSim sim(cfg);
  std::vector<int> seq;
  for (config::Colour c : bioforage::ParseSequence(cfg.sequence())) {
    for (int i = 0; i < cfg.target_size(); ++i) {
      if (cfg.target(i).colour() == c) seq.push_back(i);
    }
  }
  const int n = sim.num_robots();
  size_t pos = 0;
  int done = 0;
  double last_rw = 0;
  std::vector<double> at_cycle_start(n, 0.0);
  std::vector<int> retriever;
  sim.SetActiveTarget(seq[0]);
  auto poses = [&] { out.Write(PosesEntry(sim, done)); };
  const int64_t max_ticks = 200000;
  SensorData s;
  while (done < cfg.cycles() && sim.tick() < max_ticks) {
    if (sim.tick() % cfg.timing().record_pose_every() == 0) poses();
    for (int r = 0; r < n; ++r) {
      sim.Sense(r, &s);
      sim.SetCommand(r, Drive(sim, r, s));
    }
    sim.Step();
    const std::vector<int> on = sim.RobotsOnActiveTarget();
    if (on.empty()) continue;
    record::RecordEntry re;
    record::Retrieval* ret = re.mutable_retrieval();
    ret->set_tick(sim.tick());
    ret->set_sim_time(sim.sim_time());
    ret->set_cycle(done);
    ret->set_robot_id(on[0]);
    ret->set_target(seq[pos]);
    ret->set_colour(cfg.target(seq[pos]).colour());
    ret->set_sequence_pos(static_cast<int>(pos));
    out.Write(re);
    retriever.push_back(on[0]);
    if (++pos == seq.size()) {
      poses();
      ++done;
      record::RecordEntry ce;
      record::Cycle* c = ce.mutable_cycle();
      c->set_cycle(done);
      c->set_tick(sim.tick());
      c->set_sim_time(sim.sim_time());
      c->set_rw_time_s(sim.sim_time() - last_rw);
      for (int r = 0; r < n; ++r) {
        c->add_distance_m(sim.travelled(r) - at_cycle_start[r]);
        at_cycle_start[r] = sim.travelled(r);
      }
      for (int id : retriever) c->add_retriever(id);
      out.Write(ce);
      last_rw = sim.sim_time();
      retriever.clear();
      pos = 0;
    }
    sim.SetActiveTarget(seq[pos]);
  }
  poses();
  record::RecordEntry end;
  end.mutable_end()->set_cycles_completed(done);
  end.mutable_end()->set_ticks(sim.tick());
  end.mutable_end()->set_sim_time(sim.sim_time());
  end.mutable_end()->set_reason(done >= cfg.cycles() ? "cycles done" : "max ticks");
  out.Write(end);
  std::printf("wrote %s: %d cycles in %lld ticks (%.1f s simulated)\n", path.c_str(), done,
              static_cast<long long>(sim.tick()), sim.sim_time());
  return 0;
}

int CameraPngs(const config::Experiment& cfg, const std::string& dir) {
  WorldSim sim(cfg);
  sim.SetActiveTarget(0);
  for (int r = 0; r < sim.num_robots(); ++r) {
    const std::string path = dir + "/robot" + std::to_string(r) + ".png";
    if (bioforage::world::SaveCameraPng(sim.Sense(r), path, 8)) {
      std::printf("wrote %s\n", path.c_str());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path, record_path, png_dir, robots = "4,20";
  int ticks = 3000, cycles = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--config")
      config_path = value;
    else if (flag == "--robots")
      robots = value;
    else if (flag == "--ticks")
      ticks = std::max(1, std::atoi(value.c_str()));
    else if (flag == "--record")
      record_path = value;
    else if (flag == "--cycles")
      cycles = std::atoi(value.c_str());
    else if (flag == "--camera-png")
      png_dir = value;
    else {
      std::fprintf(stderr, "bench_world: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  try {
    const config::Experiment cfg = config_path.empty() ? bioforage::DefaultExperiment()
                                                       : bioforage::LoadExperiment(config_path);
    if (!record_path.empty()) {
      const std::vector<int> n = ParseList(robots);
      return Record(cfg, record_path, robots == "4,20" ? 0 : n.at(0), cycles);
    }
    if (!png_dir.empty()) return CameraPngs(cfg, png_dir);
    return Bench(cfg, ParseList(robots), ticks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_world: %s\n", e.what());
    return 1;
  }
}
