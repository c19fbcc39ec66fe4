#include "app/report/plots.h"

#include <unistd.h>

#include <chrono>
#include <deque>
#include <fstream>

#include "app/runs/format.h"
#include "process/child.h"

namespace bioforage::report {
namespace {

constexpr std::chrono::minutes kPlotTimeout(10);

// The last lines of a log, joined with " / ".
std::string LogTail(const std::string& path, size_t lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  for (std::string l; std::getline(in, l);) {
    last.push_back(l);
    if (last.size() > lines) last.pop_front();
  }
  std::string tail;
  for (const std::string& l : last) tail += (tail.empty() ? "" : " / ") + l;
  return tail;
}

}  // namespace

std::vector<std::string> PlotFiles() {
  return {"fig3_improvement.png", "table4_specialisation.png", "table5_diversity.png",
          "fig4_rise_time.png"};
}

std::string RunPlots(const std::string& python, const std::string& script, const std::string& data,
                     const std::string& out_dir, const std::string& log_path) {
  if (!campaign::IsFile(script)) return "the plotting script " + script + " is missing";
  if (::access(python.c_str(), X_OK) != 0) {
    return "cannot run " + python +
           " (the figures need a python3 with numpy and matplotlib: scripts/deps plots installs "
           "python3-numpy and python3-matplotlib; or --python)";
  }
  ChildOptions options;
  options.log = log_path;
  options.truncate_log = true;
  options.die_with_parent = true;
  Child child;
  try {
    child = Child::Spawn({python, script, data, out_dir}, options);
  } catch (const std::exception& e) {
    return e.what();
  }
  if (!child.Wait(kPlotTimeout)) {
    child.Stop(std::chrono::seconds(1));
    return python + " " + script + " took more than 10 minutes";
  }
  const int rc = child.exit_code();
  if (rc != 0) {
    const std::string tail = LogTail(log_path, 4);
    return python + " " + script + " exited with " + std::to_string(rc) +
           (tail.empty() ? "" : ": " + tail) + " (log: " + log_path + ")";
  }
  return "";
}

}  // namespace bioforage::report
