#include "viz/record_frames.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/colours.h"
#include "core/config.h"
#include "core/record_io.h"

namespace bioforage::viz {
namespace {

std::string Caption(const DrawnRecord& rec, const Cycles& cycles, int k, const record::Poses& at,
                    const std::vector<int>& retrieved_by) {
  const config::Experiment& cfg = rec.config;
  char head[256];
  std::snprintf(head, sizeof(head), "%s %s | seed %llu | %d robots | cycle %d/%d%s | t %.1f s",
                cfg.arena().name().c_str(), cfg.arena().arena_class().c_str(),
                static_cast<unsigned long long>(cfg.seed()), cfg.robots(), k, cycles.complete,
                k > cycles.complete ? " (incomplete)" : "", at.sim_time());
  std::string text = head;
  std::string takers;
  for (size_t i = 0; i < retrieved_by.size(); ++i) {
    if (retrieved_by[i] < 0) continue;
    const int colour = cfg.target(static_cast<int>(i)).colour();
    takers += std::string(takers.empty() ? "" : " ") + Letter(colour) + ":" +
              std::to_string(retrieved_by[i]);
  }
  if (!takers.empty()) text += " | " + takers;
  return text;
}

}  // namespace

DrawnRecord LoadDrawnRecord(const std::string& path, CycleRange keep) {
  DrawnRecord rec;
  bool have_header = false;
  const auto add = [&](const record::RecordEntry& e) {
    switch (e.entry_case()) {
      case record::RecordEntry::kHeader:
        if (!have_header) rec.config = e.header().config();
        have_header = true;
        break;
      case record::RecordEntry::kPoses: {
        // A pose of cycle k has k - 1 Rw completed, or k when taken at its Rw tick; the trail
        // of cycle k starts at the last pose of cycle k - 1 (k - 2 or k - 1 completed).
        const int64_t done = e.poses().cycle();
        rec.last_pose_tick = std::max(rec.last_pose_tick, e.poses().tick());
        if (keep.first <= keep.last && done + 2 >= keep.first && done <= keep.last) {
          rec.poses.push_back(e.poses());
        }
        break;
      }
      case record::RecordEntry::kCycle:
        rec.cycles.push_back(e.cycle());
        break;
      case record::RecordEntry::kRetrieval:
        rec.retrievals.push_back(e.retrieval());
        break;
      default:
        break;
    }
  };
  ReadRecord(path, add, &rec.read);
  if (!have_header) throw std::runtime_error(path + " has no header");
  ValidateExperiment(rec.config, path + " (header config)");
  return rec;
}

Cycles CountCycles(const DrawnRecord& rec) {
  Cycles c;
  for (const record::Cycle& cy : rec.cycles) c.rw_tick.push_back(cy.tick());
  c.complete = static_cast<int>(c.rw_tick.size());
  c.available = c.complete;
  const int64_t last = c.complete > 0 ? c.rw_tick.back() : std::numeric_limits<int64_t>::min();
  if (rec.last_pose_tick > last) c.available = c.complete + 1;
  return c;
}

Cycles CountRecordCycles(const std::string& path) {
  return CountCycles(LoadDrawnRecord(path, CycleRange{1, 0}));
}

void DrawFrames(const DrawnRecord& rec, const Cycles& cycles, int k1, int k2, bool all_frames,
                int every, const TopDownStyle& style,
                const std::function<void(const cv::Mat&)>& emit) {
  const config::Experiment& cfg = rec.config;
  const int n = cfg.robots();
  for (int k = k1; k <= k2; ++k) {
    const int64_t begin = cycles.Begin(k), end = cycles.End(k);
    TopDownState state;
    state.trails.assign(n, {});
    state.alive.assign(n, true);
    state.poses.assign(n, Pose2{});
    state.retrieved_by.assign(cfg.target_size(), -1);
    // The trail starts where the robot was when the cycle began.
    const record::Poses* before = nullptr;
    std::vector<const record::Poses*> in;
    for (const record::Poses& p : rec.poses) {
      if (p.tick() <= begin) before = &p;
      if (p.tick() > begin && p.tick() <= end) in.push_back(&p);
    }
    if (in.empty()) continue;
    if (before != nullptr) {
      for (const record::RobotPose& rp : before->robot()) {
        if (rp.robot_id() >= 0 && rp.robot_id() < n) {
          state.trails[rp.robot_id()].push_back({rp.x(), rp.y()});
        }
      }
    }
    size_t next_retrieval = 0;
    std::vector<const record::Retrieval*> taken;
    for (const record::Retrieval& r : rec.retrievals) {
      if (r.cycle() == k - 1) taken.push_back(&r);
    }
    for (size_t i = 0; i < in.size(); ++i) {
      const record::Poses& p = *in[i];
      for (const record::RobotPose& rp : p.robot()) {
        if (rp.robot_id() < 0 || rp.robot_id() >= n) continue;
        state.poses[rp.robot_id()] = {rp.x(), rp.y(), rp.theta()};
        state.alive[rp.robot_id()] = !rp.has_alive() || rp.alive();
        state.trails[rp.robot_id()].push_back({rp.x(), rp.y()});
      }
      while (next_retrieval < taken.size() && taken[next_retrieval]->tick() <= p.tick()) {
        const record::Retrieval& r = *taken[next_retrieval++];
        if (r.target() >= 0 && r.target() < cfg.target_size()) {
          state.retrieved_by[r.target()] = r.robot_id();
        }
      }
      const bool last = i + 1 == in.size();
      if (!last && (!all_frames || i % every != 0)) continue;
      state.active_target = p.active_target();
      state.caption = Caption(rec, cycles, k, p, state.retrieved_by);
      emit(DrawTopDown(cfg, state, style));
    }
  }
}

cv::Mat DrawCycleEnd(const DrawnRecord& rec, const Cycles& cycles, int k,
                     const TopDownStyle& style) {
  cv::Mat last;
  DrawFrames(rec, cycles, k, k, false, 1, style, [&](const cv::Mat& img) { last = img; });
  return last;
}

}  // namespace bioforage::viz
