#include "transport/cyclone_log.h"

#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "core/util/clock.h"
#include "core/util/repeat_summary.h"

namespace bioforage::dds {

namespace {

struct CycloneLog {
  std::mutex mu;
  RepeatSummary summary{1.0};
};

CycloneLog& Log() {
  static CycloneLog* log = new CycloneLog;  // never destroyed: Cyclone may log until exit
  return *log;
}

void Emit(uint32_t priority, const std::vector<std::string>& lines) {
  for (const std::string& line : lines) {
    if (priority & (DDS_LC_FATAL | DDS_LC_ERROR)) {
      spdlog::error("cyclone: {}", line);
    } else {
      spdlog::warn("cyclone: {}", line);
    }
  }
}

void Sink(void*, const dds_log_data_t* data) {
  try {
    if (data == nullptr || data->message == nullptr) return;
    // Log-sink messages carry no header (the header is for trace files).
    const std::string message(data->message, data->size);
    CycloneLog& log = Log();
    std::lock_guard<std::mutex> lock(log.mu);
    Emit(data->priority, log.summary.Add(message, NowSeconds()));
  } catch (...) {
    // A log sink called from Cyclone's threads must never throw.
  }
}

}  // namespace

void FlushCycloneLogSummary() {
  try {
    CycloneLog& log = Log();
    std::lock_guard<std::mutex> lock(log.mu);
    Emit(DDS_LC_WARNING, log.summary.Flush(NowSeconds()));
  } catch (...) {
  }
}

void InstallCycloneLogSummary() {
  static const bool installed = [] {
    spdlog::default_logger();  // made before the exit handler, so it outlives it
    dds_set_log_sink(&Sink, nullptr);
    std::atexit(&FlushCycloneLogSummary);
    return true;
  }();
  (void)installed;
}

}  // namespace bioforage::dds
