// report_data.json (format bioforage-report-data/1): what scripts/report_plots.py draws, one
// group per arena class x group size x alpha, with per-run improvements and rise times and the
// mean and SEM curves of S(w) and D(k).
#ifndef BIOFORAGE_APP_REPORT_REPORT_JSON_H_
#define BIOFORAGE_APP_REPORT_REPORT_JSON_H_

#include <string>

#include "app/report/analyse.h"

namespace bioforage::report {

std::string ReportJson(const ReportInput& input);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_REPORT_JSON_H_
