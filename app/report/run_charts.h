// The run report's two charts, drawn in C++ with viz/charts.h (no Python) from the run's
// run_data.json (format bioforage-run-data/1, written by the run report):
//   thresholds.png  one panel per robot: its g_a V_th per colour (in the colour's own colour)
//                   after each Rw cycle (0: the start), I_ina dashed
//   rw_time.png     the Rw time and the group's space per cycle, the early and late windows shaded
#ifndef BIOFORAGE_APP_REPORT_RUN_CHARTS_H_
#define BIOFORAGE_APP_REPORT_RUN_CHARTS_H_

#include <string>
#include <vector>

namespace bioforage::report {

// The files WriteRunCharts writes.
std::vector<std::string> RunChartFiles();

// Draws both charts from `run_data` (the text of run_data.json) into out_dir; "" when both were
// written, else why not (bad data, a file that cannot be written).
std::string WriteRunCharts(const std::string& run_data, const std::string& out_dir);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_RUN_CHARTS_H_
