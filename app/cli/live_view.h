// The launcher's DDS observer: follows the run for the progress line and, with --view or
// --snapshot-every, draws the arena top-down from the world's ground truth.
#ifndef BIOFORAGE_CLI_LIVE_VIEW_H_
#define BIOFORAGE_CLI_LIVE_VIEW_H_

#include <chrono>
#include <memory>
#include <string>

#include "core/proto/config.pb.h"
#include "process/network_flags.h"

namespace bioforage::cli {

// What to draw: --view (a window, or snapshots without a display) and --snapshot-every K.
struct ViewOptions {
  bool view = false;
  int snapshot_every = 0;  // Rw cycles between snapshots into OUT/snapshots; 0: none
};

class Observer {
 public:
  // `net`: --peers / --interface of the launcher (default: loopback). secure_dir: join with the
  // identity "observer" of that `bioforage certs` folder (DDS Security), or plain when empty.
  Observer(int domain, const config::Experiment& cfg, const ViewOptions& view,
           const std::string& out, const NetworkFlags& net = {},
           const std::string& secure_dir = "");
  ~Observer();
  // Takes what arrived, waiting up to `timeout` for something.
  void Poll(std::chrono::milliseconds timeout);
  int cycle() const;                // Rw cycles completed
  long long tick() const;           // latest tick acknowledged by the supervisor
  double last_rw_time() const;      // s between the last two Rw
  std::string last_takers() const;  // who took which target in the current/last cycle, "B:2 Y:0"
  // The solution so far, from the retrievals seen, by the --until-stable rule of the run
  // (metrics::StableSolution, window until_stable_cycles or metrics::kSolutionWindow): the
  // paper's notation ("" before the first Rw), and the Rw it has held for, of window().
  std::string solution_so_far() const;
  int solution_held() const;
  int solution_window() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_LIVE_VIEW_H_
