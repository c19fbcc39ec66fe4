// Cyclone DDS's own log (its warnings and errors; its tracing stays at the XML's "warning"),
// routed into spdlog and summarised: during a network outage Cyclone warns once per send
// ("ddsi_udp_conn_write to udp/127.0.0.1:7413 failed with retcode -1"), hundreds of lines a
// second. The first of a kind is logged at once; repeats within a second are counted, and one
// line per second (or at the next message, or at exit) says how many there were.
#ifndef BIOFORAGE_TRANSPORT_CYCLONE_LOG_H_
#define BIOFORAGE_TRANSPORT_CYCLONE_LOG_H_

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace bioforage::dds {

// The pure bookkeeping, for tests: messages of the same kind (the text with its numbers
// blanked) are one kind.
class RepeatSummary {
 public:
  explicit RepeatSummary(double window_s = 1.0) : window_s_(window_s) {}
  // A message at time now_s; returns the lines to log now (the message itself when it is the
  // first of its kind in the window, and summaries of windows that have ended).
  std::vector<std::string> Add(const std::string& message, double now_s);
  // Summaries of every kind with uncounted repeats (at exit).
  std::vector<std::string> Flush();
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

// Routes Cyclone's log (dds_set_log_sink) through a RepeatSummary into spdlog (errors at error,
// the rest at warning). Idempotent; the sink never throws. Called by every dds::Participant.
void InstallCycloneLogSummary();
// Logs the pending repeat counts (also done at process exit).
void FlushCycloneLogSummary();

}  // namespace bioforage::dds

#endif  // BIOFORAGE_TRANSPORT_CYCLONE_LOG_H_
