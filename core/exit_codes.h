// The exit codes of every bioforage executable, defined once (docs/outputs.md lists them).
#ifndef BIOFORAGE_CORE_EXIT_CODES_H_
#define BIOFORAGE_CORE_EXIT_CODES_H_

namespace bioforage {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     // anything else went wrong (a peer gone, a run failed)
inline constexpr int kExitBadInput = 2;    // a bad flag, config, spec, record or fault schedule
inline constexpr int kExitMaxSimTime = 3;  // stopped by max_sim_time_s before the cycles asked
inline constexpr int kExitStalled = 3;     // stopped by the stall detector (no Rw for stall_time_s)
// The supervisor could not write a file of the run (a full disk): not restarted, the run ends.
inline constexpr int kExitWriteFailed = 4;
inline constexpr int kExitSigint = 130;   // stopped by SIGINT (128 + 2)
inline constexpr int kExitSigterm = 143;  // stopped by SIGTERM (128 + 15)

// 128 + signal, the shell's convention for a process ended by a signal.
constexpr int ExitCodeForSignal(int signal) { return 128 + signal; }

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_EXIT_CODES_H_
