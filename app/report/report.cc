#include "app/report/report.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "app/report/analyse.h"
#include "app/report/claims.h"
#include "app/report/controllers.h"
#include "app/report/faults.h"
#include "app/report/html.h"
#include "app/report/markdown.h"
#include "app/report/paper_values.h"
#include "app/report/plots.h"
#include "app/report/report_json.h"
#include "app/report/run_report.h"
#include "app/report/stalls.h"
#include "app/runs/format.h"
#include "app/runs/runs.h"
#include "core/config.h"
#include "core/exit_codes.h"
#include "core/util/atomic_file.h"

namespace bioforage::campaign {

namespace fs = std::filesystem;

namespace {

// `bioforage report RUN_DIR`: the single run's report (app/report/run_report.h).
int MakeRunReport(const std::string& dir, const std::string& out_dir) {
  std::string error;
  std::vector<std::string> written;
  try {
    written = report::WriteRunReport(dir, &error, out_dir);
  } catch (const std::exception& e) {
    throw ConfigError(dir, 0, std::string("not a readable run folder: ") + e.what());
  }
  for (const std::string& f : written) spdlog::info("wrote {}", f);
  if (!error.empty()) {
    spdlog::error("pictures missing: {}", error);
    return kExitFailure;
  }
  return kExitOk;
}

// The campaign folders of `dirs`: a Slurm campaign's folder (app/campaign/slurm.h) stands for
// its shards' folders, merged; `notes` says so.
std::vector<std::string> ExpandShards(const std::vector<std::string>& dirs,
                                      std::vector<std::string>* notes) {
  std::vector<std::string> out;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    const std::vector<std::string> shards = ShardFolders(dir);
    if (fs::is_directory(fs::path(dir) / "runs", ec) || shards.empty()) {
      if (shards.empty() && fs::is_directory(fs::path(dir) / "slurm", ec) &&
          !fs::is_directory(fs::path(dir) / "runs", ec)) {
        throw ConfigError(dir, 0,
                          "a Slurm campaign folder with no shard started yet (bioforage "
                          "campaign --slurm --status " +
                              dir + ")");
      }
      out.push_back(dir);
      continue;
    }
    notes->push_back(dir + ": the " + std::to_string(shards.size()) +
                     " shard folders of a Slurm campaign (" + dir + "/shards/*), merged");
    out.insert(out.end(), shards.begin(), shards.end());
  }
  return out;
}

// The paper's numbers (DATA_DIR/paper_values.json installed, configs/paper_values.json in a
// source tree) beside ours; none, with a warning, if the file is missing or unreadable.
std::vector<report::PaperComparison> PaperValues(const report::ReportInput& input,
                                                 const std::string& data_dir) {
  std::string path = (fs::path(data_dir) / "paper_values.json").string();
  if (!IsFile(path)) path = (fs::path(data_dir) / "configs" / "paper_values.json").string();
  try {
    std::vector<report::PaperComparison> paper = report::ReadPaperValues(path);
    report::CompareWithPaper(input, &paper);
    return paper;
  } catch (const std::exception& e) {
    spdlog::warn("the paper's numbers are not shown: {}", e.what());
    return {};
  }
}

}  // namespace

int MakeReport(const std::vector<std::string>& dirs, const std::string& out_dir, int window,
               const std::string& python, const std::string& data_dir) {
  if (dirs.size() == 1 && report::IsRunFolder(dirs.front())) {
    return MakeRunReport(dirs.front(), out_dir);
  }
  std::vector<std::string> notes;
  report::ReportInput input = report::CollectRuns(ExpandShards(dirs, &notes), window);
  input.notes.insert(input.notes.begin(), notes.begin(), notes.end());
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  const std::string data = (fs::path(out_dir) / "report_data.json").string();
  // The tables and figures show the plain runs; a sweep's variants are the claims' readings.
  const report::ReportInput plain = report::PlainRuns(input);
  std::string plot_error;
  try {
    WriteFileAtomically(data, report::ReportJson(plain));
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
    const std::vector<report::Claim> claims = report::EvaluateClaims(input);
    const std::vector<report::PaperComparison> paper =
        PaperValues(plain, data_dir);  // the headline's runs
    const std::string claims_md = report::ClaimsMarkdown(claims, input, paper);
    WriteFileAtomically((fs::path(out_dir) / "claims.md").string(), claims_md);
    WriteFileAtomically((fs::path(out_dir) / "claims.json").string(),
                        report::ClaimsJson(claims, input, paper));
    const std::string md = report::ReportMarkdown(plain, plots, plot_error) +
                           "## The paper's claims, computed\n\n" + claims_md +
                           report::StallsMarkdown(input) +
                           report::FaultsSection(input, python, data_dir, out_dir) +
                           report::ControllersSection(input, out_dir);
    WriteFileAtomically(report, md);
    report::WriteHtmlReport(md, "Campaign report" + (input.title.empty() ? "" : ": " + input.title),
                            out_dir);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
  spdlog::info("{} runs ({} incomplete left out) -> {} and report.html", input.runs.size(),
               input.incomplete, report);
  if (!plot_error.empty()) {
    spdlog::error("plots missing: {}", plot_error);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace bioforage::campaign
