#include "app/report/stalls.h"

#include <map>

#include "app/report/markdown.h"

namespace bioforage::report {

std::string StallsMarkdown(const ReportInput& input) {
  std::map<std::string, int> by_cause;
  MarkdownTable t({"Run", "Rw reached", "Active at the end", "Cause", "What the record shows"},
                  "-");
  int stalled = 0;
  for (const ReportRun& r : input.runs) {
    if (!r.stall) continue;
    ++stalled;
    const std::string cause = CauseName(r.stall->cause);
    ++by_cause[cause];
    t.Row({r.id, std::to_string(r.stall->cycles), r.stall->active, cause, r.stall->text});
  }
  std::string out = "## Stalled runs\n\n";
  if (stalled == 0) {
    return out + "None of the " + std::to_string(input.runs.size()) +
           " complete runs was ended by the stall detector (stall_time_s).\n\n";
  }
  std::string causes;
  for (const auto& [cause, n] : by_cause) {
    causes += (causes.empty() ? "" : ", ") + std::to_string(n) + " " + cause;
  }
  return out + std::to_string(stalled) + " of the " + std::to_string(input.runs.size()) +
         " complete runs were ended by the stall detector (no Rw for stall_time_s); the cause of "
         "each is named from its record, its config, its robots' thresholds after the last Rw "
         "and the poses of its last minute (app/report/stall_diagnosis.h; docs/model.md, \"The "
         "stall detector\"): " +
         causes + ".\n\n" + t.str();
}

nlohmann::ordered_json StallsJson(const ReportInput& input) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ReportRun& r : input.runs) {
    if (!r.stall) continue;
    list.push_back({{"id", r.id},
                    {"rw", r.stall->cycles},
                    {"active", r.stall->active},
                    {"cause", CauseName(r.stall->cause)},
                    {"detail", r.stall->text}});
  }
  return list;
}

}  // namespace bioforage::report
