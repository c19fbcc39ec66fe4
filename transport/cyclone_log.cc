#include "transport/cyclone_log.h"

#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "core/util/clock.h"

namespace bioforage::dds {

std::string RepeatSummary::Kind(const std::string& message) {
  std::string kind;
  bool in_digits = false;
  for (char c : message) {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      if (!in_digits) kind += '#';
      in_digits = true;
    } else {
      kind += c;
      in_digits = false;
    }
  }
  while (!kind.empty() && std::isspace(static_cast<unsigned char>(kind.back()))) kind.pop_back();
  return kind;
}

std::string RepeatSummary::SummaryLine(const Seen& seen, double span_s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " (repeated %ld times in %.1f s)", seen.repeats, span_s);
  return seen.last + buf;
}

std::vector<std::string> RepeatSummary::Add(const std::string& message, double now_s) {
  std::vector<std::string> out;
  std::string text = message;
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  // Windows that have ended, of every kind: their counts are due.
  for (auto& [kind, seen] : kinds_) {
    if (seen.repeats > 0 && now_s - seen.window_start_s >= window_s_) {
      out.push_back(SummaryLine(seen, now_s - seen.window_start_s));
      seen.repeats = 0;
      seen.window_start_s = now_s;
    }
  }
  const std::string kind = Kind(text);
  auto it = kinds_.find(kind);
  if (it == kinds_.end() || now_s - it->second.window_start_s >= window_s_) {
    kinds_[kind] = Seen{text, now_s, 0};
    out.push_back(text);
  } else {
    it->second.last = text;
    ++it->second.repeats;
  }
  return out;
}

std::vector<std::string> RepeatSummary::Flush() {
  std::vector<std::string> out;
  const double now = NowSeconds();
  for (auto& [kind, seen] : kinds_) {
    if (seen.repeats > 0) out.push_back(SummaryLine(seen, now - seen.window_start_s));
    seen.repeats = 0;
  }
  return out;
}

namespace {

struct CycloneLog {
  std::mutex mu;
  RepeatSummary summary;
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
    const size_t skip = data->hdrsize < data->size ? data->hdrsize : 0;
    const std::string message(data->message + skip, data->size - skip);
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
    Emit(DDS_LC_WARNING, log.summary.Flush());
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
