#include "core/util/stage_stats.h"

#include <exception>

#include "core/util/atomic_file.h"

namespace bioforage::stats {

const char* Name(Stage stage) {
  switch (stage) {
    case Stage::kPhysics:
      return "physics";
    case Stage::kCamera:
      return "camera";
    case Stage::kRays:
      return "rays";
    case Stage::kPublish:
      return "publish";
    case Stage::kWaitDds:
      return "wait_dds";
    case Stage::kTake:
      return "take";
    case Stage::kPerception:
      return "perception";
    case Stage::kNetwork:
      return "network";
    case Stage::kCount:
      break;
  }
  return "?";
}

StageTotals& Totals() {
  static StageTotals totals;
  return totals;
}

std::string WriteStageStats(const std::string& path, const nlohmann::json& facts) {
  if (path.empty()) return "";
  nlohmann::json j = facts;
  nlohmann::json& stages = j["stages"];
  stages = nlohmann::json::object();
  const StageTotals& t = Totals();
  for (int i = 0; i < static_cast<int>(Stage::kCount); ++i) {
    if (t.calls[i] == 0) continue;
    stages[Name(static_cast<Stage>(i))] = {{"s", t.seconds[i]}, {"calls", t.calls[i]}};
  }
  try {
    WriteFileAtomically(path, j.dump(1) + "\n");
  } catch (const std::exception& e) {
    return "cannot write the stage stats " + path + ": " + e.what();
  }
  return "";
}

}  // namespace bioforage::stats
