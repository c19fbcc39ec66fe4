// The report of one run folder (run.pb, summary.json, no runs/): the specialisation figure
// (thresholds.png), Rw time and space per cycle (rw_time.png), the final top-down picture with
// trails (topdown.png), report.md and report.html. Written by `bioforage run` at the end and by
// `bioforage report RUN_DIR`.
#ifndef BIOFORAGE_APP_REPORT_RUN_REPORT_H_
#define BIOFORAGE_APP_REPORT_RUN_REPORT_H_

#include <string>
#include <vector>

namespace bioforage::report {

// True if DIR is one run's folder: it has run.pb and no runs/ (a campaign folder has runs/).
bool IsRunFolder(const std::string& dir);

// Writes DIR's pictures and report.md/report.html (into `out_dir`, or DIR if empty); returns
// the files written (full paths): run_data.json, the pictures, report.md, report.html. Every
// picture is drawn in C++ (run_charts.h, viz/); no Python. Never throws for a picture that
// cannot be made: *error (may be null) says why ("" when everything was written) and report.md
// says it too. Throws std::runtime_error only if DIR has no readable record.
std::vector<std::string> WriteRunReport(const std::string& run_dir, std::string* error,
                                        const std::string& out_dir = "");

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_RUN_REPORT_H_
