#include "core/controller_choice.h"

#include <algorithm>
#include <utility>

namespace bioforage {

const config::Controller& ControllerOf(const config::Experiment& e, int robot) {
  const config::Controller* found = &e.controller();
  for (const config::RobotController& rc : e.robot_controller()) {
    if (std::find(rc.id().begin(), rc.id().end(), robot) != rc.id().end()) {
      found = &rc.controller();
    }
  }
  return *found;
}

std::string ControllerName(const config::Controller& c) {
  if (!c.name().empty()) return c.name();
  switch (c.kind()) {
    case config::Controller::CONTROLLER_RESPONSE_THRESHOLD:
      return c.response_threshold().reinforced() ? "response-threshold"
                                                 : "response-threshold-fixed";
    case config::Controller::CONTROLLER_PROGRAM: {
      const size_t slash = c.program().rfind('/');
      return slash == std::string::npos ? c.program() : c.program().substr(slash + 1);
    }
    default:
      return "spiking";
  }
}

std::vector<std::string> ControllerNames(const config::Experiment& e) {
  std::vector<std::string> names;
  for (int r = 0; r < e.robots(); ++r) names.push_back(ControllerName(ControllerOf(e, r)));
  return names;
}

std::string TeamDescription(const config::Experiment& e) {
  std::vector<std::pair<std::string, int>> counts;
  for (const std::string& n : ControllerNames(e)) {
    auto it =
        std::find_if(counts.begin(), counts.end(), [&](const auto& p) { return p.first == n; });
    if (it == counts.end()) {
      counts.emplace_back(n, 1);
    } else {
      ++it->second;
    }
  }
  if (counts.size() == 1) return counts[0].first;
  std::string out;
  for (const auto& [name, n] : counts) {
    out += (out.empty() ? "" : ", ") + name + " x" + std::to_string(n);
  }
  return out;
}

std::string AgentProgram(const config::Experiment& e, int robot, const std::string& bin_dir) {
  const config::Controller& c = ControllerOf(e, robot);
  if (c.kind() != config::Controller::CONTROLLER_PROGRAM) return bin_dir + "/agent";
  return c.program().find('/') == std::string::npos ? bin_dir + "/" + c.program() : c.program();
}

}  // namespace bioforage
