#include "supervisor/pose_trail.h"

#include <algorithm>
#include <cmath>

namespace bioforage::supervisor {
namespace {

size_t Capacity(double control_period_s) {
  const double per_sample_s = PoseTrail::kEveryTicks * std::max(control_period_s, 1e-9);
  const double samples = std::ceil(PoseTrail::kSeconds / per_sample_s);
  return static_cast<size_t>(std::clamp(samples, 1.0, static_cast<double>(PoseTrail::kMaxSamples)));
}

}  // namespace

PoseTrail::PoseTrail(int robots, double control_period_s) : ring_(Capacity(control_period_s)) {
  for (Sample& s : ring_) s.robots.resize(static_cast<size_t>(std::max(robots, 0)));
}

void PoseTrail::Add(const TickRecord& t) {
  if (t.tick % kEveryTicks != 0 || t.robots == nullptr) return;
  Sample& s = ring_[next_];
  s.tick = t.tick;
  s.sim_time = t.sim_time;
  s.active_target = t.active_target;
  s.cycle = t.cycle;
  s.robots = *t.robots;  // the same size as the slot's: no allocation
  next_ = (next_ + 1) % ring_.size();
  size_ = std::min(size_ + 1, ring_.size());
}

}  // namespace bioforage::supervisor
