// RunLog::LoadRecord: what a restarted supervisor takes up from the record its predecessor
// wrote (docs/faults.md). Every entry is flushed as it happens (Rw, retrieval, telemetry, poses),
// so the record holds every cycle counted before the crash.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "core/colours.h"
#include "supervisor/run_log.h"

namespace bioforage::supervisor {

void RunLog::LoadRecord(const std::string& path) {
  std::vector<int> colours;
  for (config::Colour c : ParseSequence(config_.sequence())) colours.push_back(c);
  RecordReadStats stats;
  const bool whole = ReadRecord(
      path,
      [&](const record::RecordEntry& e) {
        if (e.has_poses()) {
          const record::Poses& p = e.poses();
          last_tick_ = std::max<int64_t>(last_tick_, p.tick());
          last_sim_time_ = p.sim_time();
          for (const record::RobotPose& r : p.robot()) {
            if (r.robot_id() < 0 || r.robot_id() >= config_.robots()) continue;
            last_robots_[r.robot_id()] =
                RobotTick{Pose2{r.x(), r.y(), r.theta()}, r.travelled_m(), r.alive()};
          }
        } else if (e.has_retrieval()) {
          const record::Retrieval& r = e.retrieval();
          retrievals_.push_back(RetrievalEvent{r.tick(), r.sim_time(), r.cycle() + 1, r.robot_id(),
                                               r.target(), r.colour(), r.sequence_pos()});
          last_tick_ = std::max<int64_t>(last_tick_, r.tick());
        } else if (e.has_cycle()) {
          const record::Cycle& c = e.cycle();
          RwEvent rw;
          rw.cycle = c.cycle();
          rw.tick = c.tick();
          rw.sim_time = c.sim_time();
          rw.rw_time_s = c.rw_time_s();
          rw.distance_m.assign(c.distance_m().begin(), c.distance_m().end());
          rw.space = c.space();
          rw.retrievers.assign(c.retriever().begin(), c.retriever().end());
          rw.colours = colours;
          // A cycle is counted once, whatever a writer appended twice.
          if (cycles_.empty() || rw.cycle > cycles_.back().cycle) cycles_.push_back(rw);
          last_tick_ = std::max<int64_t>(last_tick_, c.tick());
        } else if (e.has_telemetry()) {
          const record::Telemetry& t = e.telemetry();
          TelemetryEntry entry{t.robot_id(), t.cycle(), {}, {}, {}, {}};
          for (int c : t.colour()) entry.colours.push_back(c);
          entry.thresholds.assign(t.threshold().begin(), t.threshold().end());
          entry.spikes.assign(t.spikes().begin(), t.spikes().end());
          for (int c : t.retrieved()) entry.retrieved.push_back(c);
          telemetry_[{entry.robot, entry.cycle}] = entry;
        }
      },
      &stats);
  if (!whole) {
    spdlog::warn("resuming from {}: skipped {} bytes ({})", path, stats.bytes_skipped, stats.why);
  }
}

}  // namespace bioforage::supervisor
