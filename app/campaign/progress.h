// The campaign's progress on stderr: a bar redrawn in place on a terminal, else one plain line
// per finished run ("[3/8] A1-r3-... ok in 41s ...; 2 running, 0 failed, ETA 2m10s").
#ifndef BIOFORAGE_APP_CAMPAIGN_PROGRESS_H_
#define BIOFORAGE_APP_CAMPAIGN_PROGRESS_H_

#include <chrono>
#include <cstddef>
#include <string>

namespace bioforage::campaign {

class Progress {
 public:
  Progress(size_t total, int jobs);

  void set_done(size_t done) { done_ = done; }
  void set_running(int running) { running_ = running; }
  // Seconds the running runs have been going, summed: the ETA counts them as partly done.
  void set_running_elapsed(double seconds) { running_elapsed_ = seconds; }
  // A run ended after `seconds` (0: it never started); `line` describes it.
  void Finished(const std::string& line, bool ok, double seconds);
  // Redraws the bar (at most every 250 ms) on a terminal.
  void Draw();
  // The last bar and a newline on a terminal.
  void End();
  int failed() const { return failed_; }

 private:
  std::string Eta() const;

  size_t total_;
  int jobs_;
  bool tty_;
  size_t done_ = 0;
  int failed_ = 0;
  int running_ = 0;
  int measured_ = 0;
  double run_seconds_ = 0.0;
  double running_elapsed_ = 0.0;
  std::chrono::steady_clock::time_point last_draw_{};
};

// The progress of a campaign that runs elsewhere (a Slurm job array, followed by polling its
// shards' folders): "12/40 runs done, 1 failed; tasks: 2 running, 3 pending; ETA 5m10s". The ETA
// is the runs left at the rate measured since the first line (the runs done before it are not
// counted: they may come from an earlier submission).
class RemoteProgress {
 public:
  explicit RemoteProgress(size_t total) : total_(total) {}
  std::string Line(size_t done, size_t failed, int running, int pending);

 private:
  size_t total_;
  bool started_ = false;
  size_t done_at_start_ = 0;
  std::chrono::steady_clock::time_point start_{};
};

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_PROGRESS_H_
