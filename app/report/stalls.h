// The report's list of the runs the stall detector ended, each with the cause its record names
// (app/report/stall_diagnosis.h): a section of report.md and the `stalled` list of claims.json.
#ifndef BIOFORAGE_APP_REPORT_STALLS_H_
#define BIOFORAGE_APP_REPORT_STALLS_H_

#include <nlohmann/json.hpp>
#include <string>

#include "app/report/analyse.h"

namespace bioforage::report {

// "## Stalled runs": how many, by cause, and a row per run (id, Rw reached, the colour active
// at the end, the cause and its facts).
std::string StallsMarkdown(const ReportInput& input);
// [{"id", "rw", "active", "cause", "detail"}, ...], in run order.
nlohmann::ordered_json StallsJson(const ReportInput& input);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_STALLS_H_
