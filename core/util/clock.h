// A monotonic clock in seconds, for timeouts and rates (never for what a run computes).
#ifndef BIOFORAGE_CORE_UTIL_CLOCK_H_
#define BIOFORAGE_CORE_UTIL_CLOCK_H_

#include <algorithm>
#include <chrono>
#include <thread>

namespace bioforage {

inline double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// --realtime: sleeps until `sim_time_s` of simulated time has passed on the wall clock since
// `start_s` (a NowSeconds() value); at once if that is past.
inline void SleepUntilSimTime(double start_s, double sim_time_s) {
  const double due = start_s + sim_time_s;
  std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, due - NowSeconds())));
}

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_CLOCK_H_
