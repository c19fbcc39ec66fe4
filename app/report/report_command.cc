#include "app/report/report_command.h"

#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "app/report/report.h"
#include "core/metrics.h"

namespace bioforage::campaign {

int RunNamedCommand(flags::App& app, CommonFlags& common, int argc, char** argv,
                    const std::function<int()>& body) {
  spdlog::drop(common.name);
  return RunApp(app, common, argc, argv, body);
}

void AddPythonFlag(flags::App& app, std::string* python, const CommandEnv& env) {
  app.add_option("--python", *python,
                 "Python 3 with numpy and matplotlib that draws the plots (DATA_DIR/scripts/"
                 "report_plots.py); default: the one found when bioforage was configured")
      ->type_name("PATH")
      ->default_str(env.python);
}

int ReportCommand(int argc, char** argv, const CommandEnv& env) {
  flags::App app(
      "Reads the runs of one or more campaign folders (shards are merged) and writes "
      "OUTDIR/report.md and report.html with the paper's tables, OUTDIR/report_data.json, and PNG "
      "plots drawn by "
      "DATA_DIR/scripts/report_plots.py (" +
          env.data_dir +
          "/scripts). One run's folder (run.pb, no runs/) gets the run report: thresholds.png, "
          "rw_time.png, topdown.png, report.md, report.html. Exit: 0 done, 1 the "
          "plots could not be drawn (report.md says why), 2 bad input.",
      "bioforage report");
  CommonFlags common;
  AddCommonFlags(app, "bioforage report", &common);
  std::vector<std::string> dirs;
  std::string out_dir;
  int window = metrics::kSolutionWindow;
  std::string python = env.python;
  app.add_option("dirs", dirs, "Campaign folders (each with runs/), or one run's folder")
      ->type_name("DIR...")
      ->required();
  app.add_option("--out", out_dir, "Where the report goes")
      ->type_name("OUTDIR")
      ->default_str("the first DIR");
  app.add_option("--window", window, "The solution window w, in Rw cycles")
      ->type_name("W")
      ->check(flags::PositiveNumber)
      ->capture_default_str();
  AddPythonFlag(app, &python, env);
  return RunNamedCommand(app, common, argc, argv, [&] {
    return MakeReport(dirs, out_dir.empty() ? dirs.front() : out_dir, window, python, env.data_dir);
  });
}

}  // namespace bioforage::campaign
