// The brain in a closed loop with a simulated robot written here: a kinematic differential
// drive and a synthetic camera that draws the target disc's colour where the disc lies on the
// floor in the 90 deg field of view (so at the target's bearing, and out of view once it is
// under the robot's nose, as in the world's camera). The brain approaches a visible target and
// reaches it; with none it rotates clockwise in steps of about 45 deg; once its thresholds for a
// colour are below I_ina = 14 it no longer approaches that colour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "agent/adaptation.h"
#include "agent/brain.h"
#include "agent/network.h"
#include "core/colours.h"
#include "core/config.h"

namespace bioforage::agent {
namespace {

constexpr double kPi = std::numbers::pi;

struct Disc {
  double x, y, r;
  int colour;
};

// The simulated robot and its sensors (no walls, no other robots: ranges at their maximum).
class SimRobot {
 public:
  explicit SimRobot(const config::Experiment& cfg)
      : w_(cfg.sensors().camera_width_px()),
        h_(cfg.sensors().camera_height_px()),
        fov_(cfg.sensors().camera_fov_deg() * kPi / 180.0),
        tilt_(cfg.sensors().camera_tilt_deg() * kPi / 180.0),
        cam_h_(cfg.sensors().camera_height_m()),
        forward_(cfg.robot().length_m() / 2.0),
        range_max_(cfg.sensors().range_max_m()),
        wheel_base_(cfg.robot().wheel_base_m()),
        vmax_(cfg.robot().max_wheel_speed_mps()),
        dt_(cfg.physics().control_period_s()) {}

  Pose2 pose;
  std::optional<Disc> target;
  double travelled = 0;
  // Optional rectangular arena walls at |x| = half_w, |y| = half_h (0: no walls). The distance
  // sensors then see them (D_C along the heading, D_L and D_R the nearest of three rays 30 deg
  // wide about +-45 deg, from the body's edge), contacts are set at the wall, and the body
  // cannot enter them (a move that would is cut to its translation or rotation, or dropped).
  double half_w = 0, half_h = 0;
  int contacts = 0;

  // The camera: a pinhole on the robot's front edge (length / 2 ahead of the centre),
  // cam_h_ above the floor, pitched tilt_ down, square pixels. Each pixel's 4 x 4 sub-rays
  // are cast onto the floor; a pixel takes the disc's colour if any of them lands in the disc
  // (so a distant disc, seen edge-on, still shows), else floor below the horizon, sky above.
  SensorData Sense() const {
    SensorData f;
    f.width = w_;
    f.height = h_;
    f.rgb.resize(static_cast<size_t>(w_) * h_ * 3);
    const float r = static_cast<float>(range_max_);
    f.range_m = {r, r, r};
    if (half_w > 0) {
      for (int side = 0; side < 3; ++side) {
        const double centre = side == kLeft ? kPi / 4 : (side == kRight ? -kPi / 4 : 0.0);
        double nearest = range_max_;
        for (int k = -1; k <= 1; ++k) {
          const double rel = centre + (side == kCentre ? 0.0 : k * 15.0 * kPi / 180.0);
          nearest = std::min(nearest, RayToWall(pose.theta + rel) - EdgeDistance(rel));
        }
        f.range_m[side] = static_cast<float>(std::max(0.0, nearest));
        f.contact[side] = nearest < 0.005;
      }
    }
    if (target && std::hypot(target->x - pose.x, target->y - pose.y) < target->r) {
      f.ground_colour = target->colour;
    }
    const double fpx = (w_ / 2.0) / std::tan(fov_ / 2.0);
    const double ct = std::cos(tilt_), st = std::sin(tilt_);
    const double cth = std::cos(pose.theta), sth = std::sin(pose.theta);
    const double cam_x = pose.x + forward_ * cth, cam_y = pose.y + forward_ * sth;
    for (int v = 0; v < h_; ++v) {
      for (int u = 0; u < w_; ++u) {
        bool disc = false, floor = false;
        for (int k = 0; k < 16 && !disc; ++k) {
          const double xc = (u + (k % 4 + 0.5) / 4.0 - w_ / 2.0) / fpx;  // right
          const double yc = (v + (k / 4 + 0.5) / 4.0 - h_ / 2.0) / fpx;  // down
          // Robot frame (x ahead, y left, z up): axis (ct, 0, -st), right (0, -1, 0),
          // down (-st, 0, -ct).
          const double rx = ct - st * yc, ry = -xc, rz = -st - ct * yc;
          if (rz >= 0) continue;  // above the horizon
          floor = true;
          const double t = cam_h_ / -rz;
          const double gx = cam_x + t * (rx * cth - ry * sth);
          const double gy = cam_y + t * (rx * sth + ry * cth);
          disc = target && std::hypot(gx - target->x, gy - target->y) < target->r;
        }
        Put(&f, u, v, disc ? Info(target->colour).rgb : (floor ? kFloorRgb : kSkyRgb));
      }
    }
    return f;
  }

  void Move(WheelSpeeds c) {
    const double l = std::clamp(c.left, -vmax_, vmax_), r = std::clamp(c.right, -vmax_, vmax_);
    const double v = (l + r) / 2.0, omega = (r - l) / wheel_base_;
    Pose2 next = pose;
    next.x += v * std::cos(pose.theta + omega * dt_ / 2.0) * dt_;
    next.y += v * std::sin(pose.theta + omega * dt_ / 2.0) * dt_;
    next.theta += omega * dt_;  // unwrapped, so that turning is summed
    if (!Inside(next)) {
      ++contacts;
      Pose2 slide = next, turn = pose;
      slide.theta = pose.theta;
      turn.theta = next.theta;
      next = Inside(slide) ? slide : (Inside(turn) ? turn : pose);
    }
    travelled += std::hypot(next.x - pose.x, next.y - pose.y);
    pose = next;
  }

  bool Inside(const Pose2& p) const {
    if (half_w <= 0) return true;
    for (double a : {0.15, -0.15}) {
      for (double b : {0.1, -0.1}) {
        const double x = p.x + a * std::cos(p.theta) - b * std::sin(p.theta);
        const double y = p.y + a * std::sin(p.theta) + b * std::cos(p.theta);
        if (std::abs(x) > half_w || std::abs(y) > half_h) return false;
      }
    }
    return true;
  }

  double DistanceToTarget() const { return std::hypot(target->x - pose.x, target->y - pose.y); }

 private:
  // Distance from the centre along world direction a to the nearest wall.
  double RayToWall(double a) const {
    const double dx = std::cos(a), dy = std::sin(a);
    double best = 1e9;
    if (dx > 1e-9) best = std::min(best, (half_w - pose.x) / dx);
    if (dx < -1e-9) best = std::min(best, (-half_w - pose.x) / dx);
    if (dy > 1e-9) best = std::min(best, (half_h - pose.y) / dy);
    if (dy < -1e-9) best = std::min(best, (-half_h - pose.y) / dy);
    return best;
  }
  // Distance from the centre to the edge of the 0.3 m x 0.2 m body along relative angle rel.
  static double EdgeDistance(double rel) {
    const double c = std::abs(std::cos(rel)), s = std::abs(std::sin(rel));
    return std::min(c > 1e-9 ? 0.15 / c : 1e9, s > 1e-9 ? 0.1 / s : 1e9);
  }

  void Put(SensorData* f, int x, int y, const std::array<uint8_t, 3>& c) const {
    uint8_t* p = &f->rgb[3 * (static_cast<size_t>(y) * w_ + x)];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
  int w_, h_;
  double fov_, tilt_, cam_h_, forward_, range_max_, wheel_base_, vmax_, dt_;
};

// Ticks until the robot's centre is on the target (the tick its target sensor shows it), or
// -1 within `limit` ticks.
int RunUntilReached(Brain* brain, SimRobot* robot, int limit) {
  for (int i = 0; i < limit; ++i) {
    const SensorData f = robot->Sense();
    const WheelSpeeds c = brain->Step(f);
    if (f.ground_colour != 0) return i;
    robot->Move(c);
  }
  return -1;
}

TEST(ClosedLoopTest, ApproachesAVisibleTargetAndReachesIt) {
  const config::Experiment cfg = DefaultExperiment();
  struct Case {
    double x, y;
  };
  // Ahead-left, right, far off to the left, near ahead.
  for (const Case& c : {Case{1.5, 0.5}, Case{0.6, -0.5}, Case{2.5, 1.5}, Case{0.5, 0.0}}) {
    Brain brain(cfg, 0);
    SimRobot robot(cfg);
    robot.target = Disc{c.x, c.y, 0.15, config::BLUE};
    const double start = robot.DistanceToTarget();
    const int ticks = RunUntilReached(&brain, &robot, 600);
    ASSERT_GE(ticks, 0) << "target at (" << c.x << ", " << c.y << ") not reached; robot at ("
                        << robot.pose.x << ", " << robot.pose.y << ")";
    // A fairly direct path at about the fixed speed (0.25 m/s): the distance to the disc's
    // edge in at most 1.5 times the time the straight line would take.
    const double path = start - 0.15;
    EXPECT_LT(robot.travelled, 1.4 * path + 0.1) << c.x << ", " << c.y;
    EXPECT_LT(ticks * 0.05, 1.5 * path / cfg.brain().forward_speed_mps() + 1.5)
        << c.x << ", " << c.y;
    // Reaching it puts the colour into the STM (from the target neuron T).
    EXPECT_TRUE(brain.adaptation().stm()[0]);
    EXPECT_FALSE(brain.adaptation().stm()[1]);
  }
}

TEST(ClosedLoopTest, FindsATargetBehindBySearching) {
  const config::Experiment cfg = DefaultExperiment();
  Brain brain(cfg, 0);
  SimRobot robot(cfg);
  robot.target = Disc{-1.2, 0.4, 0.15, config::YELLOW};
  const int ticks = RunUntilReached(&brain, &robot, 1200);
  ASSERT_GE(ticks, 0);
  EXPECT_LT(robot.pose.theta, -kPi / 2);  // it turned clockwise to find it
  EXPECT_TRUE(brain.adaptation().stm()[1]);
}

// The search on the spot as the paper reads (retrieval.search_forward_m 0, the default; the
// travel reading's forward move after each step is agent_network_test's
// SearchWithForwardMovesRotatesThenAdvances), under the rule RETRIEVAL_ON_DISC, without the
// default's leave move after a retrieval (leave_m 0), so that any move is an approach; the
// tests of the leave move set it.
config::Experiment OnTheSpot() {
  config::Experiment cfg = DefaultExperiment();
  cfg.mutable_retrieval()->set_search_forward_m(0);
  cfg.mutable_retrieval()->set_rule(config::Retrieval::RETRIEVAL_ON_DISC);
  cfg.mutable_retrieval()->set_leave_m(0);
  return cfg;
}

TEST(ClosedLoopTest, WithoutTargetRotatesClockwiseInStepsOfAbout45Degrees) {
  // The calibrated step itself, so without the default's spread of the angle (its own test is
  // agent_search_turns_test).
  config::Experiment cfg = OnTheSpot();
  cfg.mutable_brain()->set_search_turn_spread_deg(0);
  Brain brain(cfg, 0);
  SimRobot robot(cfg);
  std::vector<double> heading;
  for (int i = 0; i < 600; ++i) {  // 30 s
    heading.push_back(robot.pose.theta);
    robot.Move(brain.Step(robot.Sense()));
  }
  heading.push_back(robot.pose.theta);
  // Steps: runs of ticks turning by more than 2 deg (a rotation turns about 4 deg per tick),
  // separated by stillness (in which spike-count jitter of O_L against O_R may turn the robot
  // by a degree now and then).
  std::vector<double> steps;
  double step = 0;
  int still = 0;
  for (size_t i = 1; i < heading.size(); ++i) {
    const double d = (heading[i] - heading[i - 1]) * 180.0 / kPi;
    EXPECT_LT(d, 2.0) << "tick " << i << " turned counter-clockwise";
    if (std::abs(d) > 2.0) {
      step += d;
      still = 0;
    } else if (++still == 2 && step != 0) {
      steps.push_back(step);
      step = 0;
    }
  }
  ASSERT_GE(steps.size(), 20u);  // about one every 0.9 s
  for (size_t k = 0; k < steps.size(); ++k) {
    EXPECT_LT(steps[k], -38.0) << "step " << k;
    EXPECT_GT(steps[k], -52.0) << "step " << k;
  }
  double mean = 0;
  for (double s : steps) mean += s / steps.size();
  EXPECT_NEAR(mean, -cfg.brain().search_turn_deg(), 3.0);
  // On the spot.
  EXPECT_LT(std::hypot(robot.pose.x, robot.pose.y), 0.1);
}

TEST(ClosedLoopTest, NoLongerApproachesAColourBelowIina) {
  // Searching on the spot, so that any approach would be the colour's attraction.
  const config::Experiment cfg = OnTheSpot();
  Brain brain(cfg, 0);
  // Eleven rewards in which this robot retrieved yellow but never blue: blue at
  // 20 - 11 x 0.6 = 13.4 < 14, yellow at the top, 22.
  for (int k = 1; k <= 11; ++k) {
    SimRobot on_yellow(cfg);
    on_yellow.target = Disc{0.0, 0.0, 0.15, config::YELLOW};
    brain.Step(on_yellow.Sense());
    brain.OnReward(k);
  }
  ASSERT_NEAR(brain.thresholds()[0], 13.4, 1e-6);
  ASSERT_NEAR(brain.thresholds()[1], 22.0, 1e-6);

  SimRobot robot(cfg);
  robot.target = Disc{1.0, 0.0, 0.15, config::BLUE};  // straight ahead, 1 m
  double closest = robot.DistanceToTarget();
  for (int i = 0; i < 400; ++i) {
    const SensorData f = robot.Sense();
    ASSERT_EQ(f.ground_colour, 0) << "reached the unattractive blue at tick " << i;
    robot.Move(brain.Step(f));
    closest = std::min(closest, robot.DistanceToTarget());
  }
  EXPECT_GT(closest, 0.9);                  // it did not go for it
  EXPECT_LT(robot.pose.theta, -2.0 * kPi);  // it kept searching instead
  EXPECT_FALSE(brain.adaptation().stm()[0]);

  // The same robot still goes for yellow.
  SimRobot again(cfg);
  again.target = Disc{1.0, 0.0, 0.15, config::YELLOW};
  EXPECT_GE(RunUntilReached(&brain, &again, 400), 0);
}

TEST(ClosedLoopTest, InTheWalledArenaAvoidsWallsAndStillReachesTheTarget) {
  // The 3 m x 2 m arena: random start poses and target positions (targets at least 0.35 m
  // from the walls, as in the configs/arenas layouts). Walls near, in front or at the sides,
  // while approaching or searching, must not trap the robot.
  const config::Experiment cfg = DefaultExperiment();
  std::mt19937_64 rng(7);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  for (int i = 0; i < 30; ++i) {
    Brain brain(cfg, 0);
    SimRobot robot(cfg);
    robot.half_w = 1.5;
    robot.half_h = 1.0;
    do {
      robot.pose = {uniform(-1.3, 1.3), uniform(-0.8, 0.8), uniform(-kPi, kPi)};
    } while (!robot.Inside(robot.pose));
    double tx, ty;
    do {
      tx = uniform(-1.15, 1.15);
      ty = uniform(-0.65, 0.65);
    } while (std::hypot(tx - robot.pose.x, ty - robot.pose.y) < 0.5);
    robot.target = Disc{tx, ty, 0.15, config::BLUE};
    const Pose2 start = robot.pose;
    EXPECT_GE(RunUntilReached(&brain, &robot, 1200), 0)
        << "case " << i << ": from (" << start.x << ", " << start.y << ", " << start.theta
        << ") to (" << tx << ", " << ty << "), stopped at (" << robot.pose.x << ", " << robot.pose.y
        << ")";
  }
}

TEST(ClosedLoopTest, SameInputsSameTrajectory) {
  const config::Experiment cfg = DefaultExperiment();
  Brain a(cfg, 0), b(cfg, 0);
  SimRobot ra(cfg), rb(cfg);
  ra.target = rb.target = Disc{-0.5, 1.5, 0.15, config::RED};
  for (int i = 0; i < 300; ++i) {
    ra.Move(a.Step(ra.Sense()));
    rb.Move(b.Step(rb.Sense()));
    ASSERT_EQ(ra.pose.x, rb.pose.x);
    ASSERT_EQ(ra.pose.theta, rb.pose.theta);
  }
}

// The leave move (retrieval.leave_m, docs/model.md "Retrieval"): after a retrieval of its own
// the robot drives off the disc, about leave_m, then searches on the spot again.
TEST(ClosedLoopTest, TheLeaveMoveTakesItOffTheDiscThenItSearchesOnTheSpot) {
  config::Experiment cfg = OnTheSpot();
  cfg.mutable_retrieval()->set_leave_m(0.4);
  Brain brain(cfg, 0);
  SimRobot robot(cfg);
  robot.pose = {-1.137, -0.658, -0.342};
  robot.target = Disc{-1.1975, -0.7119, 0.15, config::BLUE};
  ASSERT_GE(RunUntilReached(&brain, &robot, 600), 0);
  robot.target.reset();  // retrieved: the next target is elsewhere, out of sight
  robot.travelled = 0;
  for (int i = 0; i < 60; ++i) robot.Move(brain.Step(robot.Sense()));
  EXPECT_GT(robot.travelled, 0.4);  // off the disc (radius 0.15) and on
  EXPECT_LT(robot.travelled, 1.0);
  const double theta = robot.pose.theta;
  robot.travelled = 0;
  for (int i = 0; i < 340; ++i) robot.Move(brain.Step(robot.Sense()));
  EXPECT_LT(robot.travelled, 0.3);               // on the spot
  EXPECT_LT(robot.pose.theta, theta - 2 * kPi);  // a full turn, clockwise, in 45 deg steps
}

// The escape (retrieval.escape_after_turns, docs/model.md "The escape"): with nothing to see, a
// full turn of rotations on the spot, then a move of about escape_m forward, then another turn.
TEST(ClosedLoopTest, WithTheEscapeAFruitlessFullTurnEndsInAMoveForward) {
  config::Experiment cfg = OnTheSpot();
  cfg.mutable_retrieval()->set_escape_after_turns(8);
  cfg.mutable_retrieval()->set_escape_m(0.4);
  Brain brain(cfg, 0);
  ASSERT_GE(brain.network().e(), 0);
  SimRobot robot(cfg);
  for (int i = 0; i < 120; ++i) robot.Move(brain.Step(robot.Sense()));  // 6 s: turning
  EXPECT_LT(std::hypot(robot.pose.x, robot.pose.y), 0.05);              // on the spot
  EXPECT_LT(robot.pose.theta, -1.5 * kPi);
  robot.travelled = 0;
  for (int i = 0; i < 160; ++i) robot.Move(brain.Step(robot.Sense()));  // 8 s more
  EXPECT_GT(std::hypot(robot.pose.x, robot.pose.y), 0.3);               // it left the spot
  EXPECT_LT(robot.travelled, 0.6);  // one escape, about escape_m
}

// A leave move that ends against a wall gives way to the back-off: the forward neuron F, driven
// hard by the target neuron just before, falls silent once the contact ahead inhibits it (before
// the guard IzhikevichParams::v_min it could fire at every step for good and push the robot
// into the wall: the stalls when the leave move was new).
TEST(ClosedLoopTest, ALeaveMoveIntoAWallEndsInABackOff) {
  config::Experiment cfg = OnTheSpot();
  cfg.mutable_retrieval()->set_leave_m(0.4);
  Brain brain(cfg, 0);
  const ForagingNetwork& n = brain.network();
  double right = 0;
  for (int i = 0; i < 160; ++i) {
    SensorData f;
    f.range_m = {0.6f, 0.6f, 0.6f};
    if (i >= 5 && i < 8) f.ground_colour = config::BLUE;
    if (i >= 25) {
      f.range_m = {0, 0, 0};
      f.contact = {false, true, false};
    }
    const WheelSpeeds w = brain.Step(f);
    if (i >= 45) {
      EXPECT_EQ(n.last_tick_spikes(n.f()), 0u) << "tick " << i;
      right += w.right;
    }
  }
  EXPECT_LT(right / 115, -0.1);  // backing off (turning right)
}

// Flush against a wall it faces (all three contacts, every range 0): the contact ahead wins over
// the side ones (IO_C inhibits IO_L and IO_R, w_ioc_ios), so the robot backs off instead of
// pivoting into the wall on one wheel, which a box against a wall cannot do.
TEST(ClosedLoopTest, FlushAgainstAWallItBacksOff) {
  Brain brain(OnTheSpot(), 0);
  const ForagingNetwork& n = brain.network();
  SensorData f;
  f.range_m = {0, 0, 0};
  f.contact = {true, true, true};
  double left = 0, right = 0;
  for (int i = 0; i < 60; ++i) {
    const WheelSpeeds w = brain.Step(f);
    if (i < 10) continue;
    EXPECT_EQ(n.last_tick_spikes(n.io(0)), 0u) << "tick " << i;
    EXPECT_EQ(n.last_tick_spikes(n.io(2)), 0u) << "tick " << i;
    EXPECT_GT(n.last_tick_spikes(n.io(1)), 0u) << "tick " << i;
    left += w.left / 50;
    right += w.right / 50;
  }
  EXPECT_LT(right, -0.15);
  EXPECT_LT(left, 0.0);
}

}  // namespace
}  // namespace bioforage::agent
