#include "world/checkpoint.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/util/atomic_file.h"

namespace bioforage::world {

WorldCheckpoint MakeCheckpoint(const WorldSim& sim, int cycle) {
  WorldCheckpoint cp;
  cp.set_tick(sim.tick());
  cp.set_cycle(cycle);
  cp.set_active_target(sim.active_target());
  cp.set_seed(sim.config().seed());
  for (int r = 0; r < sim.num_robots(); ++r) {
    RobotCheckpoint* rc = cp.add_robot();
    const Pose2 p = sim.pose(r);
    const WheelSpeeds w = sim.wheel_speeds(r);
    rc->set_robot_id(r);
    rc->set_x(p.x);
    rc->set_y(p.y);
    rc->set_theta(p.theta);
    rc->set_travelled_m(sim.travelled(r));
    rc->set_wheel_left(w.left);
    rc->set_wheel_right(w.right);
    rc->set_enabled(sim.enabled(r));
    rc->set_present(sim.present(r));
  }
  return cp;
}

void ApplyCheckpoint(const WorldCheckpoint& cp, WorldSim* sim) {
  if (cp.seed() != sim->config().seed() || cp.robot_size() != sim->num_robots()) {
    throw std::invalid_argument("the checkpoint is of another run (seed " +
                                std::to_string(cp.seed()) + ", " + std::to_string(cp.robot_size()) +
                                " robots)");
  }
  for (const RobotCheckpoint& rc : cp.robot()) {
    sim->SetPresent(rc.robot_id(), rc.present());
    sim->SetEnabled(rc.robot_id(), rc.enabled());
    sim->Place(rc.robot_id(), Pose2{rc.x(), rc.y(), rc.theta()},
               WheelSpeeds{rc.wheel_left(), rc.wheel_right()}, rc.travelled_m());
  }
  sim->SetTick(cp.tick());
  sim->SetActiveTarget(cp.active_target());
}

void SaveCheckpoint(const std::string& path, const WorldCheckpoint& cp) {
  std::string bytes;
  if (!cp.SerializeToString(&bytes)) throw std::runtime_error("cannot encode the checkpoint");
  WriteFileAtomically(path, bytes);
}

std::optional<WorldCheckpoint> LoadCheckpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  WorldCheckpoint cp;
  if (!in || !cp.ParseFromString(s.str())) {
    throw std::runtime_error(path + ": not a world checkpoint");
  }
  return cp;
}

}  // namespace bioforage::world
