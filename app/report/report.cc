#include "app/report/report.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "app/campaign/format.h"
#include "app/report/analyse.h"
#include "app/report/markdown.h"
#include "app/report/plots.h"
#include "app/report/report_json.h"
#include "core/exit_codes.h"
#include "core/util/atomic_file.h"

namespace bioforage::campaign {

namespace fs = std::filesystem;

int MakeReport(const std::vector<std::string>& dirs, const std::string& out_dir, int window,
               const std::string& python, const std::string& data_dir) {
  const report::ReportInput input = report::CollectRuns(dirs, window);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  const std::string data = (fs::path(out_dir) / "report_data.json").string();
  std::string plot_error;
  try {
    WriteFileAtomically(data, report::ReportJson(input));
    for (const std::string& f : report::PlotFiles()) fs::remove(fs::path(out_dir) / f, ec);
    plot_error =
        report::RunPlots(python, (fs::path(data_dir) / "scripts" / "report_plots.py").string(),
                         data, out_dir, (fs::path(out_dir) / "report_plots.log").string());
  } catch (const std::exception& e) {
    plot_error = e.what();
  }
  std::vector<std::string> plots;
  std::vector<std::string> missing;
  for (const std::string& f : report::PlotFiles()) {
    (IsFile(fs::path(out_dir) / f) ? plots : missing).push_back(f);
  }
  if (plot_error.empty() && !missing.empty()) {
    plot_error = "the plotting script did not write";
    for (const std::string& f : missing) plot_error += " " + f;
  }
  const std::string report = (fs::path(out_dir) / "report.md").string();
  try {
    WriteFileAtomically(report, report::ReportMarkdown(input, plots, plot_error));
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
  spdlog::info("{} runs ({} incomplete left out) -> {}", input.runs.size(), input.incomplete,
               report);
  if (!plot_error.empty()) {
    spdlog::error("plots missing: {}", plot_error);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace bioforage::campaign
