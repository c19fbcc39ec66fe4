#include "world/lockstep.h"

#include <cmath>

namespace bioforage {

Lockstep::Lockstep(int robots, double agent_timeout_s)
    : slots_(robots), agent_timeout_s_(agent_timeout_s) {}

void Lockstep::BeginTick(int64_t tick, double now_s) {
  tick_ = tick;
  for (Slot& s : slots_) {
    s.answered = false;
    s.command = WheelSpeeds{};
    s.waiting_since_s = now_s;
  }
}

Lockstep::CommandResult Lockstep::OnCommand(int robot, int64_t tick, uint64_t writer,
                                            WheelSpeeds speeds, double now_s, int partition) {
  if (robot < 0 || robot >= robots()) {
    ++dropped_;
    return CommandResult::kUnknownRobot;
  }
  if (partition >= 0 && partition != robot) {
    ++dropped_;
    return CommandResult::kWrongPartition;
  }
  Slot& s = slots_[robot];
  bool joined = false;
  if (!s.live) {
    // A hello, or any answer, from a robot that is not live: its agent (re)joined. It is waited
    // for from the current tick on; the timeout counts from now.
    s.live = true;
    s.writer = writer;
    s.answered = false;
    s.waiting_since_s = now_s;
    joined = true;
  } else if (s.writer != writer && tick >= 0) {
    // Restarted faster than it was noticed gone. (A hello alone does not take the robot: it may
    // come from a second agent with this id, which refuses itself, agent/agent_claim.h.)
    s.writer = writer;
  }
  if (tick < 0) return joined ? CommandResult::kJoined : CommandResult::kHello;
  if (tick < tick_) {
    ++dropped_;
    return joined ? CommandResult::kJoined : CommandResult::kStale;
  }
  if (tick > tick_) {
    ++dropped_;
    return CommandResult::kFuture;
  }
  if (s.answered) {
    ++dropped_;
    return CommandResult::kDuplicate;
  }
  s.answered = true;
  if (!std::isfinite(speeds.left) || !std::isfinite(speeds.right)) {
    ++dropped_;
    s.command = WheelSpeeds{};
    return CommandResult::kBadValue;
  }
  s.command = speeds;
  return joined ? CommandResult::kJoined : CommandResult::kAccepted;
}

bool Lockstep::OnAgentGone(int robot, uint64_t writer, int partition) {
  if (robot < 0 || robot >= robots()) return false;
  if (partition >= 0 && partition != robot) return false;
  Slot& s = slots_[robot];
  if (!s.live) return false;
  if (writer != 0 && s.writer != writer) return false;  // an older process of this id
  s.live = false;
  s.answered = false;
  s.command = WheelSpeeds{};
  return true;
}

void Lockstep::OnSupervisorAck(int64_t tick) {
  if (tick > acked_) acked_ = tick;
}

void Lockstep::RestartWait(double since_s) {
  for (Slot& s : slots_) s.waiting_since_s = since_s;
}

std::vector<int> Lockstep::ExpireSilent(double now_s) {
  std::vector<int> expired;
  for (int r = 0; r < robots(); ++r) {
    Slot& s = slots_[r];
    if (s.live && !s.answered && now_s - s.waiting_since_s >= agent_timeout_s_) {
      s.live = false;
      s.command = WheelSpeeds{};
      expired.push_back(r);
    }
  }
  return expired;
}

bool Lockstep::Complete() const {
  if (acked_ < tick_) return false;
  for (const Slot& s : slots_) {
    if (s.live && !s.answered) return false;
  }
  return true;
}

int Lockstep::live_count() const {
  int n = 0;
  for (const Slot& s : slots_) n += s.live ? 1 : 0;
  return n;
}

std::string Lockstep::DescribeWaiting() const {
  std::string out;
  for (int r = 0; r < robots(); ++r) {
    if (slots_[r].live && !slots_[r].answered) {
      out += out.empty() ? "agents " : ", ";
      out += std::to_string(r);
    }
  }
  if (acked_ < tick_) out += out.empty() ? "supervisor" : "; supervisor";
  return out.empty() ? "nothing" : out;
}

const char* ToString(Lockstep::CommandResult result) {
  switch (result) {
    case Lockstep::CommandResult::kAccepted:
      return "accepted";
    case Lockstep::CommandResult::kHello:
      return "hello";
    case Lockstep::CommandResult::kJoined:
      return "joined";
    case Lockstep::CommandResult::kStale:
      return "stale tick";
    case Lockstep::CommandResult::kFuture:
      return "future tick";
    case Lockstep::CommandResult::kDuplicate:
      return "duplicate";
    case Lockstep::CommandResult::kUnknownRobot:
      return "unknown robot id";
    case Lockstep::CommandResult::kWrongPartition:
      return "written in another robot's partition";
    case Lockstep::CommandResult::kBadValue:
      return "non-finite wheel speeds";
  }
  return "?";
}

}  // namespace bioforage
