#include "agent/search_turns.h"

#include <cmath>
#include <stdexcept>

namespace bioforage::agent {

SearchTurnAngles::SearchTurnAngles(double mean_deg, double spread_deg, uint64_t seed)
    : mean_deg_(mean_deg), spread_deg_(spread_deg), rng_(seed) {
  if (!(mean_deg > 0) || !std::isfinite(mean_deg) || !(spread_deg >= 0) ||
      !(spread_deg < mean_deg)) {
    throw std::invalid_argument("search turns need mean > 0 and 0 <= spread < mean, deg");
  }
}

}  // namespace bioforage::agent
