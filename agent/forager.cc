#include "agent/forager.h"

#include <stdexcept>

#include "agent/search_turns.h"
#include "core/colours.h"

namespace bioforage::agent {
namespace {

std::vector<char> Letters(const std::vector<int>& colours) {
  std::vector<char> letters;
  for (int c : colours) letters.push_back(Letter(c));
  return letters;
}

// The calibrated parameters with the config's escape count (not part of the calibration).
ForagingParams WithEscape(ForagingParams p, const config::Retrieval& retrieval) {
  p.escape_after_turns = retrieval.escape_after_turns();
  return p;
}

}  // namespace

std::vector<int> TargetColours(const config::Experiment& config) {
  std::vector<int> colours;
  for (const config::Target& t : config.target()) colours.push_back(t.colour());
  if (colours.empty()) throw std::invalid_argument("the config has no target colour");
  return colours;
}

Forager::Forager(const config::Experiment& config, int robot_id, const ForagingParams& calibrated)
    : colours_(TargetColours(config)),
      perception_(colours_, PerceptionParams::FromConfig(config)),
      network_(Letters(colours_), WithEscape(calibrated, config.retrieval())) {
  const config::Brain& b = config.brain();
  if (b.input_noise() > 0) {
    network_.net().set_noise(
        b.input_noise(), config.seed() + static_cast<uint64_t>(robot_id) + b.noise_seed_offset());
  }
  if (b.search_turn_spread_deg() > 0) {
    network_.SetSearchTurns(
        SearchTurnAngles(b.search_turn_deg(), b.search_turn_spread_deg(),
                         SearchTurnSeed(config.seed() + b.noise_seed_offset(), robot_id)));
  }
}

void Forager::Perceive(const SensorData& frame) { perception_.Process(frame, &percept_); }

WheelSpeeds Forager::Move() {
  inputs_.vision = percept_.vision;
  inputs_.target = percept_.target;
  inputs_.proximity = percept_.proximity;
  inputs_.contact = percept_.contact;
  const std::array<double, 2> w = network_.Step(inputs_);
  return {w[0], w[1]};
}

bool Forager::Sees(int c) const {
  const std::array<int, 3>& px = percept_.pixels[static_cast<size_t>(c)];
  return px[0] + px[1] + px[2] > 0;
}

}  // namespace bioforage::agent
