#include "app/report/plots.h"

#include <unistd.h>

#include <deque>
#include <fstream>

#include "app/campaign/format.h"
#include "app/campaign/process_seam.h"

namespace bioforage::report {
namespace {

constexpr double kPlotTimeoutS = 600.0;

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
    return "cannot run " + python + " (a python3 with numpy and matplotlib is needed; --python)";
  }
  pid_t pid = -1;
  try {
    pid = campaign::SpawnChild({python, script, data, out_dir}, log_path, true);
  } catch (const std::exception& e) {
    return std::string(e.what()) + " to run " + python;
  }
  const auto rc = campaign::WaitChild(pid, kPlotTimeoutS);
  if (!rc) return python + " " + script + " took more than 10 minutes";
  if (*rc != 0) {
    const std::string tail = LogTail(log_path, 4);
    return python + " " + script + " exited with " + std::to_string(*rc) +
           (tail.empty() ? "" : ": " + tail) + " (log: " + log_path + ")";
  }
  return "";
}

}  // namespace bioforage::report
