// The cause of a stalled run, named from synthetic records whose scene is known: the occlusion
// trap, the blind spot beside a disc, no robot attracted, a robot pinned against a wall, and what
// is left undiagnosed (also a record without the poses of its last minute); compaction keeps
// those poses; the report lists every stalled run with its cause.
#include "app/report/stall_diagnosis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "app/report/analyse.h"
#include "app/report/claims.h"
#include "app/report/stalls.h"
#include "app/runs/records.h"
#include "core/config.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage::report {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::ScratchDir;
using Cause = StallDiagnosis::Cause;

struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// A three-robot run on the default arena (A1: B Y R V) stalled at Rw 36 with yellow active.
struct Scene {
  std::vector<std::vector<float>> thresholds = {{22, 5, 0, 0}, {0, 3.2f, 22, 22}, {0, 19.1f, 0, 0}};
  std::function<Pose(int robot, int sample)> pose;
  bool stall_poses = true;
  std::string reason = "stalled";
};

constexpr int kCycles = 36;
constexpr int kSamples = 240;  // 60 s at 0.25 s

// The yellow disc of the default arena, and the point `d` m from `from` towards it.
const Pose kYellow{-0.6353, 0.7119};
Pose Towards(Pose from, double d) {
  const double n = std::hypot(kYellow.x - from.x, kYellow.y - from.y);
  return {from.x + d * (kYellow.x - from.x) / n, from.y + d * (kYellow.y - from.y) / n};
}

// The occlusion trap: robot 2 (yellow's specialist) turns on the spot at (0.5, 0); robot 0,
// idle, turns on the spot 0.4 m from it on the line to the disc; robot 1 turns far away.
Pose Occlusion(int robot, int i) {
  const Pose specialist{0.5, 0.0};
  const Pose where = robot == 2   ? specialist
                     : robot == 0 ? Towards(specialist, 0.4)
                                  : Pose{-1, -0.5};
  return {where.x, where.y, 0.2 * i + robot};
}

// Writes DIR/runs/<id>/run.pb; returns its path.
std::string WriteRun(const std::string& dir, const std::string& id, const Scene& s) {
  config::Experiment c = DefaultExperiment();
  c.set_robots(3);
  c.set_cycles(300);
  c.mutable_brain()->set_alpha(0.5);
  c.set_seed(2);
  const fs::path run_dir = fs::path(dir) / "runs" / id;
  fs::create_directories(run_dir);
  const std::string path = (run_dir / "run.pb").string();
  RecordWriter w(path);
  record::RecordEntry e;
  *e.mutable_header()->mutable_config() = c;
  w.Write(e);
  for (int k = 1; k <= kCycles; ++k) {
    e.Clear();
    e.mutable_poses()->set_tick(k * 100);
    w.Write(e);
    e.Clear();
    e.mutable_retrieval()->set_tick(k * 100);
    w.Write(e);
    e.Clear();
    e.mutable_cycle()->set_cycle(k);
    e.mutable_cycle()->set_rw_time_s(20);
    for (int r : {0, 2, 1, 1}) e.mutable_cycle()->add_retriever(r);
    w.Write(e);
  }
  for (int r = 0; r < 3; ++r) {
    e.Clear();
    record::Telemetry* t = e.mutable_telemetry();
    t->set_robot_id(r);
    t->set_cycle(kCycles);
    for (int col : {config::BLUE, config::YELLOW, config::RED, config::VIOLET}) {
      t->add_colour(static_cast<config::Colour>(col));
    }
    for (float v : s.thresholds[static_cast<size_t>(r)]) t->add_threshold(v);
    w.Write(e);
  }
  for (int i = 0; s.stall_poses && i < kSamples; ++i) {
    e.Clear();
    record::Poses* p = e.mutable_stall_poses();
    p->set_tick(40000 + 5 * i);
    p->set_sim_time(2000 + 0.25 * i);
    p->set_active_target(1);  // yellow
    p->set_cycle(kCycles);
    for (int r = 0; r < 3; ++r) {
      const Pose q = s.pose(r, i);
      record::RobotPose* rp = p->add_robot();
      rp->set_robot_id(r);
      rp->set_x(q.x);
      rp->set_y(q.y);
      rp->set_theta(q.theta);
      rp->set_alive(true);
    }
    w.Write(e);
  }
  e.Clear();
  e.mutable_end()->set_cycles_completed(kCycles);
  e.mutable_end()->set_reason(s.reason);
  w.Write(e);
  return path;
}

StallDiagnosis Diagnose(const Scene& s) {
  ScratchDir dir("stall-diagnosis");
  const campaign::RunRecord rec =
      campaign::ReadRunRecord(WriteRun(dir.path(), "A1-r3-BYRV-a0.5-s2", s));
  return DiagnoseStall(rec, campaign::AnalyseRun(rec));
}

TEST(StallDiagnosisTest, TheSpecialistTurningOnTheSpotBehindAnIdleRobotIsTheOcclusionTrap) {
  Scene s;
  s.pose = Occlusion;
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kOcclusion) << d.text;
  EXPECT_EQ(d.cycles, kCycles);
  EXPECT_EQ(d.active, "Y");
  EXPECT_EQ(d.attracted, std::vector<int>{2});
  EXPECT_EQ(d.occluder, 0);
  EXPECT_EQ(
      d.text,
      "occlusion: robot 2, the only robot attracted by yellow (Y) (threshold 19.1), turns "
      "on the spot at (0.50, 0.00) (within 0.00 m), 1.34 m from the disc; robot 0 stands on its "
      "line of sight in 100 % of the last 60 s (moving at most 0.00 m)");
}

// Nudged or drifting by less than a body length, the specialist still searches about one spot.
TEST(StallDiagnosisTest, ASpecialistDriftingWithinABodyLengthBehindTheIdleRobotIsStillOccluded) {
  Scene s;
  s.pose = [](int robot, int i) {
    if (robot != 2) return Occlusion(robot, i);
    const Pose drifted = Towards({0.5, 0.0}, -0.2 * i / (kSamples - 1));  // away from the disc
    return Pose{drifted.x, drifted.y, 0.2 * i};
  };
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kOcclusion) << d.text;
  EXPECT_NE(d.text.find("(within 0.20 m), 1.54 m from the disc; robot 0 stands"), std::string::npos)
      << d.text;
}

// Blocked by one idle robot, then by another after a move in a spell of clear view: still the
// trap, although the specialist went farther than a body length.
TEST(StallDiagnosisTest, ASpecialistBlockedAgainAfterAMoveIsStillOccluded) {
  Scene s;
  s.pose = [](int robot, int i) {
    const Pose start{0.5, 0.0};
    const Pose moved = Towards(start, 0.6);
    const Pose self = i < kSamples / 2 ? start : moved;
    if (robot == 2) return Pose{self.x, self.y, 0.2 * i};
    if (robot == (i < kSamples / 2 ? 0 : 1)) {
      const Pose q = Towards(self, 0.4);
      return Pose{q.x, q.y, 0.2 * i};
    }
    return Pose{-1.0, -0.6 + 0.3 * robot, 0.2 * i};
  };
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kOcclusion) << d.text;
  EXPECT_NE(d.text.find("searches, its sight clear only in spells, at"), std::string::npos)
      << d.text;
  EXPECT_NE(d.text.find("(within 0.60 m)"), std::string::npos) << d.text;
}

// Under the enter rule: a specialist that stopped beside the disc turns on the spot, and the
// floor within 0.29 m ahead of its centre never enters its camera's view.
TEST(StallDiagnosisTest, ASpecialistTurningBesideTheDiscIsInTheBlindSpot) {
  Scene s;
  s.pose = [](int robot, int i) {
    if (robot == 2) return Pose{kYellow.x + 0.2, kYellow.y, 0.2 * i};  // 0.05 m from the edge
    return Pose{-1.0 + 0.3 * robot, -0.6, 0.2 * i};
  };
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kBlind) << d.text;
  EXPECT_EQ(CauseName(d.cause), "blind spot");
  EXPECT_NE(d.text.find("blind spot: robot 2, the only robot attracted by yellow (Y) (threshold "
                        "19.1), turns on the spot at (-0.44, 0.71) (within 0.00 m), 0.05 m from "
                        "the disc's edge: its camera sees the floor only 0.29 m or more ahead"),
            std::string::npos)
      << d.text;
  s.pose = [](int robot, int i) {  // on the disc (under the enter rule it is not retrieved so)
    if (robot == 2) return Pose{kYellow.x + 0.04, kYellow.y, 0.2 * i};
    return Pose{-1.0 + 0.3 * robot, -0.6, 0.2 * i};
  };
  const StallDiagnosis on = Diagnose(s);
  EXPECT_EQ(on.cause, Cause::kBlind) << on.text;
  EXPECT_NE(on.text.find("(within 0.00 m), on the disc, 0.04 m from its centre: its camera sees"),
            std::string::npos)
      << on.text;
}

// Farther from the disc than the camera's nearest floor, a robot turning in the open with
// nothing on its line of sight is not in the blind spot.
TEST(StallDiagnosisTest, ASpecialistTurningInTheOpenIsNotBlind) {
  Scene s;
  s.pose = [](int robot, int i) {
    if (robot == 2) return Pose{kYellow.x + 0.6, kYellow.y, 0.2 * i};  // 0.45 m from the edge
    return Pose{-1.0 + 0.3 * robot, -0.6, 0.2 * i};
  };
  EXPECT_EQ(Diagnose(s).cause, Cause::kUndiagnosed);
}

TEST(StallDiagnosisTest, NoLiveRobotAttractedByTheActiveColour) {
  Scene s;
  s.pose = Occlusion;
  s.thresholds[2][1] = 12.6f;
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kUnattracted) << d.text;
  EXPECT_TRUE(d.attracted.empty());
  EXPECT_EQ(d.text,
            "no live robot is attracted by yellow (Y): every live robot's threshold for it is "
            "below I_ina = 14 (robot 0 5.0, robot 1 3.2, robot 2 12.6)");
}

TEST(StallDiagnosisTest, ASpecialistThatStandsStillAgainstAWallIsPinned) {
  Scene s;
  s.pose = [](int robot, int i) {
    if (robot == 2) return Pose{1.346, 0.5, 0.0};  // its front corners 4 mm from the wall x = 1.5
    return Pose{-1.0 + 0.3 * robot, -0.6, 0.2 * i};
  };
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kPinned) << d.text;
  EXPECT_NE(d.text.find("pinned against a wall: robot 2, the only robot attracted by yellow (Y) "
                        "(threshold 19.1), stands against a wall at (1.35, 0.50) (a corner "
                        "0.004 m from it)"),
            std::string::npos)
      << d.text;
}

TEST(StallDiagnosisTest, ASpecialistThatKeepsMovingIsUndiagnosedWithTheFacts) {
  Scene s;
  s.pose = [](int robot, int i) {
    if (robot == 2) return Pose{0.5 * std::cos(0.05 * i), 0.5 * std::sin(0.05 * i), 0.05 * i};
    return Pose{-1.0 + 0.3 * robot, -0.6, 0.2 * i};
  };
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kUndiagnosed) << d.text;
  EXPECT_NE(d.text.find("undiagnosed: robot 2, the only robot attracted by yellow (Y) (threshold "
                        "19.1), at "),
            std::string::npos)
      << d.text;
  EXPECT_NE(d.text.find("moved at most 1.00 m"), std::string::npos) << d.text;
}

TEST(StallDiagnosisTest, ARecordWithoutTheLastPosesSaysSo) {
  Scene s;
  s.stall_poses = false;
  const StallDiagnosis d = Diagnose(s);
  EXPECT_EQ(d.cause, Cause::kUndiagnosed);
  EXPECT_EQ(d.active, "");
  EXPECT_NE(d.text.find("keeps no poses of the run's last minute"), std::string::npos) << d.text;
}

TEST(StallDiagnosisTest, CompactionKeepsAStalledRunsLastPoses) {
  ScratchDir dir("stall-compact");
  Scene s;
  s.pose = Occlusion;
  const std::string path = WriteRun(dir.path(), "A1-r3-BYRV-a0.5-s2", s);
  const auto before = fs::file_size(path);
  ASSERT_TRUE(campaign::CompactRecord(path));
  EXPECT_LT(fs::file_size(path), before);
  int poses = 0, retrievals = 0, stall_poses = 0;
  ASSERT_TRUE(ReadRecord(path, [&](const record::RecordEntry& e) {
    poses += e.has_poses();
    retrievals += e.has_retrieval();
    stall_poses += e.has_stall_poses();
  }));
  EXPECT_EQ(poses, 0);
  EXPECT_EQ(retrievals, 0);
  EXPECT_EQ(stall_poses, kSamples);
  const campaign::RunRecord rec = campaign::ReadRunRecord(path);
  EXPECT_EQ(rec.stall_poses.size(), static_cast<size_t>(kSamples));
  EXPECT_EQ(DiagnoseStall(rec, campaign::AnalyseRun(rec)).cause, Cause::kOcclusion);
}

TEST(StallDiagnosisTest, TheReportListsEveryStalledRunWithItsCause) {
  ScratchDir dir("stall-report");
  Scene trap;
  trap.pose = Occlusion;
  WriteRun(dir.path(), "A1-r3-BYRV-a0.5-s2", trap);
  Scene old = trap;
  old.stall_poses = false;
  WriteRun(dir.path(), "A1-r3-BYRV-a0.5-s3", old);
  Scene max_time = trap;
  max_time.stall_poses = false;
  max_time.reason = "max sim time";
  WriteRun(dir.path(), "A1-r3-BYRV-a0.5-s4", max_time);  // ended early, not stalled
  const ReportInput input = CollectRuns({dir.path()});
  ASSERT_EQ(input.runs.size(), 3u);
  EXPECT_EQ(input.stopped_by_time, 3);
  const nlohmann::json stalled = StallsJson(input);
  ASSERT_EQ(stalled.size(), 2u);
  EXPECT_EQ(stalled[0].at("id"), "A1-r3-BYRV-a0.5-s2");
  EXPECT_EQ(stalled[0].at("rw"), kCycles);
  EXPECT_EQ(stalled[0].at("active"), "Y");
  EXPECT_EQ(stalled[0].at("cause"), "occlusion");
  EXPECT_EQ(stalled[1].at("cause"), "undiagnosed");
  const std::string md = StallsMarkdown(input);
  EXPECT_NE(md.find("2 of the 3 complete runs were ended by the stall detector"), std::string::npos)
      << md;
  EXPECT_NE(md.find("1 occlusion, 1 undiagnosed"), std::string::npos) << md;
  EXPECT_NE(md.find("| A1-r3-BYRV-a0.5-s2 | 36 | Y | occlusion | occlusion: robot 2,"),
            std::string::npos)
      << md;
  const nlohmann::json claims = nlohmann::json::parse(ClaimsJson(EvaluateClaims(input), input));
  EXPECT_EQ(claims.at("ended_early"), 3);
  EXPECT_EQ(claims.at("stalled"), stalled);
}

}  // namespace
}  // namespace bioforage::report
