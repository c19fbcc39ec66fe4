// One robot, one agent: two agents started with the same id, on one host or on two,
// must not both drive the robot. Each agent's DDS participant carries its claim in its USER_DATA,
// "bioforage-agent id=2 host=hostB pid=4711 since=1765929600.125"; an agent that sees another
// live participant claim its id compares the two claims: the later one (by wall-clock start,
// ties broken by host then pid) is refused, the earlier one keeps its robot. The later one does
// not act while the earlier one is seen; it is refused only once that one has been seen for
// longer than a grace (over the DDS lease), since a killed agent's participant stays listed until
// its lease ends and its restart must not be refused.
#ifndef BIOFORAGE_AGENT_AGENT_CLAIM_H_
#define BIOFORAGE_AGENT_AGENT_CLAIM_H_

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bioforage::agent {

struct AgentClaim {
  int id = -1;
  std::string host;
  long pid = 0;
  double since_s = 0;  // wall-clock start, s since the epoch

  // The USER_DATA text (above). Host names hold no spaces.
  std::string ToText() const;
  // "host hostB, pid 4711"
  std::string Describe() const;
  // A claim from another participant's USER_DATA; nullopt for anything else (a world, a tool).
  static std::optional<AgentClaim> Parse(const std::string& text);
};

// True when `mine` must give way to `other`: the same id, and `other` started first.
bool YieldsTo(const AgentClaim& mine, const AgentClaim& other);

// Among the other participants' USER_DATA: the earliest claim on `mine.id` that `mine` yields
// to, if any.
std::optional<AgentClaim> Holder(const AgentClaim& mine, const std::vector<std::string>& others);

// Among the other participants' USER_DATA: claims on `mine.id` that yield to `mine` (agents that
// are refused while this one keeps the robot).
std::vector<AgentClaim> Refused(const AgentClaim& mine, const std::vector<std::string>& others);

// Follows the claims an agent sees over time (ClaimWatch::Check with each look at the
// directory): whether it may act, must wait, or is refused.
class ClaimWatch {
 public:
  enum class Verdict { kFree, kWait, kRefused };
  ClaimWatch(AgentClaim mine, double grace_s) : mine_(std::move(mine)), grace_s_(grace_s) {}
  // `others`: the other participants' USER_DATA seen at now_s. Claims for which `gone` (if given)
  // is true are left out: a process known to have ended (on this host: no such pid), whose
  // participant DDS still lists until its lease ends.
  Verdict Check(const std::vector<std::string>& others, double now_s,
                const std::function<bool(const AgentClaim&)>& gone = nullptr);
  const AgentClaim& mine() const { return mine_; }
  // With kWait or kRefused: the agent that holds the robot.
  const AgentClaim& holder() const { return holder_; }
  // Agents refused since the last call (each reported once), for the holder's log.
  std::vector<AgentClaim> TakeNewlyRefused();

 private:
  AgentClaim mine_;
  double grace_s_;
  AgentClaim holder_;
  double holder_since_s_ = -1;  // when the current holder was first seen; -1: none
  std::vector<AgentClaim> refused_seen_;
  std::vector<AgentClaim> newly_refused_;
};

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_AGENT_CLAIM_H_
