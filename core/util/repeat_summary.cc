#include "core/util/repeat_summary.h"

#include <cctype>
#include <cstdio>

namespace bioforage {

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

std::vector<std::string> RepeatSummary::Flush(double now) {
  std::vector<std::string> out;
  for (auto& [kind, seen] : kinds_) {
    if (seen.repeats > 0) out.push_back(SummaryLine(seen, now - seen.window_start_s));
    seen.repeats = 0;
  }
  return out;
}

}  // namespace bioforage
