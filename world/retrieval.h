// The retrieval rule (config.retrieval.rule; docs/model.md, "Retrieval"): which of the robots
// whose centre is on the active target's disc may retrieve it, and which one does. Pure: it
// sees only who is on the disc, never positions or physics; WorldSim feeds it once per tick.
//
// - RETRIEVAL_ON_DISC (default): any robot on the disc retrieves it, at once.
// - RETRIEVAL_ENTER: a robot retrieves the active target by entering its disc. A robot on the
//   disc when the target becomes active, or the one that has just retrieved it (a sequence may
//   activate the same target again), must leave the disc and come back.
//
// Whatever the rule, one robot retrieves: the nearest to the centre among those allowed (ties by
// lower id). It alone is credited by the supervisor and it alone has the target sensor show the
// colour, so it alone stores the colour in its STM.
#ifndef BIOFORAGE_WORLD_RETRIEVAL_H_
#define BIOFORAGE_WORLD_RETRIEVAL_H_

#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage::world {

class RetrievalRule {
 public:
  // One robot on the active disc now.
  struct OnDisc {
    int robot = 0;
    double distance_m = 0;  // from the disc's centre
    bool able = true;       // may retrieve at all (enabled: its agent is live)
  };

  RetrievalRule(config::Retrieval::Rule rule, int robots);

  config::Retrieval::Rule rule() const { return rule_; }

  // The active target changed (to another one or to none). on[i]: robot i's centre is on the
  // new target's disc now; under ENTER those robots must leave it first.
  void Activate(const std::vector<bool>& on);
  // After each world step, on[i] for the active target: a robot off the disc may retrieve it
  // once it enters.
  void Update(const std::vector<bool>& on);
  // `robot` has retrieved the active target: under ENTER it must leave before it retrieves it
  // again.
  void Retrieved(int robot);

  // Whether the rule lets `robot` retrieve the active target if it is on its disc.
  bool armed(int robot) const;

  // Whether the rule lets robot o.robot, on the disc, retrieve the target: able and armed.
  bool Allows(const OnDisc& o) const { return o.able && armed(o.robot); }
  // The retrieval order of two robots the rule allows: nearer the centre first, ties by lower id.
  static bool Precedes(const OnDisc& a, const OnDisc& b) {
    return a.distance_m != b.distance_m ? a.distance_m < b.distance_m : a.robot < b.robot;
  }

  // Of the robots on the disc, those that may retrieve the target, nearest first (ties by lower
  // id): the first retrieves it.
  std::vector<int> Retrievers(std::vector<OnDisc> on_disc) const;

 private:
  config::Retrieval::Rule rule_;
  std::vector<bool> armed_;
};

}  // namespace bioforage::world

#endif  // BIOFORAGE_WORLD_RETRIEVAL_H_
