// How often a process that dies unasked is started again: the launcher's restart budget (as
// systemd's Restart=on-failure with StartLimitBurst/StartLimitIntervalSec, or an Erlang
// supervisor's intensity and period). A process may crash `limit` times within any `window_s`;
// the next crash within that window spends the budget and the run ends. Each restart waits a
// back-off that doubles with every crash still within the window: first_delay_s, 2x, 4x, ...,
// at most max_delay_s. One budget per process (the launcher keeps one for each).
//
//   RestartBudget budget({.limit = 5, .window_s = 60});
//   if (std::optional<double> delay = budget.OnCrash(now_s)) restart_at = now_s + *delay;
//   else end the run: budget.crashes_in_window() crashes within budget.window_s()
#ifndef BIOFORAGE_CORE_UTIL_RESTART_BUDGET_H_
#define BIOFORAGE_CORE_UTIL_RESTART_BUDGET_H_

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>

namespace bioforage {

struct RestartPolicy {
  int limit = 5;               // restarts allowed within window_s
  double window_s = 60.0;      // the sliding window the limit counts over
  double first_delay_s = 0.2;  // the back-off before the first restart in a window
  double max_delay_s = 5.0;    // the back-off's cap
};

class RestartBudget {
 public:
  explicit RestartBudget(RestartPolicy policy = RestartPolicy()) : policy_(policy) {}

  // The process crashed at now_s: the delay before its restart, or nullopt once the budget is
  // spent (more than `limit` crashes within window_s).
  std::optional<double> OnCrash(double now_s) {
    while (!crashes_.empty() && now_s - crashes_.front() > policy_.window_s) crashes_.pop_front();
    crashes_.push_back(now_s);
    const int n = static_cast<int>(crashes_.size());
    if (n > policy_.limit) return std::nullopt;
    return std::min(policy_.max_delay_s, policy_.first_delay_s * std::pow(2.0, n - 1));
  }
  // The crashes counted in the window at the last OnCrash.
  int crashes_in_window() const { return static_cast<int>(crashes_.size()); }
  const RestartPolicy& policy() const { return policy_; }

 private:
  RestartPolicy policy_;
  std::deque<double> crashes_;
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_RESTART_BUDGET_H_
