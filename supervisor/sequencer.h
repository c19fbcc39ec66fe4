// The supervisor's pure logic: the activation sequence. Only one target is active at a time; when
// a robot's centre enters it, it is retrieved and the next target of the sequence becomes active;
// when the last one is retrieved the global reward Rw is given and the sequence starts again.
// The run ends after `cycles` Rw, at max_sim_time_s, or (until_stable_cycles W > 0) once the
// solution has been the same for W Rw (metrics::StableSolution), whichever comes first.
#ifndef BIOFORAGE_SUPERVISOR_SEQUENCER_H_
#define BIOFORAGE_SUPERVISOR_SEQUENCER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/proto/config.pb.h"

namespace bioforage::supervisor {

struct RetrievalEvent {
  int64_t tick = 0;
  double sim_time = 0.0;
  int cycle = 1;  // the 1-based activation sequence it belongs to
  int robot = 0;
  int target = 0;        // index into the config's targets
  int colour = 0;        // config::Colour
  int sequence_pos = 0;  // 0-based
};

struct RwEvent {
  int cycle = 0;  // 1 for the first Rw
  int64_t tick = 0;
  double sim_time = 0.0;
  double rw_time_s = 0.0;          // since the previous Rw or the start
  std::vector<double> distance_m;  // per robot: distance travelled during the cycle
  double space = 0.0;              // sum of distance_m / the sequence's closed tour length
  std::vector<int> retrievers;     // per sequence position
  std::vector<int> colours;        // per sequence position
};

class Sequencer {
 public:
  explicit Sequencer(const config::Experiment& config);

  struct Result {
    std::optional<RetrievalEvent> retrieval;
    std::optional<RwEvent> rw;
  };
  // One world tick: `on_target` lists the robots that may retrieve the active target (the
  // world's retrieval rule), nearest first: the first retrieves it and is alone credited (the
  // world shows the colour under it alone, so it alone stores it in its STM); travelled_m is
  // each robot's distance since the start (if it goes down, a world restarted from a
  // checkpoint, what was lost still counts for the cycle).
  Result Step(int64_t tick, double sim_time, const std::vector<int>& on_target,
              const std::vector<double>& travelled_m);

  // Takes up a run that a supervisor before this one started (docs/faults.md): the Rw cycles it
  // counted and the retrievals it recorded, in order. Afterwards the sequencer is where it was
  // after the last of them.
  void Resume(const std::vector<RwEvent>& cycles, const std::vector<RetrievalEvent>& retrievals);

  int active_target() const;  // index into the config's targets; -1 once finished
  int active_colour() const;  // config::Colour; 0 once finished
  int sequence_pos() const { return pos_; }
  int cycles_completed() const { return cycles_; }
  bool finished() const { return finished_; }
  const std::string& end_reason() const { return end_reason_; }
  // The solution so far and its stretch (window until_stable_cycles, or metrics::kSolutionWindow
  // when off); with until_stable_cycles > 0 the run ends "stable" once stability().stable().
  const metrics::StableSolution& stability() const { return stability_; }
  // Length of the closed tour through the targets in sequence order, m (the normaliser of
  // `space`: the least distance one robot alone needs per cycle, from target centre to centre).
  double tour_length_m() const { return tour_length_m_; }
  const std::vector<int>& sequence_targets() const { return sequence_targets_; }

 private:
  // Ends the run after a Rw if it is stable (until_stable_cycles) or has its cycles.
  void FinishIfDone();
  std::vector<int> sequence_targets_;  // target index per sequence position
  std::vector<int> sequence_colours_;
  int robots_;
  int cycles_wanted_;
  int until_stable_;
  double max_sim_time_s_;
  double tour_length_m_ = 0.0;
  int pos_ = 0;
  int cycles_ = 0;
  bool finished_ = false;
  std::string end_reason_;
  double last_rw_time_ = 0.0;
  std::vector<double> travelled_at_last_rw_;
  std::vector<double> last_travelled_;  // per robot, at the previous step
  std::vector<int> retrievers_;
  metrics::StableSolution stability_;
};

}  // namespace bioforage::supervisor

#endif  // BIOFORAGE_SUPERVISOR_SEQUENCER_H_
