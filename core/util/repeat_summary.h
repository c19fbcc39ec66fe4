// Summarises a stream of repeated messages: the first of a kind is passed on at once; repeats
// within `window_s` are only counted, and when the window has ended (seen at the next message,
// or at Flush) one line says how many there were. Messages of the same kind are the same text
// with their numbers blanked ("send to 127.0.0.1:7413 failed" = "send to 127.0.0.1:7415 failed").
// Not thread-safe. Used for Cyclone DDS's own warnings (transport/cyclone_log.h).
#ifndef BIOFORAGE_CORE_UTIL_REPEAT_SUMMARY_H_
#define BIOFORAGE_CORE_UTIL_REPEAT_SUMMARY_H_

#include <map>
#include <string>
#include <vector>

namespace bioforage {

class RepeatSummary {
 public:
  explicit RepeatSummary(double window_s = 1.0) : window_s_(window_s) {}
  // A message at time now_s; returns the lines to log now (the message itself when it is the
  // first of its kind in the window, and summaries of windows that have ended).
  std::vector<std::string> Add(const std::string& message, double now_s);
  // Summaries of every kind with uncounted repeats (at exit).
  std::vector<std::string> Flush(double now_s);
  // The kind of a message: its text with digit runs replaced by '#', trailing space dropped.
  static std::string Kind(const std::string& message);

 private:
  struct Seen {
    std::string last;       // the last message of the kind, as written
    double window_start_s;  // when the current window began
    long repeats = 0;       // suppressed since the window began
  };
  static std::string SummaryLine(const Seen& seen, double span_s);
  double window_s_;
  std::map<std::string, Seen> kinds_;
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_REPEAT_SUMMARY_H_
