// A run's record (run.pb) drawn top-down: the record's config, poses, cycles and retrievals, and
// the frames of a cycle with its trails. Used by `bioforage render` and the run report
// (app/report/run_report.h: topdown.png).
#ifndef BIOFORAGE_VIZ_RECORD_FRAMES_H_
#define BIOFORAGE_VIZ_RECORD_FRAMES_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/proto/config.pb.h"
#include "core/proto/record.pb.h"
#include "core/record_io.h"
#include "viz/topdown.h"

namespace bioforage::viz {

// What the drawing reads from a record.
struct DrawnRecord {
  config::Experiment config;
  std::vector<record::Poses> poses;   // those of the cycles asked for (CycleRange)
  std::vector<record::Cycle> cycles;  // in cycle order
  std::vector<record::Retrieval> retrievals;
  int64_t last_pose_tick = std::numeric_limits<int64_t>::min();  // over all the record's poses
  RecordReadStats read;  // what the read skipped (a truncated tail, corrupt frames, unknown kinds)
};

// The cycles [first, last] (1-based) whose poses LoadDrawnRecord keeps (with a few of the cycles
// beside them); the default keeps all, {1, 0} none. A record's poses are most of it: keeping
// only the cycles drawn bounds the memory of a long run's drawing by those cycles.
struct CycleRange {
  int first = 1;
  int last = std::numeric_limits<int>::max();
};

// Reads the record's config, cycles, retrievals and the poses of `keep`, streaming; throws
// std::runtime_error (unreadable, not a record, no header, a bad header config).
DrawnRecord LoadDrawnRecord(const std::string& path, CycleRange keep = CycleRange());

// Cycle k (1-based) covers the poses with tick in (T[k-1], T[k]], T being the Rw ticks; the
// cycle after the last Rw, if poses follow it, is the incomplete cycle N + 1.
struct Cycles {
  std::vector<int64_t> rw_tick;  // rw_tick[k - 1] = tick of Rw k
  int complete = 0;
  int available = 0;
  int64_t Begin(int k) const {  // exclusive
    return k <= 1 ? std::numeric_limits<int64_t>::min() : rw_tick[k - 2];
  }
  int64_t End(int k) const {  // inclusive
    return k <= complete ? rw_tick[k - 1] : std::numeric_limits<int64_t>::max();
  }
};
Cycles CountCycles(const DrawnRecord& rec);
// The cycles of the record at `path`, read without keeping its poses (LoadDrawnRecord's errors).
Cycles CountRecordCycles(const std::string& path);

// Draws cycles [k1, k2] with each cycle's trails and a caption; calls emit for each frame (every
// pose, or every `every`-th and the cycle's last, when `all_frames`; otherwise only the cycle's
// last pose). A cycle without poses emits nothing.
void DrawFrames(const DrawnRecord& rec, const Cycles& cycles, int k1, int k2, bool all_frames,
                int every, const TopDownStyle& style,
                const std::function<void(const cv::Mat&)>& emit);

// The picture at the end of cycle k with that cycle's trails; empty if the cycle has no poses.
cv::Mat DrawCycleEnd(const DrawnRecord& rec, const Cycles& cycles, int k,
                     const TopDownStyle& style = TopDownStyle());

}  // namespace bioforage::viz

#endif  // BIOFORAGE_VIZ_RECORD_FRAMES_H_
