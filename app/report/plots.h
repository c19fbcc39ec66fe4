// The plots step of the report: DATA_DIR/scripts/report_plots.py run by a Python 3 with numpy
// and matplotlib on report_data.json.
#ifndef BIOFORAGE_APP_REPORT_PLOTS_H_
#define BIOFORAGE_APP_REPORT_PLOTS_H_

#include <string>
#include <vector>

namespace bioforage::report {

// The PNG files scripts/report_plots.py writes.
std::vector<std::string> PlotFiles();

// Runs `python script data out_dir` (output to log_path, at most 10 minutes); "" on success,
// else why it failed.
std::string RunPlots(const std::string& python, const std::string& script, const std::string& data,
                     const std::string& out_dir, const std::string& log_path);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_PLOTS_H_
