// Cyclone DDS's own log (its warnings and errors; its tracing stays at the XML's "warning"),
// routed into spdlog and summarised: during a network outage Cyclone warns once per send
// ("ddsi_udp_conn_write to udp/127.0.0.1:7413 failed with retcode -1"), hundreds of lines a
// second. The first of a kind is logged at once; repeats within a second are counted, and one
// line per second (or at the next message, or at exit) says how many there were.
#ifndef BIOFORAGE_TRANSPORT_CYCLONE_LOG_H_
#define BIOFORAGE_TRANSPORT_CYCLONE_LOG_H_

namespace bioforage::dds {

// Routes Cyclone's log (dds_set_log_sink) through a RepeatSummary (core/util/repeat_summary.h) into
// spdlog (errors at error, the rest at warning). Idempotent; the sink never throws. Called by every
// dds::Participant.
void InstallCycloneLogSummary();
// Logs the pending repeat counts (also done at process exit).
void FlushCycloneLogSummary();

}  // namespace bioforage::dds

#endif  // BIOFORAGE_TRANSPORT_CYCLONE_LOG_H_
