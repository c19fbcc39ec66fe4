#include "app/campaign/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "app/runs/format.h"

namespace bioforage::campaign {

Progress::Progress(size_t total, int jobs) : total_(total), jobs_(jobs), tty_(isatty(2) != 0) {}

void Progress::Finished(const std::string& line, bool ok, double seconds) {
  ++done_;
  if (!ok) ++failed_;
  if (seconds > 0) {
    ++measured_;
    run_seconds_ += seconds;
    running_elapsed_ = std::max(0.0, running_elapsed_ - seconds);  // it was counted there
  }
  if (tty_) {
    if (!ok) std::fprintf(stderr, "\r\033[K%s\n", line.c_str());
  } else {
    std::fprintf(stderr, "[%zu/%zu] %s; %d running, %d failed, ETA %s\n", done_, total_,
                 line.c_str(), running_, failed_, Eta().c_str());
  }
  last_draw_ = {};
  Draw();
}

void Progress::Draw() {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  const int filled =
      total_ == 0 ? kWidth : static_cast<int>(kWidth * static_cast<double>(done_) / total_);
  std::string bar(static_cast<size_t>(filled), '#');
  bar += std::string(static_cast<size_t>(kWidth - filled), '.');
  std::fprintf(stderr, "\r\033[K[%s] %zu/%zu done, %d running, %d failed, ETA %s", bar.c_str(),
               done_, total_, running_, failed_, Eta().c_str());
  std::fflush(stderr);
}

void Progress::End() {
  if (!tty_) return;
  last_draw_ = {};
  Draw();
  std::fprintf(stderr, "\n");
}

std::string Progress::Eta() const {
  if (done_ >= total_) return "0s";
  if (measured_ == 0) return "?";
  const double mean = run_seconds_ / measured_;
  const double left = static_cast<double>(total_ - done_);
  // Runs still to go at the mean run time, less what the running ones have done already.
  const double work = std::max(0.0, mean * left - running_elapsed_);
  return FormatDuration(work / std::max(1, std::min<int>(jobs_, static_cast<int>(left))));
}

std::string RemoteProgress::Line(size_t done, size_t failed, int running, int pending) {
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    done_at_start_ = done;
    start_ = now;
  }
  std::string eta = "?";
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (done >= total_) {
    eta = "0s";
  } else if (done > done_at_start_ && elapsed > 0) {
    const double rate = static_cast<double>(done - done_at_start_) / elapsed;
    eta = FormatDuration(static_cast<double>(total_ - done) / rate);
  }
  return std::to_string(done) + "/" + std::to_string(total_) + " runs done, " +
         std::to_string(failed) + " failed; tasks: " + std::to_string(running) + " running, " +
         std::to_string(pending) + " pending; ETA " + eta;
}

}  // namespace bioforage::campaign
