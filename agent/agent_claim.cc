#include "agent/agent_claim.h"

#include <cstdio>
#include <sstream>
#include <tuple>

namespace bioforage::agent {
namespace {

constexpr char kPrefix[] = "bioforage-agent";

}  // namespace

std::string AgentClaim::ToText() const {
  char since[32];
  std::snprintf(since, sizeof since, "%.3f", since_s);
  // Appended piece by piece: GCC 12 at -O2 warns (-Warray-bounds, a false positive) on the same
  // text made with operator+ once Eigen and OpenCV are precompiled ahead of it.
  std::string text = kPrefix;
  text += " id=" + std::to_string(id);
  text += " host=" + host;
  text += " pid=" + std::to_string(pid);
  text += " since=";
  text += since;
  return text;
}

std::string AgentClaim::Describe() const { return "host " + host + ", pid " + std::to_string(pid); }

std::optional<AgentClaim> AgentClaim::Parse(const std::string& text) {
  std::istringstream in(text);
  std::string word;
  if (!(in >> word) || word != kPrefix) return std::nullopt;
  AgentClaim c;
  int found = 0;
  while (in >> word) {
    const size_t eq = word.find('=');
    if (eq == std::string::npos) return std::nullopt;
    const std::string key = word.substr(0, eq), value = word.substr(eq + 1);
    try {
      if (key == "id") {
        c.id = std::stoi(value);
      } else if (key == "host") {
        c.host = value;
      } else if (key == "pid") {
        c.pid = std::stol(value);
      } else if (key == "since") {
        c.since_s = std::stod(value);
      } else {
        continue;  // a field of a later version
      }
    } catch (const std::exception&) {
      return std::nullopt;
    }
    ++found;
  }
  if (found < 4 || c.id < 0) return std::nullopt;
  return c;
}

bool YieldsTo(const AgentClaim& mine, const AgentClaim& other) {
  if (mine.id != other.id) return false;
  return std::tie(other.since_s, other.host, other.pid) <
         std::tie(mine.since_s, mine.host, mine.pid);
}

std::optional<AgentClaim> Holder(const AgentClaim& mine, const std::vector<std::string>& others) {
  std::optional<AgentClaim> holder;
  for (const std::string& text : others) {
    std::optional<AgentClaim> c = AgentClaim::Parse(text);
    if (!c || !YieldsTo(mine, *c)) continue;
    if (!holder || YieldsTo(*holder, *c)) holder = c;
  }
  return holder;
}

std::vector<AgentClaim> Refused(const AgentClaim& mine, const std::vector<std::string>& others) {
  std::vector<AgentClaim> out;
  for (const std::string& text : others) {
    std::optional<AgentClaim> c = AgentClaim::Parse(text);
    if (c && c->id == mine.id && YieldsTo(*c, mine)) out.push_back(*c);
  }
  return out;
}

ClaimWatch::Verdict ClaimWatch::Check(const std::vector<std::string>& all, double now_s,
                                      const std::function<bool(const AgentClaim&)>& gone) {
  std::vector<std::string> others;
  for (const std::string& text : all) {
    const std::optional<AgentClaim> c = AgentClaim::Parse(text);
    // Only a claim on this robot matters; `gone` (a /proc read) is asked of those alone, not of
    // every agent of the run (64 agents x 63 others x 4 checks a second).
    if (c && c->id == mine_.id && !(gone && gone(*c))) others.push_back(text);
  }
  for (const AgentClaim& c : Refused(mine_, others)) {
    bool known = false;
    for (const AgentClaim& r : refused_seen_) known = known || (r.host == c.host && r.pid == c.pid);
    if (known) continue;
    refused_seen_.push_back(c);
    newly_refused_.push_back(c);
  }
  const std::optional<AgentClaim> holder = Holder(mine_, others);
  if (!holder) {
    holder_since_s_ = -1;
    return Verdict::kFree;
  }
  if (holder_since_s_ < 0 || holder->host != holder_.host || holder->pid != holder_.pid) {
    holder_ = *holder;
    holder_since_s_ = now_s;
  }
  return now_s - holder_since_s_ > grace_s_ ? Verdict::kRefused : Verdict::kWait;
}

std::vector<AgentClaim> ClaimWatch::TakeNewlyRefused() { return std::exchange(newly_refused_, {}); }

}  // namespace bioforage::agent
