#include "app/runs/records.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "app/runs/format.h"
#include "app/runs/runs.h"
#include "core/colours.h"
#include "core/config.h"
#include "core/record_io.h"
#include "core/util/atomic_file.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;

// The entries of a record as read, before they are put in cycle order.
struct RawRecord {
  std::vector<int> sequence;
  std::map<int, std::map<int, std::vector<float>>> telemetry;  // cycle -> robot -> thresholds
  std::map<int, std::vector<int>> colours;                     // robot -> colours
  std::vector<std::pair<int, metrics::CycleRecord>> cycles;
};

metrics::CycleRecord ToCycleRecord(const record::Cycle& c, const std::vector<int>& sequence) {
  metrics::CycleRecord cr;
  cr.cycle = c.cycle();
  cr.rw_time_s = c.rw_time_s();
  cr.space = c.space();
  cr.distance_m.assign(c.distance_m().begin(), c.distance_m().end());
  const size_t n = std::min(sequence.size(), static_cast<size_t>(c.retriever_size()));
  for (size_t p = 0; p < n; ++p) {
    cr.colours.push_back(sequence[p]);
    cr.retrievers.push_back(c.retriever(static_cast<int>(p)));
  }
  return cr;
}

void AddEntry(const record::RecordEntry& entry, RunRecord* rec, RawRecord* raw) {
  switch (entry.entry_case()) {
    case record::RecordEntry::kHeader:
      rec->has_header = true;
      rec->config = entry.header().config();
      rec->domain = entry.header().has_domain() ? entry.header().domain() : -1;
      raw->sequence.clear();
      try {
        for (config::Colour c : ParseSequence(rec->config.sequence())) raw->sequence.push_back(c);
      } catch (const std::invalid_argument&) {
      }
      break;
    case record::RecordEntry::kCycle:
      raw->cycles.emplace_back(entry.cycle().cycle(), ToCycleRecord(entry.cycle(), raw->sequence));
      break;
    case record::RecordEntry::kTelemetry: {
      const record::Telemetry& t = entry.telemetry();
      raw->telemetry[t.cycle()][t.robot_id()].assign(t.threshold().begin(), t.threshold().end());
      raw->colours[t.robot_id()].assign(t.colour().begin(), t.colour().end());
      break;
    }
    case record::RecordEntry::kLiveness:
      rec->liveness.push_back({entry.liveness().robot_id(), entry.liveness().alive(),
                               static_cast<int>(raw->cycles.size())});
      break;
    case record::RecordEntry::kEnd:
      rec->has_end = true;
      rec->cycles_completed = entry.end().cycles_completed();
      rec->end_status =
          metrics::ParseRunStatus(entry.end().reason()).value_or(metrics::RunStatus::kFailed);
      rec->wall_time_s = entry.end().wall_time_s();
      break;
    case record::RecordEntry::kStallPoses:
      rec->stall_poses.push_back(entry.stall_poses());
      break;
    default:
      break;
  }
}

// Cycles in order; telemetry and colours by robot, aligned with the cycles.
void Arrange(RawRecord& raw, RunRecord* rec) {
  std::stable_sort(raw.cycles.begin(), raw.cycles.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [number, cycle] : raw.cycles) rec->cycles.push_back(std::move(cycle));
  const int robots = std::max(rec->config.robots(), 0);
  rec->telemetry_colours.assign(static_cast<size_t>(robots), {});
  for (const auto& [robot, cs] : raw.colours) {
    if (robot >= 0 && robot < robots) rec->telemetry_colours[static_cast<size_t>(robot)] = cs;
  }
  rec->telemetry.assign(rec->cycles.size(), metrics::Thresholds(static_cast<size_t>(robots)));
  for (size_t k = 0; k < rec->cycles.size(); ++k) {
    const auto it = raw.telemetry.find(rec->cycles[k].cycle);
    if (it == raw.telemetry.end()) continue;
    for (const auto& [robot, thresholds] : it->second) {
      if (robot >= 0 && robot < robots) rec->telemetry[k][static_cast<size_t>(robot)] = thresholds;
    }
  }
}

}  // namespace

RunRecord ReadRunRecord(const std::string& path) {
  if (!IsFile(path)) throw std::runtime_error("no record " + path);
  RunRecord rec;
  RawRecord raw;
  const bool whole =
      ReadRecord(path, [&](const record::RecordEntry& entry) { AddEntry(entry, &rec, &raw); });
  rec.truncated = !whole;
  Arrange(raw, &rec);
  return rec;
}

bool CompactRecord(const std::string& path) {
  std::string kept;
  bool dropped = false;
  const bool whole = ReadRecord(path, [&](const record::RecordEntry& entry) {
    const auto kind = entry.entry_case();
    // A stalled run's stall_poses stay: they are how its stall is diagnosed.
    if (kind == record::RecordEntry::kPoses || kind == record::RecordEntry::kRetrieval) {
      dropped = true;
    } else {
      kept += FrameEntry(entry);
    }
  });
  if (!whole) throw std::runtime_error(path + ": a truncated record is not compacted");
  if (dropped) WriteFileAtomically(path, kept);
  return dropped;
}

bool IsComplete(const RunRecord& record) {
  return record.has_header && record.has_end &&
         (record.cycles_completed >= record.config.cycles() ||
          record.end_status == metrics::RunStatus::kMaxSimTime ||
          record.end_status == metrics::RunStatus::kStable ||
          record.end_status == metrics::RunStatus::kStalled);
}

}  // namespace bioforage::campaign
