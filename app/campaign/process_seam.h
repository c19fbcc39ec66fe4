// SEAM: the process plumbing the campaign runner and the plots step need, one function each,
// until the shared helpers land (branch house-a): SpawnChild / PollChild / WaitChild / KillGroup
// -> process/child.h (Child::Spawn, Wait, RAII kill + reap), ExitCodeFromStatus ->
// process/child.h, LockFile -> process/domain_lock.h, WriteFileAtomically ->
// core/util/atomic_file.h. Nothing else in app/ forks, waits, decodes a wait status, flocks or
// renames a file into place.
#ifndef BIOFORAGE_APP_CAMPAIGN_PROCESS_SEAM_H_
#define BIOFORAGE_APP_CAMPAIGN_PROCESS_SEAM_H_

#include <sys/types.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bioforage::campaign {

// Writes `text` to path.tmp and renames it to `path`; throws std::runtime_error on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

// Starts args[0] with args in its own process group, stdin from /dev/null, stdout and stderr to
// `log_path`. With `stop_with_parent` the child gets SIGTERM when this process dies. Returns the
// pid; throws std::runtime_error if fork fails.
pid_t SpawnChild(const std::vector<std::string>& args, const std::string& log_path,
                 bool stop_with_parent);

// The exit code of a wait status: the code, or 128 + signal.
int ExitCodeFromStatus(int status);

// The child's exit code if it has ended (reaped), nullopt while it runs; 1 if it is not a child.
std::optional<int> PollChild(pid_t pid);

// Waits up to `seconds` for the child; its exit code, or nullopt after killing and reaping it.
std::optional<int> WaitChild(pid_t pid, double seconds);

// Sends `signal` to the child's process group.
void KillGroup(pid_t pid, int signal);

// Opens (creating) `path` and takes an exclusive flock on it, retrying for up to `wait_s` or
// until `give_up()`; the descriptor is inherited by children, so the lock lives as long as any
// of them. Returns the descriptor, -1 if the file cannot be opened, -2 if the lock is taken.
// `on_wait` is called once when the lock is found taken.
int LockFile(const std::string& path, double wait_s, const std::function<bool()>& give_up,
             const std::function<void()>& on_wait = {});

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_PROCESS_SEAM_H_
