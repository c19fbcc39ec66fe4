// random_forager: a controller of your own, as its own program (docs/controllers.md). It drives
// one robot over DDS through the agent node library (agent/node.h), like `agent` does, with a
// rule of its own instead of a brain: every few seconds it tosses a coin, and while the coin says
// "forage" it steers at any target colour it sees; otherwise, or when it sees none, it wanders
// (forward, turning at random). It learns nothing, so its telemetry reports every colour at
// brain.vth_initial (attracted by all).
//
//   bioforage run --config configs/examples/random-forager.textproto
//
// The config gives it some robots: robot_controller { id: [3] controller { kind:
// CONTROLLER_PROGRAM program: "random_forager" } }.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "agent/controller.h"
#include "agent/forager.h"
#include "agent/node.h"
#include "agent/perception.h"
#include "core/util/random.h"

namespace {

using namespace bioforage;

class RandomForager : public agent::Controller {
 public:
  RandomForager(const config::Experiment& cfg, int robot_id)
      : colours_(agent::TargetColours(cfg)),
        perception_(colours_, agent::PerceptionParams::FromConfig(cfg)),
        rng_(StreamSeed(cfg.seed(), static_cast<RandomStream>(100), robot_id)),
        vth_(static_cast<float>(cfg.brain().vth_initial())),
        toss_ticks_(static_cast<int>(3.0 / cfg.physics().control_period_s())) {}

  WheelSpeeds Step(const SensorData& frame) override {
    perception_.Process(frame, &seen_);
    if (++ticks_ % toss_ticks_ == 1) forage_ = rng_.Uniform01() < 0.5;  // the coin
    const auto& r = frame.range_m;
    if (std::min({r[0], r[1], r[2]}) < 0.15f) return {-0.1, 0.1};  // too close: turn away left
    if (forage_) {
      for (const auto& px : seen_.pixels) {  // the active target, if it is in view
        if (px[1] > 0) return {0.25, 0.25};  // ahead: go
        if (px[0] > 0) return {-0.1, 0.1};   // on the left: turn left
        if (px[2] > 0) return {0.1, -0.1};   // on the right: turn right
      }
    }
    if (ticks_ % 20 == 1) turn_ = 0.1 * (2.0 * rng_.Uniform01() - 1.0);  // wander
    return {0.15 - turn_, 0.15 + turn_};
  }

  void OnReward(int /*cycle*/) override {}

  agent::Telemetry telemetry() const override {
    agent::Telemetry t;
    t.colours = colours_;
    t.thresholds.assign(colours_.size(), vth_);
    return t;
  }

  std::string SaveState() const override { return "# random_forager: no learned state\n"; }
  void LoadState(const std::string& /*text*/, const std::string& /*name*/) override {}

 private:
  std::vector<int> colours_;
  agent::Perception perception_;
  agent::Percept seen_;
  PortableRandom rng_;
  float vth_;
  int toss_ticks_;
  long long ticks_ = 0;
  bool forage_ = false;
  double turn_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  return bioforage::agent::RunAgentNode(
      argc, argv,
      [](const bioforage::config::Experiment& cfg, int id,
         const bioforage::agent::ForagingParams&) {
        spdlog::info("random_forager: robot {}, a coin every 3 s says whether to forage", id);
        return std::make_unique<RandomForager>(cfg, id);
      },
      "random_forager: an example controller of one's own (docs/controllers.md)");
}
