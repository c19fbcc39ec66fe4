// RunLog::LoadRecord: a restarted supervisor replays the record its predecessor wrote through
// the log's own handlers (writing nothing), so the running measures (the solution window, the
// --until-stable rule, D(k), the retrieval counts, the latest telemetry) are where they were.
// Every entry was flushed as it happened, so the record holds every cycle counted before the
// crash (docs/faults.md).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "supervisor/run_log.h"

namespace bioforage::supervisor {
namespace {

RwEvent RwOf(const record::Cycle& c, const std::vector<int>& colours) {
  RwEvent rw;
  rw.cycle = c.cycle();
  rw.tick = c.tick();
  rw.sim_time = c.sim_time();
  rw.rw_time_s = c.rw_time_s();
  rw.distance_m.assign(c.distance_m().begin(), c.distance_m().end());
  rw.space = c.space();
  rw.retrievers.assign(c.retriever().begin(), c.retriever().end());
  rw.colours = colours;
  return rw;
}

TelemetryEntry TelemetryOf(const record::Telemetry& t) {
  TelemetryEntry e{t.robot_id(), t.cycle(), {}, {}, {}, {}};
  for (int c : t.colour()) e.colours.push_back(c);
  e.thresholds.assign(t.threshold().begin(), t.threshold().end());
  e.spikes.assign(t.spikes().begin(), t.spikes().end());
  for (int c : t.retrieved()) e.retrieved.push_back(c);
  return e;
}

// The cycle of the last whole line of cycles.jsonl (0 if none).
int LastLineCycle(const std::string& path) {
  std::ifstream in(path);
  int last = 0;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("cycle")) last = std::max(last, j["cycle"].get<int>());
  }
  return last;
}

// The cycle of the last rw row of events.csv (0 if none): a supervisor killed between its row
// and its record entry left an Rw there that the record does not hold.
int LastRwRow(const std::string& path) {
  std::ifstream in(path);
  int last = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("rw,", 0) == 0) last = std::max(last, std::atoi(line.c_str() + 3));
  }
  return last;
}

}  // namespace

void RunLog::LoadRecord(const std::string& path) {
  replaying_ = true;
  resume_.last_robots.assign(static_cast<size_t>(config_.robots()), RobotTick{});
  RecordReadStats stats;
  const bool whole = ReadRecord(
      path,
      [&](const record::RecordEntry& e) {
        if (e.has_poses()) {
          const record::Poses& p = e.poses();
          for (const record::RobotPose& r : p.robot()) {
            if (r.robot_id() < 0 || r.robot_id() >= config_.robots()) continue;
            resume_.last_robots[r.robot_id()] =
                RobotTick{Pose2{r.x(), r.y(), r.theta()}, r.travelled_m(), r.alive()};
          }
          resume_.last_tick = std::max<int64_t>(resume_.last_tick, p.tick());
          OnTick(p.tick(), p.sim_time(), p.active_target(), p.cycle(), resume_.last_robots, true);
        } else if (e.has_retrieval()) {
          const record::Retrieval& r = e.retrieval();
          const RetrievalEvent ev{r.tick(),   r.sim_time(), r.cycle() + 1,   r.robot_id(),
                                  r.target(), r.colour(),   r.sequence_pos()};
          resume_.open_retrievals.push_back(ev);
          resume_.last_tick = std::max<int64_t>(resume_.last_tick, r.tick());
          OnRetrieval(ev);
        } else if (e.has_cycle()) {
          const RwEvent rw = RwOf(e.cycle(), sequence_);
          // A cycle is counted once, whatever a writer appended twice.
          if (!resume_.cycles.empty() && rw.cycle <= resume_.cycles.back().cycle) return;
          resume_.cycles.push_back(rw);
          resume_.open_retrievals.clear();
          resume_.last_tick = std::max<int64_t>(resume_.last_tick, rw.tick);
          OnRw(rw);
        } else if (e.has_telemetry()) {
          OnTelemetry(TelemetryOf(e.telemetry()));
        }
      },
      &stats);
  replaying_ = false;
  resumed_ = true;
  for (int r = 0; r < config_.robots(); ++r) resume_.telemetry_cycles.push_back(telemetry_cycle(r));
  last_line_cycle_ = LastLineCycle(out_dir_ + "/" + kCyclesFile);
  last_rw_row_ = LastRwRow(out_dir_ + "/events.csv");
  if (!whole) {
    spdlog::warn("resuming from {}: skipped {} bytes ({})", path, stats.bytes_skipped, stats.why);
  }
}

}  // namespace bioforage::supervisor
