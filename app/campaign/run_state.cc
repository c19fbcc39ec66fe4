#include "app/campaign/run_state.h"

#include <google/protobuf/util/message_differencer.h>

#include <filesystem>
#include <stdexcept>

#include "app/runs/format.h"
#include "app/runs/records.h"
#include "app/runs/runs.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;

// Whether a record's config has the model a run asks for: the brain, the retrieval rule, the
// robot's body, the sensors, the targets and the controllers, field by field (a variant or a
// changed default, e.g. the noise, or another controller parameter makes another run of the
// same id; proto2 defaults compare by value).
bool SameModel(const config::Experiment& a, const config::Experiment& b) {
  using google::protobuf::util::MessageDifferencer;
  if (a.target_size() != b.target_size()) return false;
  for (int i = 0; i < a.target_size(); ++i) {
    if (!MessageDifferencer::Equivalent(a.target(i), b.target(i))) return false;
  }
  if (a.robot_controller_size() != b.robot_controller_size()) return false;
  for (int i = 0; i < a.robot_controller_size(); ++i) {
    if (!MessageDifferencer::Equivalent(a.robot_controller(i), b.robot_controller(i))) return false;
  }
  return MessageDifferencer::Equivalent(a.controller(), b.controller()) &&
         MessageDifferencer::Equivalent(a.brain(), b.brain()) &&
         MessageDifferencer::Equivalent(a.retrieval(), b.retrieval()) &&
         MessageDifferencer::Equivalent(a.robot(), b.robot()) &&
         MessageDifferencer::Equivalent(a.sensors(), b.sensors());
}

}  // namespace

RunState CheckRun(const std::string& run_dir, const Run& run) {
  const std::string path = (fs::path(run_dir) / "run.pb").string();
  if (!IsFile(path)) return RunState::kMissing;
  RunRecord rec;
  try {
    rec = ReadRunRecord(path);
  } catch (const std::exception&) {
    return RunState::kPartial;
  }
  if (!rec.has_header || !rec.has_end) return RunState::kPartial;
  const config::Experiment& c = rec.config;
  if (c.robots() != run.robots || c.seed() != run.seed || c.sequence() != run.sequence ||
      FormatAlpha(c.brain().alpha()) != FormatAlpha(run.alpha) || c.cycles() != run.cycles ||
      c.arena().name() != run.experiment.arena().name() ||
      c.brain().ltm_mode() != run.experiment.brain().ltm_mode() || !SameModel(c, run.experiment)) {
    return RunState::kPartial;  // a record of another run or another model: redo it
  }
  if (rec.cycles_completed >= run.cycles) return RunState::kComplete;
  if (rec.end_status == metrics::RunStatus::kStable) return RunState::kComplete;   // --until-stable
  if (rec.end_status == metrics::RunStatus::kStalled) return RunState::kComplete;  // stall_time_s
  if (run.experiment.max_sim_time_s() > 0 && rec.end_status == metrics::RunStatus::kMaxSimTime) {
    return RunState::kComplete;
  }
  return RunState::kPartial;
}

}  // namespace bioforage::campaign
