// What a launcher follows of a run, from the run's own messages (no DDS here): the Rw count, the
// latest acknowledged tick, who took which target, the solution forming (for the progress line),
// and, with --view or --snapshot-every, the arena top-down from the world's ground truth. The
// DDS observer (app/cli/live_view.h) feeds it what it takes from the domain; the one-process
// executor (app/cli/inproc_run.h) feeds it the same messages directly.
#ifndef BIOFORAGE_CLI_RUN_WATCH_H_
#define BIOFORAGE_CLI_RUN_WATCH_H_

#include <memory>
#include <string>
#include <vector>

#include "core/messages.h"
#include "core/proto/config.pb.h"

namespace bioforage::cli {

// What to draw: --view (a window, or snapshots without a display) and --snapshot-every K.
struct ViewOptions {
  bool view = false;
  int snapshot_every = 0;  // Rw cycles between snapshots into OUT/snapshots; 0: none
};

// The launcher's view of a run, for its progress line.
class RunProgress {
 public:
  virtual ~RunProgress() = default;
  virtual int cycle() const = 0;                // Rw cycles completed
  virtual long long tick() const = 0;           // latest tick acknowledged by the supervisor
  virtual double last_rw_time() const = 0;      // s between the last two Rw
  virtual std::string last_takers() const = 0;  // who took which target this cycle, "B:R2 Y:R0"
  // The solution so far, from the retrievals seen, by the --until-stable rule of the run
  // (metrics::StableSolution, window until_stable_cycles or metrics::kSolutionWindow): the
  // paper's notation ("" before the first Rw), and the Rw it has held for, of window().
  virtual std::string solution_so_far() const = 0;
  virtual int solution_held() const = 0;
  virtual int solution_window() const = 0;
};

class RunWatch : public RunProgress {
 public:
  RunWatch(const config::Experiment& cfg, const ViewOptions& view, const std::string& out);
  ~RunWatch() override;

  // Whether it draws (and so wants every world state).
  bool wants_states() const;
  void OnState(const WorldStateMsg& state);
  // What arrived together: the world's contacts, the supervisor's acks and its Rw (contacts are
  // kept before the Rw they belong to closes them).
  void OnEvents(const std::vector<TargetContactMsg>& contacts,
                const std::vector<TargetStateMsg>& acks, const std::vector<RewardMsg>& rewards);

  int cycle() const override;
  long long tick() const override;
  double last_rw_time() const override;
  std::string last_takers() const override;
  std::string solution_so_far() const override;
  int solution_held() const override;
  int solution_window() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_RUN_WATCH_H_
