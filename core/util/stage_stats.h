// Where a process spends its wall time, per stage, for `bioforage bench` (docs/performance.md).
// A stage is timed by a ScopedStage on the stack; the totals are process-wide (one thread per
// node does the timed work), cost two steady_clock reads per scope and allocate nothing.
// WriteStageStats writes them, with a few facts of the run, as the JSON of a node's --stats FILE
// (docs/outputs.md). Timing never feeds back into what a run computes.
#ifndef BIOFORAGE_CORE_UTIL_STAGE_STATS_H_
#define BIOFORAGE_CORE_UTIL_STAGE_STATS_H_

#include <array>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

namespace bioforage::stats {

enum class Stage {
  kPhysics,     // world: Bullet stepping one control period
  kCamera,      // world: rendering every robot's camera frame
  kRays,        // world: the distance rays
  kPublish,     // any node: converting and writing samples
  kWaitDds,     // any node: blocked on a DDS waitset for the next tick's samples
  kTake,        // any node: taking and converting received samples
  kPerception,  // agent: the frame into the network's inputs
  kNetwork,     // agent: the spiking network, one control period
  kCount,
};

// "physics", "camera", ... (the JSON keys).
const char* Name(Stage stage);

struct StageTotals {
  std::array<double, static_cast<int>(Stage::kCount)> seconds{};
  std::array<long long, static_cast<int>(Stage::kCount)> calls{};
};

// This process's totals.
StageTotals& Totals();

inline double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class ScopedStage {
 public:
  explicit ScopedStage(Stage stage) : stage_(stage), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedStage() {
    const int i = static_cast<int>(stage_);
    Totals().seconds[i] +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    ++Totals().calls[i];
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  Stage stage_;
  std::chrono::steady_clock::time_point t0_;
};

// {"stages": {"camera": {"s": total seconds, "calls": n}, ...}} merged with `facts` (e.g.
// "ticks", "loop_s", "first_tick_unix_s"), written atomically to `path`; nothing if path is
// empty. Stages never entered are left out. Never throws: returns what went wrong ("" when
// written or not asked for), for the caller to log.
std::string WriteStageStats(const std::string& path, const nlohmann::json& facts);

}  // namespace bioforage::stats

#endif  // BIOFORAGE_CORE_UTIL_STAGE_STATS_H_
