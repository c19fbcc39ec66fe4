// Each search rotation's own angle (brain.search_turn_spread_deg, docs/model.md "Searching in
// steps of 45 deg"): the paper's rotation is "about 45 deg", so each rotation draws its angle
// uniformly from [mean - spread, mean + spread), from a seeded stream of its own.
#ifndef BIOFORAGE_AGENT_SEARCH_TURNS_H_
#define BIOFORAGE_AGENT_SEARCH_TURNS_H_

#include <cstdint>

#include "core/util/random.h"

namespace bioforage::agent {

class SearchTurnAngles {
 public:
  // mean_deg > 0 (brain.search_turn_deg), 0 <= spread_deg < mean_deg; throws
  // std::invalid_argument otherwise.
  SearchTurnAngles(double mean_deg, double spread_deg, uint64_t seed);

  // The angle of the next rotation, deg.
  double Next() { return mean_deg_ + spread_deg_ * (2.0 * rng_.Uniform01() - 1.0); }

  double mean_deg() const { return mean_deg_; }
  double spread_deg() const { return spread_deg_; }

 private:
  double mean_deg_;
  double spread_deg_;
  PortableRandom rng_;
};

// The seed of robot `robot_id`'s search-rotation stream in a run of seed `seed`.
inline uint64_t SearchTurnSeed(uint64_t seed, int robot_id) {
  return StreamSeed(seed, RandomStream::kSearchTurn, static_cast<uint64_t>(robot_id));
}

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_SEARCH_TURNS_H_
