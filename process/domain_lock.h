// Host-wide locks on DDS domain ids, so two runs (or two tests, or two campaigns) on one host
// never share a domain. A domain D is taken by flock(2) on the file PREFIX + D + ".lock", held
// until the DomainLock object goes (or, when `inherit` is set, until every child process that
// inherited the descriptor has gone too: a run's processes keep its domain taken).
//
//   DomainLock run = DomainLock::TakeFree(1, 99);              // bioforage run: any free domain
//   DomainLock jobs = DomainLock::TakeConsecutive(4, 150, 229, DomainLock::kTestPrefix);
//   auto given = DomainLock::TryTake(first, jobs, {.wait_s = 2.0});  // campaign: these ones
#ifndef BIOFORAGE_PROCESS_DOMAIN_LOCK_H_
#define BIOFORAGE_PROCESS_DOMAIN_LOCK_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bioforage {

struct DomainLockOptions {
  // The lock files' prefix: kRunPrefix for bioforage run and campaign, kTestPrefix for tests.
  std::string prefix = "/tmp/bioforage-domain-";
  // Child processes inherit the descriptors (no O_CLOEXEC), so they hold the lock too.
  bool inherit = true;
  // TryTake only: how long to keep trying for a domain that is taken (s), and a predicate that
  // gives up early (a stop signal arrived).
  double wait_s = 0.0;
  std::function<bool()> stop;
};

class DomainLock {
 public:
  static constexpr char kRunPrefix[] = "/tmp/bioforage-domain-";
  static constexpr char kTestPrefix[] = "/tmp/bioforage-test-domain-";

  // One free domain in lo..hi, tried from a random start; throws std::runtime_error if none.
  static DomainLock TakeFree(int lo, int hi, const DomainLockOptions& options = {});
  // `count` consecutive free domains in lo..hi; throws std::runtime_error if there are none.
  static DomainLock TakeConsecutive(int count, int lo, int hi,
                                    const DomainLockOptions& options = {});
  // Exactly the domains first .. first + count - 1, retrying for options.wait_s; nullopt if one
  // stays taken (then *taken, if given, is that domain).
  static std::optional<DomainLock> TryTake(int first, int count,
                                           const DomainLockOptions& options = {},
                                           int* taken = nullptr);

  DomainLock(DomainLock&& other) noexcept;
  DomainLock& operator=(DomainLock&& other) noexcept;
  DomainLock(const DomainLock&) = delete;
  DomainLock& operator=(const DomainLock&) = delete;
  ~DomainLock();

  int first() const { return first_; }  // the (first) domain held
  int count() const { return static_cast<int>(fds_.size()); }
  // The lock file of domain `domain` under `prefix`.
  static std::string LockPath(const std::string& prefix, int domain);

 private:
  DomainLock(int first, std::vector<int> fds) : first_(first), fds_(std::move(fds)) {}
  void Release();

  int first_ = -1;
  std::vector<int> fds_;
};

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_DOMAIN_LOCK_H_
