// A monotonic clock in seconds, for timeouts and rates (never for what a run computes).
#ifndef BIOFORAGE_CORE_UTIL_CLOCK_H_
#define BIOFORAGE_CORE_UTIL_CLOCK_H_

#include <chrono>

namespace bioforage {

inline double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_CLOCK_H_
