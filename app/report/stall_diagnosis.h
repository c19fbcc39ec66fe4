// Why a stalled run stalled, named from its record alone: the config (arena, targets, robot
// body, I_ina), every robot's thresholds after the last Rw (its telemetry) and the poses of the
// run's last minute, which the supervisor writes into a stalled run's record
// (record.proto `stall_poses`, supervisor/pose_trail.h) and compaction keeps. The causes, in the
// order they are tried (docs/model.md, "The stall detector"):
//
// - unattracted: no live robot is attracted by the active colour (every live robot's
//   g_a V_th < I_ina for it), so nobody looks for it.
// - occlusion: every robot the active colour attracts searches (kTurningDeg or more of turning),
//   and the segment from its centre to the active disc's centre crosses another robot's body
//   (length x width of config.robot, at its pose) in at least kBlockedShare of the samples: it
//   never sees the disc, or only in spells too short to reach it.
// - blind spot: every attracted robot is occluded as above or turns about one spot (its centre
//   within kOnTheSpotM of where it ends) closer to the disc's edge than the nearest floor its
//   camera sees (core/camera_view.h): the disc beside it never enters its view; one at least is
//   blind. (Under the enter rule, a robot standing on or beside a disc it has not entered.)
// - pinned: every attracted robot is occluded, blind or pinned: it neither moves nor turns
//   (within kStillM and under kTurningDeg) with a corner of its body within kWallGapM of a wall;
//   at least one is pinned.
// - undiagnosed: anything else, or a record without the poses; the text gives the facts.
#ifndef BIOFORAGE_APP_REPORT_STALL_DIAGNOSIS_H_
#define BIOFORAGE_APP_REPORT_STALL_DIAGNOSIS_H_

#include <string>
#include <vector>

#include "app/runs/measures.h"
#include "app/runs/records.h"

namespace bioforage::report {

// m: the most a robot searching on the spot strays over the poses: a body length (the rotations
// on the spot drift by a few cm, and a robot nudged by its neighbour by more).
inline constexpr double kOnTheSpotM = 0.3;
inline constexpr double kStillM = 0.05;       // m: the most a pinned robot moves
inline constexpr double kTurningDeg = 90.0;   // deg turned over the poses: it searches
inline constexpr double kBlockedShare = 0.5;  // share of the samples with the sight blocked
inline constexpr double kWallGapM = 0.02;     // m between a body corner and a wall: touching

struct StallDiagnosis {
  enum class Cause { kOcclusion, kUnattracted, kBlind, kPinned, kUndiagnosed };
  Cause cause = Cause::kUndiagnosed;
  int cycles = 0;              // the Rw the run reached
  std::string active;          // the active colour's letter at the end, "" if unknown
  std::vector<int> attracted;  // the live robots the active colour attracts
  int occluder = -1;           // occlusion: the robot on the first attracted robot's sight
  std::string text;            // the cause with its facts, one sentence
};

// "occlusion", "unattracted", "blind spot", "pinned", "undiagnosed".
std::string CauseName(StallDiagnosis::Cause cause);

// The cause of a stalled run's stall. `metrics` is AnalyseRun(record) (its learned thresholds).
StallDiagnosis DiagnoseStall(const campaign::RunRecord& record,
                             const campaign::RunMetrics& metrics);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_STALL_DIAGNOSIS_H_
