// `bioforage report` without its flags: collect the runs, write report_data.json, draw the
// plots, write report.md, report.html, claims.md and claims.json (app/report/claims.h); or, for
// one run's folder, the run report (app/report/run_report.h).
#ifndef BIOFORAGE_APP_REPORT_REPORT_H_
#define BIOFORAGE_APP_REPORT_REPORT_H_

#include <string>
#include <vector>

namespace bioforage::campaign {

// The report of the campaign folders `dirs` into `out_dir` with window w; the plots by
// `python` running DATA_DIR/scripts/report_plots.py. Returns 0 with every table and plot
// written, 1 if the plots could not be made (report.md says why) or report.md could not be
// written; throws ConfigError for a folder that is not a campaign folder. A single `dirs` that is
// one run's folder (run.pb, no runs/) gets the run report instead (into out_dir), with the same
// exit codes; its pictures are drawn in C++ and need no Python.
int MakeReport(const std::vector<std::string>& dirs, const std::string& out_dir, int window,
               const std::string& python, const std::string& data_dir);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_REPORT_REPORT_H_
