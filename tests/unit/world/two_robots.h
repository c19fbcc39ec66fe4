// The world step tests' arena: two robots, one of them on the active target.
#ifndef BIOFORAGE_TESTS_UNIT_WORLD_TWO_ROBOTS_H_
#define BIOFORAGE_TESTS_UNIT_WORLD_TWO_ROBOTS_H_

#include <string>

#include "core/config.h"

namespace bioforage::world {

// Two robots in a 3 m x 2 m arena: robot 0 far from the blue target, robot 1 standing on it
// (under the rule RETRIEVAL_ON_DISC, so that it retrieves it at once: these tests are about who
// may retrieve, not about the rule; world_retrieval_test is).
inline config::Experiment TwoRobots(const std::string& extra = "") {
  return ParseExperiment(
      "arena { name: \"T\" shape: RECTANGLE width_m: 3.0 height_m: 2.0 }\n"
      "target { colour: BLUE position { x: 0.55 y: 0.0 } }\n"
      "sequence: \"B\"\n"
      "robots: 2\n"
      "start { id: 0 position { x: -1.0 y: 0.0 } heading_deg: 0 }\n"
      "start { id: 1 position { x: 0.55 y: 0.0 } heading_deg: 90 }\n"
      "timing { agent_timeout_s: 3 peer_timeout_s: 10 startup_timeout_s: 20 join_wait_s: 5 "
      "lost_wait_s: 30 }\n"
      "retrieval { rule: RETRIEVAL_ON_DISC }\n" +
          extra,
      "test");
}

}  // namespace bioforage::world

#endif  // BIOFORAGE_TESTS_UNIT_WORLD_TWO_ROBOTS_H_
