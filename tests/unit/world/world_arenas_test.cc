// The six arenas of the paper (configs/arenas/A1..A6): they load, A1 and A2 reproduce the
// paper's Table 1 distances, the targets keep clear of the walls, and robots can be placed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "core/colours.h"
#include "core/config.h"
#include "tests/util/test_util.h"
#include "world/world_sim.h"

namespace bioforage::world {
namespace {

config::Experiment Load(const std::string& name) {
  return LoadExperiment(testing::SourceDir() + "/configs/arenas/" + name + ".textproto");
}

const config::Target& ByLetter(const config::Experiment& cfg, char letter) {
  for (const config::Target& t : cfg.target()) {
    if (Info(t.colour()).letter == letter) return t;
  }
  ADD_FAILURE() << "no target " << letter;
  return cfg.target(0);
}

double Distance(const config::Experiment& cfg, char a, char b) {
  const config::Target& ta = ByLetter(cfg, a);
  const config::Target& tb = ByLetter(cfg, b);
  return std::hypot(ta.position().x() - tb.position().x(), ta.position().y() - tb.position().y());
}

// Smallest distance from a target centre to the arena's walls (their inner faces).
double WallClearance(const config::Experiment& cfg, const config::Target& t) {
  const double x = t.position().x(), y = t.position().y();
  if (cfg.arena().shape() == config::Arena::CIRCLE) {
    return cfg.arena().diameter_m() / 2 - std::hypot(x, y);
  }
  return std::min(cfg.arena().width_m() / 2 - std::abs(x),
                  cfg.arena().height_m() / 2 - std::abs(y));
}

TEST(WorldArenasTest, AllSixLoadWithFourTargetsAndTheirClass) {
  const std::map<std::string, std::string> classes = {{"A1", "asymmetric"},  {"A2", "asymmetric"},
                                                      {"A3", "competitive"}, {"A4", "competitive"},
                                                      {"A5", "symmetric"},   {"A6", "symmetric"}};
  for (const auto& [name, cls] : classes) {
    SCOPED_TRACE(name);
    const config::Experiment cfg = Load(name);
    EXPECT_EQ(cfg.arena().name(), name);
    EXPECT_EQ(cfg.arena().arena_class(), cls);
    EXPECT_EQ(cfg.sequence(), "B-Y-R-V");
    EXPECT_EQ(cfg.robots(), 4);
    ASSERT_EQ(cfg.target_size(), 4);
    for (const config::Target& t : cfg.target()) EXPECT_DOUBLE_EQ(t.radius_m(), 0.15);
    EXPECT_EQ(cfg.arena().shape(), name == "A5" ? config::Arena::CIRCLE : config::Arena::RECTANGLE);
    if (name == "A5") {
      EXPECT_DOUBLE_EQ(cfg.arena().diameter_m(), 3.0);
    } else {
      EXPECT_DOUBLE_EQ(cfg.arena().width_m(), 3.0);
      EXPECT_DOUBLE_EQ(cfg.arena().height_m(), 2.0);
    }
  }
}

TEST(WorldArenasTest, A1AndA2ReproduceThePapersDistances) {
  const std::map<std::string, std::map<std::string, double>> paper = {
      {"A1", {{"YV", 2.05}, {"RV", 2.03}, {"BY", 1.98}, {"BR", 2.49}, {"BV", 0.76}, {"YR", 1.53}}},
      {"A2", {{"BY", 0.65}, {"BR", 2.46}, {"BV", 1.28}, {"YR", 1.95}, {"YV", 1.41}, {"RV", 1.98}}}};
  for (const auto& [name, pairs] : paper) {
    const config::Experiment cfg = Load(name);
    ASSERT_EQ(pairs.size(), 6u);
    for (const auto& [pair, metres] : pairs) {
      EXPECT_NEAR(Distance(cfg, pair[0], pair[1]), metres, 0.01) << name << " " << pair;
    }
  }
}

TEST(WorldArenasTest, TheDefaultExperimentIsA1) {
  const config::Experiment a1 = Load("A1");
  const config::Experiment def = DefaultExperiment();
  EXPECT_EQ(def.arena().name(), "A1");
  ASSERT_EQ(def.target_size(), a1.target_size());
  for (int i = 0; i < a1.target_size(); ++i) {
    EXPECT_EQ(def.target(i).colour(), a1.target(i).colour());
    EXPECT_DOUBLE_EQ(def.target(i).position().x(), a1.target(i).position().x());
    EXPECT_DOUBLE_EQ(def.target(i).position().y(), a1.target(i).position().y());
  }
}

// configs/arenas/A1-five.textproto (the plateau's five robots): A1's four targets and a green fifth, clear of
// the others and of the walls, with five robots that can be placed.
TEST(WorldArenasTest, AOneWithAFifthTargetKeepsAOnesFour) {
  const config::Experiment a1 = Load("A1");
  const config::Experiment five = Load("A1-five");
  ASSERT_EQ(five.target_size(), 5);
  for (int i = 0; i < a1.target_size(); ++i) {
    EXPECT_EQ(five.target(i).colour(), a1.target(i).colour());
    EXPECT_DOUBLE_EQ(five.target(i).position().x(), a1.target(i).position().x());
    EXPECT_DOUBLE_EQ(five.target(i).position().y(), a1.target(i).position().y());
  }
  EXPECT_EQ(five.sequence(), "B-Y-R-V-G");
  EXPECT_EQ(five.robots(), 5);
  for (char other : {'B', 'Y', 'R', 'V'}) EXPECT_GT(Distance(five, 'G', other), 0.9) << other;
  EXPECT_GT(WallClearance(five, ByLetter(five, 'G')), 0.3);
  EXPECT_EQ(StartPoses(five).size(), 5u);
}

TEST(WorldArenasTest, CompetitiveArenasMoveYellowToTheMiddleOfBlueAndRed) {
  for (const auto& [comp, base] : {std::pair{"A3", "A1"}, std::pair{"A4", "A2"}}) {
    SCOPED_TRACE(comp);
    const config::Experiment c = Load(comp), b = Load(base);
    for (char l : {'B', 'R', 'V'}) {
      EXPECT_DOUBLE_EQ(ByLetter(c, l).position().x(), ByLetter(b, l).position().x());
      EXPECT_DOUBLE_EQ(ByLetter(c, l).position().y(), ByLetter(b, l).position().y());
    }
    EXPECT_NEAR(Distance(c, 'B', 'Y'), Distance(c, 'Y', 'R'), 0.001);
    EXPECT_NEAR(Distance(c, 'B', 'Y') + Distance(c, 'Y', 'R'), Distance(c, 'B', 'R'), 0.001);
    EXPECT_GT(std::abs(Distance(c, 'B', 'Y') - Distance(b, 'B', 'Y')), 0.2);  // Y did move
  }
}

TEST(WorldArenasTest, SymmetricArenasAreSymmetric) {
  for (const char* name : {"A5", "A6"}) {
    SCOPED_TRACE(name);
    const config::Experiment cfg = Load(name);
    // Consecutive targets of the sequence are equally far apart, and so are the diagonals.
    const std::string order = "BYRV";
    const double side = Distance(cfg, 'B', 'Y');
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(Distance(cfg, order[i], order[(i + 1) % 4]), side, 1e-9);
    }
    EXPECT_NEAR(Distance(cfg, 'B', 'R'), Distance(cfg, 'Y', 'V'), 1e-9);
    double cx = 0, cy = 0;
    for (const config::Target& t : cfg.target()) cx += t.position().x(), cy += t.position().y();
    EXPECT_NEAR(cx, 0, 1e-9);
    EXPECT_NEAR(cy, 0, 1e-9);
  }
}

TEST(WorldArenasTest, TargetsKeepARobotLengthFromTheWalls) {
  for (const char* name : {"A1", "A2", "A3", "A4", "A5", "A6"}) {
    const config::Experiment cfg = Load(name);
    for (const config::Target& t : cfg.target()) {
      // A1's distances admit no placement with every centre 0.3 m from the walls of a
      // 3 m x 2 m arena; its file documents the best one, 0.288 m (A3 inherits it).
      const bool a1_layout = std::string(name) == "A1" || std::string(name) == "A3";
      EXPECT_GE(WallClearance(cfg, t), a1_layout ? 0.288 : 0.3)
          << name << " " << Info(t.colour()).name;
      EXPECT_GE(WallClearance(cfg, t), t.radius_m()) << name;  // the disc is inside
    }
  }
}

TEST(WorldArenasTest, EachArenaRunsWithThreeAndFourRobots) {
  for (const char* name : {"A1", "A2", "A3", "A4", "A5", "A6"}) {
    for (int robots : {3, 4}) {
      SCOPED_TRACE(std::string(name) + " with " + std::to_string(robots));
      config::Experiment cfg = Load(name);
      cfg.set_robots(robots);
      ValidateExperiment(cfg, name);
      for (uint64_t seed : {1u, 2u, 3u}) {
        cfg.set_seed(seed);
        WorldSim sim(cfg);
        ASSERT_EQ(sim.num_robots(), robots);
        sim.SetActiveTarget(0);
        for (int r = 0; r < robots; ++r) sim.SetCommand(r, {0.3, 0.25 + 0.02 * r});
        for (int k = 0; k < 200; ++k) sim.Step();
        for (int r = 0; r < robots; ++r) {
          const Pose2 p = sim.pose(r);
          if (cfg.arena().shape() == config::Arena::CIRCLE) {
            EXPECT_LT(std::hypot(p.x, p.y), 1.5 - 0.09);
          } else {
            EXPECT_LT(std::abs(p.x), 1.5 - 0.09);
            EXPECT_LT(std::abs(p.y), 1.0 - 0.09);
          }
          EXPECT_GT(sim.travelled(r), 0.05);  // it drove (until a wall or a robot stopped it)
        }
      }
    }
  }
}

}  // namespace
}  // namespace bioforage::world
