#include "app/report/stall_diagnosis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "app/runs/format.h"
#include "core/arena.h"
#include "core/camera_view.h"
#include "core/colours.h"
#include "core/metrics.h"

namespace bioforage::report {
namespace {

using campaign::Num;
using campaign::RunMetrics;
using campaign::RunRecord;

constexpr double kPi = 3.14159265358979323846;

struct Point {
  double x = 0.0;
  double y = 0.0;
};

// The robot body's half sizes (config.robot).
struct Body {
  double hl = 0.15;
  double hw = 0.1;
};

const record::RobotPose* PoseOf(const record::Poses& sample, int robot) {
  for (const record::RobotPose& p : sample.robot()) {
    if (p.robot_id() == robot) return &p;
  }
  return nullptr;
}

// Whether the segment a-b crosses the body at pose p (Liang-Barsky in the body's frame).
bool Crosses(Point a, Point b, const record::RobotPose& p, const Body& body) {
  const double c = std::cos(p.theta());
  const double s = std::sin(p.theta());
  const auto local = [&](Point q) {
    const double dx = q.x - p.x();
    const double dy = q.y - p.y();
    return Point{c * dx + s * dy, -s * dx + c * dy};
  };
  const Point u = local(a);
  const Point v = local(b);
  const std::array<double, 2> from = {u.x, u.y};
  const std::array<double, 2> along = {v.x - u.x, v.y - u.y};
  const std::array<double, 2> half = {body.hl, body.hw};
  double t0 = 0.0;
  double t1 = 1.0;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(along[k]) < 1e-12) {
      if (std::abs(from[k]) > half[k]) return false;
      continue;
    }
    double ta = (-half[k] - from[k]) / along[k];
    double tb = (half[k] - from[k]) / along[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

double DistanceToFace(Point q, const WallFace& f) {
  const double dx = f.x1 - f.x0;
  const double dy = f.y1 - f.y0;
  const double len2 = dx * dx + dy * dy;
  const double t =
      len2 > 0 ? std::clamp(((q.x - f.x0) * dx + (q.y - f.y0) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(q.x - (f.x0 + t * dx), q.y - (f.y0 + t * dy));
}

// The smallest distance from a corner of the body at p to a wall's inner face.
double WallGap(const record::RobotPose& p, const Body& body, const std::vector<WallFace>& walls) {
  const double c = std::cos(p.theta());
  const double s = std::sin(p.theta());
  double gap = std::numeric_limits<double>::infinity();
  for (const double l : {-body.hl, body.hl}) {
    for (const double w : {-body.hw, body.hw}) {
      const Point corner{p.x() + c * l - s * w, p.y() + s * l + c * w};
      for (const WallFace& f : walls) gap = std::min(gap, DistanceToFace(corner, f));
    }
  }
  return gap;
}

// What the poses say about one robot the active colour attracts.
struct Facts {
  int robot = -1;
  double threshold = 0.0;
  Point at;               // its centre at the last sample
  double disc_m = 0.0;    // from there to the active disc's centre
  double edge_m = 0.0;    // from there to the active disc's nearest edge (0 on the disc)
  double near_m = 0.0;    // the nearest floor its camera sees, ahead of its centre
  double spread_m = 0.0;  // the farthest it was from `at` over the samples
  double turned_deg = 0.0;
  double blocked = 0.0;  // share of the samples whose sight line another robot's body crosses
  int occluder = -1;     // the robot that crosses it most often
  double occluder_spread_m = 0.0;
  double wall_gap_m = std::numeric_limits<double>::infinity();

  bool Turning() const { return spread_m <= kOnTheSpotM && turned_deg >= kTurningDeg; }
  // Searching (turning), wherever it went in short spells of a clear view.
  bool Occluded() const { return turned_deg >= kTurningDeg && blocked >= kBlockedShare; }
  bool Blind() const { return Turning() && edge_m < near_m; }
  bool Pinned() const {
    return spread_m <= kStillM && turned_deg < kTurningDeg && wall_gap_m <= kWallGapM;
  }
};

// How far a robot strayed from its last position, and how much it turned, over the samples.
void Motion(const std::vector<record::Poses>& samples, int robot, double* spread_m,
            double* turned_deg) {
  *spread_m = 0.0;
  *turned_deg = 0.0;
  const record::RobotPose* end = PoseOf(samples.back(), robot);
  if (end == nullptr) return;
  const record::RobotPose* before = nullptr;
  for (const record::Poses& s : samples) {
    const record::RobotPose* p = PoseOf(s, robot);
    if (p == nullptr) continue;
    *spread_m = std::max(*spread_m, std::hypot(p->x() - end->x(), p->y() - end->y()));
    if (before != nullptr) {
      *turned_deg += std::abs(std::remainder(p->theta() - before->theta(), 2 * kPi)) * 180 / kPi;
    }
    before = p;
  }
}

Facts FactsOf(const RunRecord& rec, int robot, double threshold, const config::Target& target) {
  const config::Experiment& c = rec.config;
  const Body body{c.robot().length_m() / 2, c.robot().width_m() / 2};
  const Point disc{target.position().x(), target.position().y()};
  Facts f;
  f.robot = robot;
  f.threshold = threshold;
  f.near_m = NearestFloorSeenM(c);
  Motion(rec.stall_poses, robot, &f.spread_m, &f.turned_deg);
  std::map<int, int> crossings;  // robot -> samples in which it crosses the sight line
  int blocked = 0;
  int samples = 0;
  for (const record::Poses& s : rec.stall_poses) {
    const record::RobotPose* self = PoseOf(s, robot);
    if (self == nullptr) continue;
    ++samples;
    bool any = false;
    for (const record::RobotPose& other : s.robot()) {
      if (other.robot_id() == robot || !Crosses({self->x(), self->y()}, disc, other, body)) {
        continue;
      }
      ++crossings[other.robot_id()];
      any = true;
    }
    blocked += any;
  }
  f.blocked = samples > 0 ? static_cast<double>(blocked) / samples : 0.0;
  int most = 0;
  for (const auto& [other, n] : crossings) {
    if (n <= most) continue;
    most = n;
    f.occluder = other;
  }
  if (f.occluder >= 0) {
    double turned = 0.0;
    Motion(rec.stall_poses, f.occluder, &f.occluder_spread_m, &turned);
  }
  if (const record::RobotPose* end = PoseOf(rec.stall_poses.back(), robot)) {
    f.at = {end->x(), end->y()};
    f.disc_m = std::hypot(disc.x - end->x(), disc.y - end->y());
    f.edge_m = std::max(0.0, f.disc_m - target.radius_m());
    f.wall_gap_m = WallGap(*end, body, ArenaWallFaces(c.arena()));
  }
  return f;
}

// Robot r's g_a V_th for `colour` after the last Rw; NaN if it has no neuron for it.
double ThresholdOf(const RunMetrics& m, int r, int colour) {
  const size_t ri = static_cast<size_t>(r);
  if (ri >= m.learned_colours.size() || ri >= m.learned_thresholds.size()) return std::nan("");
  const std::vector<int>& colours = m.learned_colours[ri];
  const std::vector<float>& v = m.learned_thresholds[ri];
  for (size_t i = 0; i < colours.size() && i < v.size(); ++i) {
    if (colours[i] == colour) return v[i];
  }
  return std::nan("");
}

std::string ColourWords(int colour) {
  return std::string(Info(colour).name) + " (" + Letter(colour) + ")";
}

// 14 as "14", 14.5 as "14.50".
std::string Number(double v) { return Num(v, v == std::floor(v) ? 0 : 2); }

std::string Where(Point p) { return "(" + Num(p.x, 2) + ", " + Num(p.y, 2) + ")"; }

// "robot 2, the only robot attracted by yellow (Y) (threshold 19.1),"
std::string Who(const Facts& f, size_t attracted, const std::string& colour) {
  const std::string which =
      attracted == 1 ? "the only robot" : "one of the " + std::to_string(attracted) + " robots";
  return "robot " + std::to_string(f.robot) + ", " + which + " attracted by " + colour +
         " (threshold " + Num(f.threshold, 1) + "),";
}

std::string Clause(const Facts& f, size_t attracted, const std::string& colour,
                   const std::string& span) {
  const std::string who = Who(f, attracted, colour);
  const std::string from_disc = Num(f.disc_m, 2) + " m from the disc";
  if (f.Occluded()) {
    const std::string where = f.spread_m <= kOnTheSpotM ? " turns on the spot at "
                                                        : " searches, its sight clear only in "
                                                          "spells, at ";
    return who + where + Where(f.at) + " (within " + Num(f.spread_m, 2) + " m), " + from_disc +
           "; robot " + std::to_string(f.occluder) + " stands on its line of sight in " +
           Num(100 * f.blocked, 0) + " % of the last " + span + " s (moving at most " +
           Num(f.occluder_spread_m, 2) + " m)";
  }
  if (f.Blind()) {
    const std::string on = f.edge_m > 0 ? Num(f.edge_m, 2) + " m from the disc's edge"
                                        : "on the disc, " + Num(f.disc_m, 2) + " m from its centre";
    return who + " turns on the spot at " + Where(f.at) + " (within " + Num(f.spread_m, 2) +
           " m), " + on + ": its camera sees the floor only " + Num(f.near_m, 2) +
           " m or more ahead of its centre, so the disc stays out of view (line of sight crossed " +
           "in " + Num(100 * f.blocked, 0) + " % of the last " + span + " s)";
  }
  if (f.Pinned()) {
    return who + " stands against a wall at " + Where(f.at) + " (a corner " + Num(f.wall_gap_m, 3) +
           " m from it), " + from_disc + ", moving at most " + Num(f.spread_m, 2) +
           " m and turning " + Num(f.turned_deg, 0) + " deg in the last " + span + " s";
  }
  return who + " at " + Where(f.at) + " " + from_disc + ", moved at most " + Num(f.spread_m, 2) +
         " m and turned " + Num(f.turned_deg, 0) + " deg in the last " + span +
         " s; its line of sight was crossed by another robot in " + Num(100 * f.blocked, 0) +
         " % of it";
}

// Every attracted robot occluded: occlusion; each occluded or in the blind spot, one at least
// blind: blind spot; each occluded, blind or pinned, one at least pinned: pinned.
StallDiagnosis::Cause CauseOf(const std::vector<Facts>& facts) {
  const auto all = [&](auto pred) { return std::all_of(facts.begin(), facts.end(), pred); };
  if (all([](const Facts& f) { return f.Occluded(); })) return StallDiagnosis::Cause::kOcclusion;
  if (all([](const Facts& f) { return f.Occluded() || f.Blind(); })) {
    return StallDiagnosis::Cause::kBlind;
  }
  if (all([](const Facts& f) { return f.Occluded() || f.Blind() || f.Pinned(); })) {
    return StallDiagnosis::Cause::kPinned;
  }
  return StallDiagnosis::Cause::kUndiagnosed;
}

// Without poses: what the thresholds alone say (the colours no robot is attracted to).
std::string WithoutPoses(const RunRecord& rec, const RunMetrics& m) {
  std::vector<int> targets;
  for (const config::Target& t : rec.config.target()) targets.push_back(t.colour());
  const metrics::Solution active =
      metrics::ActiveSets(m.learned_colours, m.learned_thresholds, rec.config.brain().i_ina());
  std::string none;
  for (int c : metrics::UnattractedColours(targets, active)) {
    none += (none.empty() ? "" : ", ") + ColourWords(c);
  }
  return "undiagnosed: the record keeps no poses of the run's last minute (written before "
         "stalled runs kept them); colours no robot is attracted to: " +
         (none.empty() ? std::string("none") : none);
}

}  // namespace

std::string CauseName(StallDiagnosis::Cause cause) {
  switch (cause) {
    case StallDiagnosis::Cause::kOcclusion:
      return "occlusion";
    case StallDiagnosis::Cause::kUnattracted:
      return "unattracted";
    case StallDiagnosis::Cause::kBlind:
      return "blind spot";
    case StallDiagnosis::Cause::kPinned:
      return "pinned";
    case StallDiagnosis::Cause::kUndiagnosed:
      return "undiagnosed";
  }
  return "undiagnosed";
}

StallDiagnosis DiagnoseStall(const RunRecord& rec, const RunMetrics& m) {
  StallDiagnosis d;
  d.cycles = m.cycles;
  const config::Experiment& c = rec.config;
  if (rec.stall_poses.empty()) {
    d.text = WithoutPoses(rec, m);
    return d;
  }
  const record::Poses& last = rec.stall_poses.back();
  if (last.active_target() < 0 || last.active_target() >= c.target_size()) {
    d.text = "undiagnosed: no target was active at the end";
    return d;
  }
  const config::Target& target = c.target(last.active_target());
  d.active = std::string(1, Letter(target.colour()));
  const std::string colour = ColourWords(target.colour());
  const double i_ina = c.brain().i_ina();
  std::vector<Facts> facts;
  std::string below;
  for (int r = 0; r < c.robots(); ++r) {
    const record::RobotPose* p = PoseOf(last, r);
    if (p == nullptr || !p->alive()) continue;
    const double threshold = ThresholdOf(m, r, target.colour());
    if (metrics::Attracted(threshold, i_ina)) {
      facts.push_back(FactsOf(rec, r, threshold, target));
      d.attracted.push_back(r);
    } else {
      below +=
          (below.empty() ? "" : ", ") + ("robot " + std::to_string(r) + " ") + Num(threshold, 1);
    }
  }
  if (facts.empty()) {
    d.cause = StallDiagnosis::Cause::kUnattracted;
    d.text = "no live robot is attracted by " + colour +
             ": every live robot's threshold for it is below I_ina = " + Number(i_ina) + " (" +
             below + ")";
    return d;
  }
  d.cause = CauseOf(facts);
  if (d.cause == StallDiagnosis::Cause::kOcclusion) d.occluder = facts.front().occluder;
  const std::string span = Num(last.sim_time() - rec.stall_poses.front().sim_time(), 0);
  d.text = d.cause == StallDiagnosis::Cause::kPinned ? "pinned against a wall: "
                                                     : CauseName(d.cause) + ": ";
  for (size_t i = 0; i < facts.size(); ++i) {
    d.text += (i ? "; " : "") + Clause(facts[i], facts.size(), colour, span);
  }
  return d;
}

}  // namespace bioforage::report
