#include "process/domain_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>

#include "core/util/clock.h"

namespace bioforage {
namespace {

// The descriptor holding domain's lock, or -1 if another process holds it.
int TryLockOne(const DomainLockOptions& options, int domain) {
  const std::string path = DomainLock::LockPath(options.prefix, domain);
  const int flags = O_CREAT | O_RDWR | (options.inherit ? 0 : O_CLOEXEC);
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) return -1;
  if (flock(fd, LOCK_EX | LOCK_NB) == 0) return fd;
  ::close(fd);
  return -1;
}

// All of first .. first + count - 1 at once, or none (then *taken is the one held elsewhere).
std::vector<int> TryLockRange(const DomainLockOptions& options, int first, int count, int* taken) {
  std::vector<int> fds;
  for (int d = first; d < first + count; ++d) {
    const int fd = TryLockOne(options, d);
    if (fd < 0) {
      for (int f : fds) ::close(f);
      if (taken != nullptr) *taken = d;
      return {};
    }
    fds.push_back(fd);
  }
  return fds;
}

std::string Range(int lo, int hi) { return std::to_string(lo) + ".." + std::to_string(hi); }

}  // namespace

std::string DomainLock::LockPath(const std::string& prefix, int domain) {
  return prefix + std::to_string(domain) + ".lock";
}

DomainLock DomainLock::TakeFree(int lo, int hi, const DomainLockOptions& options) {
  return TakeConsecutive(1, lo, hi, options);
}

DomainLock DomainLock::TakeConsecutive(int count, int lo, int hi,
                                       const DomainLockOptions& options) {
  const int span = hi - lo + 1 - count + 1;  // the possible first domains
  if (count < 1 || span < 1) {
    throw std::invalid_argument("cannot take " + std::to_string(count) + " domains in " +
                                Range(lo, hi));
  }
  std::random_device rd;
  const int start = static_cast<int>(rd() % static_cast<unsigned>(span));
  for (int i = 0; i < span; ++i) {
    const int first = lo + (start + i) % span;
    std::vector<int> fds = TryLockRange(options, first, count, nullptr);
    if (!fds.empty()) return DomainLock(first, std::move(fds));
  }
  throw std::runtime_error(
      (count == 1 ? std::string("no free DDS domain in ")
                  : "no " + std::to_string(count) + " consecutive free DDS domains in ") +
      Range(lo, hi) + " (lock files " + options.prefix + "D.lock)");
}

std::optional<DomainLock> DomainLock::TryTake(int first, int count,
                                              const DomainLockOptions& options, int* taken) {
  const double deadline = NowSeconds() + options.wait_s;
  for (;;) {
    std::vector<int> fds = TryLockRange(options, first, count, taken);
    if (!fds.empty()) return DomainLock(first, std::move(fds));
    if (NowSeconds() >= deadline || (options.stop && options.stop())) return std::nullopt;
    // flock has no timed wait; the holder is another process, so retry at a human pace.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

DomainLock::DomainLock(DomainLock&& other) noexcept
    : first_(std::exchange(other.first_, -1)), fds_(std::exchange(other.fds_, {})) {}

DomainLock& DomainLock::operator=(DomainLock&& other) noexcept {
  if (this != &other) {
    Release();
    first_ = std::exchange(other.first_, -1);
    fds_ = std::exchange(other.fds_, {});
  }
  return *this;
}

DomainLock::~DomainLock() { Release(); }

void DomainLock::Release() {
  for (int fd : fds_) ::close(fd);
  fds_.clear();
}

}  // namespace bioforage
