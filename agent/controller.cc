#include "agent/controller.h"

#include "agent/brain.h"
#include "agent/response_threshold.h"
#include "core/config.h"
#include "core/controller_choice.h"

namespace bioforage::agent {

std::unique_ptr<Controller> MakeBuiltInController(const config::Experiment& config, int robot_id,
                                                  const ForagingParams& calibrated) {
  const config::Controller& c = ControllerOf(config, robot_id);
  switch (c.kind()) {
    case config::Controller::CONTROLLER_RESPONSE_THRESHOLD:
      return std::make_unique<ResponseThresholdController>(config, robot_id, calibrated,
                                                           c.response_threshold());
    case config::Controller::CONTROLLER_PROGRAM:
      throw ConfigError("config", 0,
                        "robot " + std::to_string(robot_id) + " is driven by the program \"" +
                            c.program() + "\", not by a built-in controller");
    default:
      return std::make_unique<Brain>(config, robot_id, calibrated);
  }
}

}  // namespace bioforage::agent
