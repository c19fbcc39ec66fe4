// The fault schedule of `bioforage run --faults "SPEC"` / `--faults-file FILE` / `--chaos
// SEED[:MEAN_S]`, parsed and checked without running anything (docs/faults.md is the reference).
//
//   SPEC    := EVENT { (';' | newline) EVENT }        ('#' starts a comment up to the line end)
//   EVENT   := ACTION TARGET ['fresh'] TRIGGER ['for' DURATION]
//   ACTION  := kill | restart | pause
//   TARGET  := world | supervisor | agent-N | agent-random | agent-specialist-COLOUR
//   TRIGGER := '@cycle' N      once N Rw cycles are done
//            | '@tick' N       once the supervisor acknowledged tick N
//            | '@+' DURATION   DURATION after the previous event of the schedule fired
//   DURATION := a number of seconds followed by 's' (1s, 2.5s)
//
// 'fresh' (restart of an agent only) starts it without its saved state; 'for' (pause only, and
// required there) says when SIGCONT follows the SIGSTOP. agent-random is drawn from the run's seed
// when the event fires; agent-specialist-COLOUR is the live robot with the highest vision
// threshold for COLOUR at that time (ties to the lower id). A restart of agent-random or of
// agent-specialist-COLOUR restarts the agent the latest kill or pause of that same target picked.
#ifndef BIOFORAGE_CORE_FAULTS_H_
#define BIOFORAGE_CORE_FAULTS_H_

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage::faults {

// A bad fault schedule: the message names the source, the event (1-based, and its text) and the
// column in it. The launcher exits kExitBadInput with it.
class FaultSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class Action { kKill, kRestart, kPause };
enum class Trigger { kCycle, kTick, kAfter };

struct Target {
  enum class Kind { kWorld, kSupervisor, kAgent, kAgentRandom, kAgentSpecialist };
  Kind kind = Kind::kWorld;
  int agent = -1;    // kAgent: the robot id
  int colour = 0;    // kAgentSpecialist: a config::Colour
  std::string text;  // as written: "agent-2", "agent-specialist-blue"
};

struct Event {
  int index = 0;     // 1-based position in the schedule
  std::string text;  // the event as written (trimmed)
  Action action = Action::kKill;
  Target target;
  bool fresh = false;  // restart without the saved state
  Trigger trigger = Trigger::kCycle;
  int64_t at = 0;        // kCycle: cycles; kTick: tick
  double after_s = 0.0;  // kAfter: s after the previous event fired
  double for_s = 0.0;    // pause: s until SIGCONT
};

// Parses a schedule; `source` names it in errors ("--faults", a file name). Throws
// FaultSpecError. An empty schedule (only blanks and comments) is an empty list.
std::vector<Event> ParseSchedule(const std::string& spec, const std::string& source);
// The shorthand "ID@K" of `bioforage run --kill-agent` and of a campaign's `fault { kill_agent }`:
// the event "kill agent-ID @cycle K", the one syntax's (ValidateSchedule checks the id). Throws
// FaultSpecError naming `source`.
Event ParseKillAgent(const std::string& text, const std::string& source);
// Checks a parsed schedule against the run's config: agent ids below robots, specialist colours
// among the config's target colours. Throws FaultSpecError.
void ValidateSchedule(const std::vector<Event>& events, const config::Experiment& cfg,
                      const std::string& source);

// How long the run's processes wait for a lost world or supervisor with this schedule:
// timing.lost_wait_s, raised so that its longest `pause world` / `pause supervisor` (past
// peer_timeout_s) is waited for with kLostWaitMarginS to spare.
constexpr double kLostWaitMarginS = 30.0;
double LostWaitFor(const std::vector<Event>& events, const config::Timing& timing);

const char* ToString(Action action);  // "kill", "restart", "pause"

// --chaos SEED[:MEAN_S]: kill a random agent (with --chaos-all: or the world or the supervisor)
// after an exponentially distributed wait of mean MEAN_S (default 30 s), restart it
// kChaosDownS later; repeat.
struct ChaosOptions {
  uint64_t seed = 0;
  double mean_s = 30.0;
  bool all = false;
};
inline constexpr double kChaosDownS = 1.0;
// Parses "SEED" or "SEED:MEAN_S" (MEAN_S > 0); throws FaultSpecError naming --chaos.
ChaosOptions ParseChaos(const std::string& text);

class Chaos {
 public:
  Chaos(const ChaosOptions& options, int robots);
  struct Fault {
    double wait_s = 0.0;  // after the previous fault's restart
    std::string process;  // "world", "supervisor", "agent-N"
  };
  Fault Next();

 private:
  ChaosOptions options_;
  int robots_;
  std::mt19937_64 rng_;
};

// The process name an agent id is run as: "agent-2".
std::string AgentName(int id);

}  // namespace bioforage::faults

#endif  // BIOFORAGE_CORE_FAULTS_H_
