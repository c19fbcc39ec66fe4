// WorldSim: differential drive, collisions, distance and contact sensors, the target sensor,
// start placement and determinism.
#include "world/world_sim.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/colours.h"
#include "core/config.h"
#include "tests/util/test_util.h"

namespace bioforage::world {
namespace {

constexpr double kPi = std::numbers::pi;
// The default robot and physics (config.proto): 0.3 x 0.2 m, wheel base 0.2 m, top speed
// 0.4 m/s, wheel acceleration 4 m/s^2, control period 0.05 s in 4 substeps of 0.0125 s.
constexpr double kLength = 0.3, kWidth = 0.2, kWheelBase = 0.2, kAccel = 4.0;
constexpr double kPeriod = 0.05;
// Debian's Bullet stores poses in single precision (btScalar is float): about 1e-7 m and
// 1e-7 rad resolution, so "exact" comparisons of poses allow this much.
constexpr double kFloatTol = 1e-6;
// A heading integrated in float over a few hundred substeps gathers up to ~1e-7 rad per substep.
constexpr double kFloatAccumTol = 1e-5;

struct Start {
  double x, y, heading_deg;
};

// The retrieval rule before the leave move: a robot standing on the disc retrieves it at once.
constexpr char kOnDisc[] = "retrieval { rule: RETRIEVAL_ON_DISC }\n";

constexpr char kOneTarget[] = "target { colour: BLUE position { x: -1.2 y: 0.75 } }\n";

// A 3 m x 2 m arena with robots at the given starts and one blue target out of the way (or
// the targets given).
config::Experiment Arena(const std::vector<Start>& starts, const std::string& extra = "",
                         const std::string& targets = kOneTarget) {
  std::string text = "arena { name: \"T\" shape: RECTANGLE width_m: 3.0 height_m: 2.0 }\n" +
                     targets +
                     "sequence: \"B\"\n"
                     "robots: " +
                     std::to_string(starts.size()) + "\n";
  for (size_t i = 0; i < starts.size(); ++i) {
    text += "start { id: " + std::to_string(i) + " position { x: " + std::to_string(starts[i].x) +
            " y: " + std::to_string(starts[i].y) +
            " } heading_deg: " + std::to_string(starts[i].heading_deg) + " }\n";
  }
  config::Experiment e = ParseExperiment(text + extra, "test");
  // The body's physics itself: without the default's wheel slip (world_wheel_noise_test has it).
  e.mutable_robot()->set_wheel_speed_noise(0);
  return e;
}

void StepN(WorldSim* sim, int n) {
  for (int i = 0; i < n; ++i) sim->Step();
}

// An independent ray/rectangle computation: distance from (x, y) along angle a to the inner
// walls of a w x h arena centred on the origin.
double RayToWalls(double x, double y, double a, double w, double h) {
  const double c = std::cos(a), s = std::sin(a);
  double t = std::numeric_limits<double>::infinity();
  if (c > 1e-12) t = std::min(t, (w / 2 - x) / c);
  if (c < -1e-12) t = std::min(t, (-w / 2 - x) / c);
  if (s > 1e-12) t = std::min(t, (h / 2 - y) / s);
  if (s < -1e-12) t = std::min(t, (-h / 2 - y) / s);
  return t;
}

// Distance from a 0.3 x 0.2 m box's centre to its outline along local angle a.
double BodyEdge(double a) {
  const double c = std::abs(std::cos(a)), s = std::abs(std::sin(a));
  double d = std::numeric_limits<double>::infinity();
  if (c > 1e-12) d = std::min(d, kLength / 2 / c);
  if (s > 1e-12) d = std::min(d, kWidth / 2 / s);
  return d;
}

std::vector<std::pair<double, double>> Corners(const Pose2& p) {
  std::vector<std::pair<double, double>> out;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  for (auto [lx, ly] : {std::pair{0.15, 0.1}, {-0.15, 0.1}, {-0.15, -0.1}, {0.15, -0.1}}) {
    out.emplace_back(p.x + c * lx - s * ly, p.y + s * lx + c * ly);
  }
  return out;
}

// Depth of overlap of two robot footprints along the best separating axis (<= 0: apart).
double OverlapDepth(const Pose2& a, const Pose2& b) {
  const auto ca = Corners(a), cb = Corners(b);
  double depth = std::numeric_limits<double>::infinity();
  for (double th : {a.theta, a.theta + kPi / 2, b.theta, b.theta + kPi / 2}) {
    const double ux = std::cos(th), uy = std::sin(th);
    double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
    for (auto [x, y] : ca)
      amin = std::min(amin, x * ux + y * uy), amax = std::max(amax, x * ux + y * uy);
    for (auto [x, y] : cb)
      bmin = std::min(bmin, x * ux + y * uy), bmax = std::max(bmax, x * ux + y * uy);
    depth = std::min(depth, std::min(amax - bmin, bmax - amin));
  }
  return depth;
}

TEST(WorldSimTest, DrivingStraightCoversSpeedTimesTime) {
  // Tolerance: the only departure from v*T is the acceleration ramp from rest, which loses
  // v^2 / (2a) of distance in continuous time (subtracted below); stepping the wheel speed once
  // per substep changes that loss by at most v * dt_substep / 2 = 1.25 mm at 0.2 m/s. So 2 mm.
  for (double heading : {0.0, 30.0, -120.0}) {
    SCOPED_TRACE("heading " + std::to_string(heading));
    WorldSim sim(Arena({{0.0, 0.0, heading}}));
    const double v = 0.2;
    ASSERT_TRUE(sim.SetCommand(0, {v, v}));
    const int ticks = 40;  // 2 s: 0.4 m, well inside the arena from the centre
    StepN(&sim, ticks);
    const double expected = v * ticks * kPeriod - v * v / (2 * kAccel);
    const Pose2 p = sim.pose(0);
    const double th = heading * kPi / 180.0;
    const double along = p.x * std::cos(th) + p.y * std::sin(th);
    const double across = -p.x * std::sin(th) + p.y * std::cos(th);
    EXPECT_NEAR(along, expected, 0.002);
    EXPECT_NEAR(across, 0.0, kFloatTol);
    EXPECT_NEAR(std::remainder(p.theta - th, 2 * kPi), 0.0, kFloatTol);
    EXPECT_NEAR(sim.travelled(0), along, kFloatTol);
    EXPECT_DOUBLE_EQ(sim.sim_time(), ticks * kPeriod);
    EXPECT_EQ(sim.tick(), ticks);
  }
}

TEST(WorldSimTest, TurningInPlaceByACommandedAngle) {
  // Wheels at -v and +v turn at 2v / wheel_base rad/s. Starting and stopping each wheel at the
  // acceleration limit loses v^2 / (2a) of wheel travel on the way up and gains the same on the
  // way down (also substep by substep), so turning for N ticks and then stopping turns by
  // exactly rate * N * period, to float rounding (kFloatAccumTol). Choosing N for a
  // commanded angle quantises it to half a tick of turning.
  for (double v : {0.1, 0.13}) {
    const double rate = 2 * v / kWheelBase;
    for (double angle : {kPi / 4, kPi / 2, 0.9 * kPi}) {
      for (int dir : {1, -1}) {
        SCOPED_TRACE("v " + std::to_string(v) + " angle " + std::to_string(angle) + " dir " +
                     std::to_string(dir));
        WorldSim sim(Arena({{0.3, -0.2, 0.0}}));
        const int ticks = static_cast<int>(std::lround(angle / (rate * kPeriod)));
        sim.SetCommand(0, {-dir * v, dir * v});
        StepN(&sim, ticks);
        EXPECT_GT(std::abs(sim.pose(0).theta), 0.5 * angle);  // turning while commanded
        sim.SetCommand(0, {0, 0});
        StepN(&sim, 4);  // the wheels stop within v / a < 0.05 s
        const Pose2 p = sim.pose(0);
        EXPECT_NEAR(p.theta, dir * rate * ticks * kPeriod, kFloatAccumTol);
        EXPECT_NEAR(p.theta, dir * angle, rate * kPeriod / 2 + kFloatTol);
        // In place: the centre does not move.
        EXPECT_NEAR(p.x, 0.3, kFloatTol);
        EXPECT_NEAR(p.y, -0.2, kFloatTol);
        EXPECT_NEAR(sim.travelled(0), 0.0, kFloatTol);
      }
    }
  }
}

TEST(WorldSimTest, ACollisionStopsTheRobotAtTheWall) {
  WorldSim sim(Arena({{1.0, 0.0, 0.0}}));
  sim.SetCommand(0, {0.3, 0.3});
  double max_x = -1e9;
  for (int i = 0; i < 80; ++i) {  // 4 s at 0.3 m/s would be 1.2 m; the wall is 0.35 m ahead
    sim.Step();
    max_x = std::max(max_x, sim.pose(0).x);
  }
  const Pose2 p = sim.pose(0);
  // The front face (x + 0.15) rests on the wall's inner face at x = 1.5.
  EXPECT_NEAR(p.x + kLength / 2, 1.5, 0.005);
  EXPECT_LT(max_x + kLength / 2, 1.5 + 0.005);
  EXPECT_NEAR(p.y, 0.0, 0.005);
  EXPECT_NEAR(p.theta, 0.0, 0.01);
  // It keeps pushing: the front contact is on, the sides are not, D_C reads ~0.
  const SensorData s = sim.Sense(0);
  EXPECT_TRUE(s.contact[kCentre]);
  EXPECT_FALSE(s.contact[kLeft]);
  EXPECT_FALSE(s.contact[kRight]);
  EXPECT_LT(s.range_m[kCentre], 0.01);
  EXPECT_EQ(sim.contacts(0), s.contact);
  // Travelled counts only real motion: about 0.35 m, not 1.2 m.
  EXPECT_NEAR(sim.travelled(0), 0.35, 0.01);
}

// Backed flush against a wall (its rear face on the wall's inner face, x + 0.15 = 1.5), a robot
// whose command reverses while it turns loses the reverse part: it turns out of the wall instead
// of staying pinned (a turn about its centre would push a rear corner into the wall while its
// velocity pushes it in). No sensor reports the contact behind.
TEST(WorldSimTest, FlushAgainstAWallBehindAReversingTurnStillTurns) {
  // The pose a stalled run of the paper campaign ended in (A1-r4-BYVR-a1.0-s10, robot 0 from
  // tick 52160 on: x = 1.350, heading pi), pushed into the wall by its own reversing.
  WorldSim sim(Arena({{1.0, -0.5, 180.0}}));
  sim.Place(0, Pose2{1.5 - kLength / 2, -0.589, kPi}, WheelSpeeds{}, 0);
  sim.SetCommand(0, {-0.05, -0.25});  // what a back-off asks for: reverse, turning clockwise
  for (int i = 0; i < 40; ++i) sim.Step();
  const Pose2 p = sim.pose(0);
  EXPECT_GT(std::abs(std::remainder(p.theta - kPi, 2 * kPi)), 0.5) << p.theta;  // turned
  const double extent =
      kLength / 2 * std::abs(std::cos(p.theta)) + kWidth / 2 * std::abs(std::sin(p.theta));
  EXPECT_LT(p.x + extent, 1.5 + 0.005);  // and is still inside
  EXPECT_EQ(sim.contacts(0), (std::array<bool, 3>{false, false, false}));
}

TEST(WorldSimTest, AFastRobotDoesNotPassThroughTheWall) {
  // 3 m/s is 3.75 cm per substep against a 5 cm wall.
  WorldSim sim(
      Arena({{0.0, 0.0, 0.0}}, "robot { max_wheel_speed_mps: 3.0 max_wheel_accel_mps2: 100.0 }\n"));
  sim.SetCommand(0, {3.0, 3.0});
  for (int i = 0; i < 40; ++i) {
    sim.Step();
    ASSERT_LT(sim.pose(0).x + kLength / 2, 1.5 + 0.02) << "tick " << i;
  }
  EXPECT_NEAR(sim.pose(0).x + kLength / 2, 1.5, 0.02);
}

TEST(WorldSimTest, ObliqueHitSlidesButStaysInside) {
  WorldSim sim(Arena({{0.8, 0.0, 35.0}}));
  sim.SetCommand(0, {0.3, 0.3});
  for (int i = 0; i < 100; ++i) {
    sim.Step();
    for (auto [x, y] : Corners(sim.pose(0))) {
      ASSERT_LT(std::abs(x), 1.5 + 0.005) << "tick " << i;
      ASSERT_LT(std::abs(y), 1.0 + 0.005) << "tick " << i;
    }
  }
  EXPECT_TRUE(sim.Sense(0).contact[kCentre] || sim.Sense(0).contact[kLeft]);
}

TEST(WorldSimTest, ARobotPushingAnotherDoesNotPassThroughIt) {
  // Robot 0 drives into the back of robot 1, which holds still.
  WorldSim sim(Arena({{-0.8, 0.0, 0.0}, {-0.2, 0.0, 0.0}}));
  sim.SetCommand(0, {0.3, 0.3});
  bool touched = false;
  for (int i = 0; i < 60; ++i) {
    sim.Step();
    const Pose2 a = sim.pose(0), b = sim.pose(1);
    ASSERT_LT(OverlapDepth(a, b), 0.005) << "tick " << i;
    ASSERT_GT(b.x - a.x, kLength - 0.005) << "tick " << i;
    if (sim.Sense(0).contact[kCentre]) touched = true;
  }
  EXPECT_TRUE(touched);
  // Robot 1 was pushed forward, robot 0 is right behind it.
  EXPECT_GT(sim.pose(1).x, -0.2 + 0.1);
  EXPECT_NEAR(sim.pose(1).x - sim.pose(0).x, kLength, 0.01);
  // The pusher's front contact is on; the pushed robot's contact is at its rear (not sensed).
  const SensorData pushed = sim.Sense(1);
  EXPECT_FALSE(pushed.contact[kLeft] || pushed.contact[kCentre] || pushed.contact[kRight]);
}

TEST(WorldSimTest, HeadOnRobotsStopEachOther) {
  WorldSim sim(Arena({{-0.5, 0.0, 0.0}, {0.5, 0.0, 180.0}}));
  sim.SetCommand(0, {0.3, 0.3});
  sim.SetCommand(1, {0.3, 0.3});
  for (int i = 0; i < 80; ++i) {
    sim.Step();
    ASSERT_LT(OverlapDepth(sim.pose(0), sim.pose(1)), 0.005) << "tick " << i;
  }
  EXPECT_NEAR(sim.pose(0).x, -kLength / 2, 0.01);
  EXPECT_NEAR(sim.pose(1).x, kLength / 2, 0.01);
  EXPECT_TRUE(sim.Sense(0).contact[kCentre]);
  EXPECT_TRUE(sim.Sense(1).contact[kCentre]);
}

TEST(WorldSimTest, ContactsAreClassifiedByTheFaceTheyTouch) {
  // Robot 1 drives down into robot 0's left side.
  WorldSim sim(Arena({{0.0, 0.0, 0.0}, {0.0, 0.5, -90.0}}));
  sim.SetCommand(1, {0.2, 0.2});
  StepN(&sim, 40);
  const SensorData hit = sim.Sense(0);
  EXPECT_TRUE(hit.contact[kLeft]);
  EXPECT_FALSE(hit.contact[kCentre]);
  EXPECT_FALSE(hit.contact[kRight]);
  EXPECT_TRUE(sim.Sense(1).contact[kCentre]);
  // And from the other side, into the right.
  WorldSim sim2(Arena({{0.0, 0.0, 0.0}, {0.0, -0.5, 90.0}}));
  sim2.SetCommand(1, {0.2, 0.2});
  StepN(&sim2, 40);
  const SensorData hit2 = sim2.Sense(0);
  EXPECT_TRUE(hit2.contact[kRight]);
  EXPECT_FALSE(hit2.contact[kLeft]);
  EXPECT_FALSE(hit2.contact[kCentre]);
  // No contact without touching.
  const SensorData free = WorldSim(Arena({{0.0, 0.0, 0.0}})).Sense(0);
  EXPECT_FALSE(free.contact[kLeft] || free.contact[kCentre] || free.contact[kRight]);
}

TEST(WorldSimTest, DistanceSensorsReadTheWallDistance) {
  // Defaults: range 0.6 m, side rays at +-45 deg, three per side over 30 deg (30, 45, 60 deg),
  // distances from the body's outline along each ray.
  const double range = 0.6;
  for (const Start& st : std::vector<Start>{{1.0, 0.0, 0.0},
                                            {1.1, 0.6, 20.0},
                                            {-1.05, -0.55, -150.0},
                                            {0.0, 0.55, 90.0},
                                            {0.0, 0.0, 0.0}}) {
    SCOPED_TRACE("pose " + std::to_string(st.x) + "," + std::to_string(st.y) + "," +
                 std::to_string(st.heading_deg));
    WorldSim sim(Arena({st}));
    const SensorData s = sim.Sense(0);
    const double th = st.heading_deg * kPi / 180.0;
    auto expect = [&](double a) {
      return std::min(range, RayToWalls(st.x, st.y, th + a, 3.0, 2.0) - BodyEdge(a));
    };
    const double deg = kPi / 180.0;
    const double left = std::min({expect(30 * deg), expect(45 * deg), expect(60 * deg)});
    const double right = std::min({expect(-30 * deg), expect(-45 * deg), expect(-60 * deg)});
    EXPECT_NEAR(s.range_m[kCentre], expect(0.0), 0.01);
    EXPECT_NEAR(s.range_m[kLeft], left, 0.01);
    EXPECT_NEAR(s.range_m[kRight], right, 0.01);
  }
  // Out of reach reads exactly the maximum range.
  const SensorData far = WorldSim(Arena({{0.0, 0.0, 0.0}})).Sense(0);
  EXPECT_FLOAT_EQ(far.range_m[kCentre], 0.6f);
  EXPECT_FLOAT_EQ(far.range_m[kLeft], 0.6f);
  EXPECT_FLOAT_EQ(far.range_m[kRight], 0.6f);
}

TEST(WorldSimTest, DistanceSensorsSeeOtherRobots) {
  // Robot 1 0.55 m ahead, crosswise: its near face is 0.1 m before its centre.
  WorldSim sim(Arena({{0.0, 0.0, 0.0}, {0.55, 0.0, 90.0}}));
  const SensorData s = sim.Sense(0);
  EXPECT_NEAR(s.range_m[kCentre], 0.55 - 0.1 - kLength / 2, 0.01);
}

TEST(WorldSimTest, SameConfigAndSeedGiveBitIdenticalRuns) {
  const config::Experiment cfg =
      LoadExperiment(testing::SourceDir() + "/configs/arenas/A1.textproto");
  auto run = [&](std::vector<Pose2>* poses, std::vector<SensorData>* frames) {
    WorldSim sim(cfg);
    sim.SetActiveTarget(0);
    SensorData s;
    for (int t = 0; t < 400; ++t) {
      for (int r = 0; r < sim.num_robots(); ++r) {
        sim.Sense(r, &s);
        // A reactive driver that bumps into walls and robots: forward, turning away when near.
        WheelSpeeds w{0.3, 0.3};
        if (s.range_m[kCentre] < 0.15 || s.contact[kCentre]) w = {-0.15, 0.15};
        if (s.range_m[kLeft] < 0.1) w = {0.2, 0.0};
        if (r == 1 && t % 97 < 30) w = {0.4, 0.25};
        sim.SetCommand(r, w);
        if (t % 50 == 0) frames->push_back(s);
      }
      sim.Step();
      for (int r = 0; r < sim.num_robots(); ++r) poses->push_back(sim.pose(r));
    }
  };
  std::vector<Pose2> p1, p2;
  std::vector<SensorData> f1, f2;
  run(&p1, &f1);
  run(&p2, &f2);
  ASSERT_EQ(p1.size(), p2.size());
  EXPECT_EQ(std::memcmp(p1.data(), p2.data(), p1.size() * sizeof(Pose2)), 0);
  ASSERT_EQ(f1.size(), f2.size());
  for (size_t i = 0; i < f1.size(); ++i) {
    EXPECT_EQ(f1[i].rgb, f2[i].rgb);
    EXPECT_EQ(f1[i].range_m, f2[i].range_m);
    EXPECT_EQ(f1[i].contact, f2[i].contact);
  }
  // The run did move the robots (so the comparison means something).
  EXPECT_GT(std::hypot(p1.back().x - p1[0].x, p1.back().y - p1[0].y), 0.05);
}

TEST(WorldSimTest, SeededStartPosesAreValidAndDifferBetweenSeeds) {
  for (const char* arena : {"A1", "A2", "A3", "A4", "A5", "A6"}) {
    config::Experiment cfg = LoadExperiment(testing::SourceDir() + "/configs/arenas/" +
                                            std::string(arena) + ".textproto");
    std::vector<Pose2> previous;
    for (uint64_t seed = 1; seed <= 25; ++seed) {
      SCOPED_TRACE(std::string(arena) + " seed " + std::to_string(seed));
      cfg.set_seed(seed);
      const std::vector<Pose2> poses = StartPoses(cfg);
      ASSERT_EQ(poses.size(), 4u);
      const bool circle = cfg.arena().shape() == config::Arena::CIRCLE;
      for (size_t i = 0; i < poses.size(); ++i) {
        EXPECT_GT(poses[i].theta, -kPi);
        EXPECT_LE(poses[i].theta, kPi);
        for (auto [x, y] : Corners(poses[i])) {
          if (circle) {
            EXPECT_LT(std::hypot(x, y), 1.5);
          } else {
            EXPECT_LT(std::abs(x), 1.5);
            EXPECT_LT(std::abs(y), 1.0);
          }
        }
        for (const config::Target& t : cfg.target()) {
          EXPECT_GT(std::hypot(poses[i].x - t.position().x(), poses[i].y - t.position().y()),
                    t.radius_m() + std::hypot(kLength, kWidth) / 2);
        }
        for (size_t j = 0; j < i; ++j) EXPECT_LT(OverlapDepth(poses[i], poses[j]), 0.0);
      }
      if (!previous.empty()) {
        EXPECT_NE(std::memcmp(previous.data(), poses.data(), poses.size() * sizeof(Pose2)), 0);
      }
      previous = poses;
      // WorldSim uses these (as Bullet stores them).
      WorldSim sim(cfg);
      for (size_t i = 0; i < poses.size(); ++i) {
        EXPECT_NEAR(sim.pose(i).x, poses[i].x, kFloatTol);
        EXPECT_NEAR(sim.pose(i).y, poses[i].y, kFloatTol);
        EXPECT_NEAR(std::remainder(sim.pose(i).theta - poses[i].theta, 2 * kPi), 0, kFloatTol);
      }
    }
  }
}

TEST(WorldSimTest, ManyRobotsArePlacedOrARuntimeErrorSaysWhy) {
  config::Experiment cfg = LoadExperiment(testing::SourceDir() + "/configs/arenas/A1.textproto");
  cfg.set_robots(20);
  const std::vector<Pose2> poses = StartPoses(cfg);
  for (size_t i = 0; i < poses.size(); ++i) {
    for (size_t j = 0; j < i; ++j) EXPECT_LT(OverlapDepth(poses[i], poses[j]), 0.0);
  }
  // Four big targets leave no free floor for 10 robots: the config's validation, which draws
  // the same placement, refuses it at its robots line; built past the validation, WorldSim says
  // why.
  const std::string crowded_text =
      "arena { shape: RECTANGLE width_m: 1.6 height_m: 1.6 }\n"
      "target { colour: BLUE position { x: -0.4 y: -0.4 } radius_m: 0.38 }\n"
      "target { colour: YELLOW position { x: 0.4 y: -0.4 } radius_m: 0.38 }\n"
      "target { colour: RED position { x: 0.4 y: 0.4 } radius_m: 0.38 }\n"
      "target { colour: VIOLET position { x: -0.4 y: 0.4 } radius_m: 0.38 }\n"
      "robots: 10\n";
  try {
    ParseExperiment(crowded_text, "crowded");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("crowded:6: cannot place robot 0 of 10", 0), 0u)
        << e.what();
  }
  config::Experiment crowded;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(crowded_text, &crowded));
  crowded = WithDefaultsWritten(crowded);
  try {
    WorldSim sim(crowded);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot place robot"), std::string::npos) << e.what();
  }
}

TEST(WorldSimTest, ExplicitStartPosesAreHonoured) {
  config::Experiment cfg = LoadExperiment(testing::SourceDir() + "/configs/arenas/A6.textproto");
  cfg.set_robots(3);
  config::RobotStart* s = cfg.add_start();
  s->set_id(1);
  s->mutable_position()->set_x(0.25);
  s->mutable_position()->set_y(-0.3);
  s->set_heading_deg(135.0);
  ValidateExperiment(cfg, "test");
  WorldSim sim(cfg);
  EXPECT_NEAR(sim.pose(1).x, 0.25, kFloatTol);
  EXPECT_NEAR(sim.pose(1).y, -0.3, kFloatTol);
  EXPECT_NEAR(sim.pose(1).theta, 135.0 * kPi / 180.0, kFloatTol);
  for (int r : {0, 2}) EXPECT_LT(OverlapDepth(sim.pose(r), sim.pose(1)), 0.0);
}

TEST(WorldSimTest, CommandsBeyondTopSpeedOrNotFiniteAreClampedAndReported) {
  WorldSim sim(Arena({{0.0, 0.0, 0.0}}));
  EXPECT_TRUE(sim.SetCommand(0, {0.4, -0.4}));
  EXPECT_TRUE(sim.SetCommand(0, {0.1, 0.2}));
  EXPECT_FALSE(sim.SetCommand(0, {1.0, 0.2}));
  StepN(&sim, 5);
  EXPECT_DOUBLE_EQ(sim.wheel_speeds(0).left, 0.4);
  EXPECT_DOUBLE_EQ(sim.wheel_speeds(0).right, 0.2);
  EXPECT_FALSE(sim.SetCommand(0, {-7.0, std::numeric_limits<double>::quiet_NaN()}));
  StepN(&sim, 10);
  EXPECT_DOUBLE_EQ(sim.wheel_speeds(0).left, -0.4);
  EXPECT_DOUBLE_EQ(sim.wheel_speeds(0).right, 0.0);
  EXPECT_FALSE(sim.SetCommand(
      0, {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}));
  StepN(&sim, 10);
  EXPECT_DOUBLE_EQ(sim.wheel_speeds(0).left, 0.0);
  EXPECT_DOUBLE_EQ(sim.wheel_speeds(0).right, 0.0);
  // The pose stays finite whatever was commanded.
  EXPECT_TRUE(std::isfinite(sim.pose(0).x) && std::isfinite(sim.pose(0).theta));
  // Robots that do not exist.
  EXPECT_FALSE(sim.SetCommand(1, {0.1, 0.1}));
  EXPECT_FALSE(sim.SetCommand(-1, {0.1, 0.1}));
}

TEST(WorldSimTest, ADisabledRobotStops) {
  WorldSim sim(Arena({{-0.5, 0.0, 0.0}}));
  sim.SetCommand(0, {0.3, 0.3});
  StepN(&sim, 10);
  ASSERT_GT(sim.pose(0).x, -0.45);
  sim.SetEnabled(0, false);
  EXPECT_FALSE(sim.enabled(0));
  sim.SetCommand(0, {0.3, 0.3});  // ignored
  StepN(&sim, 2);                 // 0.1 s: the wheels stop within 0.3 / 4 = 0.075 s
  const Pose2 stopped = sim.pose(0);
  StepN(&sim, 20);
  EXPECT_EQ(sim.pose(0).x, stopped.x);
  EXPECT_EQ(sim.pose(0).y, stopped.y);
  EXPECT_EQ(sim.wheel_speeds(0).left, 0.0);
  // Enabled again, it waits for a new command.
  sim.SetEnabled(0, true);
  StepN(&sim, 5);
  EXPECT_EQ(sim.pose(0).x, stopped.x);
  sim.SetCommand(0, {0.3, 0.3});
  StepN(&sim, 5);
  EXPECT_GT(sim.pose(0).x, stopped.x + 0.03);
}

TEST(WorldSimTest, TargetSensorAndRobotsOnTheActiveTarget) {
  // A big blue disc at the origin; robot 1 starts further in than robot 0 meets it.
  // Under RETRIEVAL_ON_DISC, so that both stay allowed while the target stays active (under
  // the default rule the world counts a retrieval at every tick someone is on it, and the
  // retriever must leave before it retrieves again).
  WorldSim sim(Arena({{-0.7, 0.0, 0.0}, {0.5, 0.0, 180.0}, {1.0, 0.7, 0.0}}, kOnDisc,
                     "target { colour: BLUE position { x: 0.0 y: 0.0 } radius_m: 0.3 }\n"
                     "target { colour: YELLOW position { x: 1.0 y: -0.7 } }\n"));
  EXPECT_TRUE(sim.RobotsOnActiveTarget().empty());  // none active
  sim.SetActiveTarget(0);
  EXPECT_TRUE(sim.RobotsOnActiveTarget().empty());
  sim.SetCommand(0, {0.2, 0.2});
  sim.SetCommand(1, {0.2, 0.2});
  StepN(&sim, 60);  // they meet head-on with robot 0 at about -0.25 and robot 1 at 0.05
  EXPECT_EQ(sim.RobotsOnActiveTarget(), (std::vector<int>{1, 0}));
  // Two robots on one disc: the nearer (robot 1) retrieves it and it alone has the colour under
  // its target sensor (so it alone stores it in its STM); the supervisor credits it alone.
  EXPECT_EQ(sim.Sense(1).ground_colour, config::BLUE);
  EXPECT_EQ(sim.Sense(0).ground_colour, 0);
  EXPECT_EQ(sim.Sense(2).ground_colour, 0);
  // Only the active target is sensed.
  sim.SetActiveTarget(1);
  EXPECT_TRUE(sim.RobotsOnActiveTarget().empty());
  EXPECT_EQ(sim.Sense(0).ground_colour, 0);
  sim.SetActiveTarget(7);  // out of range: none
  EXPECT_EQ(sim.active_target(), -1);
}

TEST(WorldSimTest, ARobotTakenOutOfTheArenaIsNeitherSeenNorHitNorOnATarget) {
  // Robot 1 stands on the blue target 0.55 m ahead of robot 0.
  WorldSim sim(Arena({{0.0, 0.0, 0.0}, {0.55, 0.0, 90.0}}, kOnDisc,
                     "target { colour: BLUE position { x: 0.55 y: 0.0 } }\n"));
  sim.SetActiveTarget(0);
  ASSERT_EQ(sim.RobotsOnActiveTarget(), (std::vector<int>{1}));
  const SensorData before = sim.Sense(0);
  ASSERT_NEAR(before.range_m[kCentre], 0.55 - 0.1 - kLength / 2, 0.01);
  auto count = [](const SensorData& s, std::array<uint8_t, 3> rgb) {
    int n = 0;
    for (size_t i = 0; i + 2 < s.rgb.size(); i += 3) {
      n += s.rgb[i] == rgb[0] && s.rgb[i + 1] == rgb[1] && s.rgb[i + 2] == rgb[2];
    }
    return n;
  };
  ASSERT_GT(count(before, bioforage::kRobotRgb), 0);

  sim.SetEnabled(1, false);
  sim.SetPresent(1, false);
  EXPECT_FALSE(sim.present(1));
  EXPECT_TRUE(sim.RobotsOnActiveTarget().empty());
  const SensorData gone = sim.Sense(0);
  EXPECT_FLOAT_EQ(gone.range_m[kCentre], 0.6f);  // nothing ahead within range
  EXPECT_EQ(count(gone, bioforage::kRobotRgb), 0);
  // Robot 0 drives through where robot 1 stood.
  sim.SetCommand(0, {0.3, 0.3});
  StepN(&sim, 40);
  EXPECT_GT(sim.pose(0).x, 0.5);
  // Put back, robot 1 is where it was and on the target again once robot 0 has moved on.
  sim.SetCommand(0, {0.3, 0.3});
  StepN(&sim, 20);
  sim.SetPresent(1, true);
  sim.SetEnabled(1, true);
  EXPECT_NEAR(sim.pose(1).x, 0.55, 1e-6);
  EXPECT_EQ(sim.RobotsOnActiveTarget(), (std::vector<int>{1}));
}

// The enter rule (RETRIEVAL_ENTER, the travel reading): robot 1 stands on the disc when it
// becomes active; it retrieves it only after leaving it and coming back, and again only after
// leaving it again.
TEST(WorldSimTest, UnderTheEnterRuleARobotOnTheDiscMustLeaveAndComeBack) {
  WorldSim sim(Arena({{-1.0, 0.7, 0.0}, {0.0, 0.0, 0.0}}, "retrieval { rule: RETRIEVAL_ENTER }\n",
                     "target { colour: BLUE position { x: 0.0 y: 0.0 } radius_m: 0.1 }\n"));
  sim.SetActiveTarget(0);
  EXPECT_TRUE(sim.RobotsOnActiveTarget().empty());
  EXPECT_EQ(sim.Sense(1).ground_colour, 0);
  StepN(&sim, 5);  // standing still on it
  EXPECT_TRUE(sim.RobotsOnActiveTarget().empty());
  sim.SetCommand(1, {0.2, 0.2});  // forward off the disc (0.1 m at 0.2 m/s: under a second)
  StepN(&sim, 20);
  ASSERT_GT(sim.pose(1).x, 0.1);
  sim.SetCommand(1, {-0.2, -0.2});  // and back onto it
  for (int i = 0; i < 40 && sim.RobotsOnActiveTarget().empty(); ++i) sim.Step();
  ASSERT_EQ(sim.RobotsOnActiveTarget(), (std::vector<int>{1}));
  EXPECT_EQ(sim.Sense(1).ground_colour, config::BLUE);
  // The same target stays active (a sequence may activate it again): retrieved once, robot 1
  // must leave before it retrieves it again.
  sim.SetCommand(1, {0.0, 0.0});
  sim.Step();
  EXPECT_TRUE(sim.RobotsOnActiveTarget().empty());
  EXPECT_EQ(sim.Sense(1).ground_colour, 0);
}

}  // namespace
}  // namespace bioforage::world
