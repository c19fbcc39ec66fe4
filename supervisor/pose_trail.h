// The poses of a run's last minute, kept for the record of a run that stalls (docs/model.md,
// "The stall detector"; docs/outputs.md, "run.pb"): a ring of the robots' ground-truth poses
// every kEveryTicks ticks over the last kSeconds of simulated time, whatever
// timing.record_pose_every says. A run whose record keeps a pose a minute (or none, compacted)
// still shows what its robots did while it stalled. Its memory is fixed when it is built
// (capacity() samples of every robot); Add allocates nothing.
#ifndef BIOFORAGE_SUPERVISOR_POSE_TRAIL_H_
#define BIOFORAGE_SUPERVISOR_POSE_TRAIL_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "supervisor/run_record.h"

namespace bioforage::supervisor {

class PoseTrail {
 public:
  // Simulated seconds kept: the last tenth of the default stall_time_s (600 s), long enough for
  // dozens of 45 deg search steps (0.9 s each) and any approach across the arena.
  static constexpr double kSeconds = 60.0;
  // Ticks between two samples: 0.25 s at the default control period (0.05 s), a few samples per
  // search rotation, so a robot turning on the spot shows as one.
  static constexpr int kEveryTicks = 5;
  // The ring's bound whatever the control period: 2400 samples.
  static constexpr size_t kMaxSamples = 2400;

  // One kept tick: TickRecord's fields, with the robots copied.
  struct Sample {
    int64_t tick = 0;
    double sim_time = 0.0;
    int active_target = -1;  // before the tick's retrieval, as in TickRecord
    int cycle = 0;
    std::vector<RobotTick> robots;
  };

  // A ring for `robots` robots over kSeconds at `control_period_s` (s per tick).
  PoseTrail(int robots, double control_period_s);

  // Keeps tick t if t.tick is a multiple of kEveryTicks; once the ring is full the oldest
  // sample goes.
  void Add(const TickRecord& t);
  // The samples kept, oldest first.
  template <typename F>
  void ForEach(F f) const {
    const size_t n = ring_.size();
    for (size_t i = 0; i < size_; ++i) f(ring_[(next_ + n - size_ + i) % n]);
  }
  size_t size() const { return size_; }
  size_t capacity() const { return ring_.size(); }

 private:
  std::vector<Sample> ring_;
  size_t next_ = 0;  // the slot the next sample goes to
  size_t size_ = 0;
};

}  // namespace bioforage::supervisor

#endif  // BIOFORAGE_SUPERVISOR_POSE_TRAIL_H_
