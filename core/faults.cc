#include "core/faults.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "core/colours.h"
#include "core/util/utf8.h"

namespace bioforage::faults {
namespace {

struct Token {
  std::string text;
  int column = 0;  // 1-based, in the event's text
};

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<Token> Tokens(const std::string& text) {
  std::vector<Token> out;
  size_t i = 0;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    const size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    out.push_back(Token{text.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return out;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Builds errors about one event.
class EventParser {
 public:
  EventParser(const std::string& source, int index, const std::string& text)
      : source_(source), index_(index), text_(text), tokens_(Tokens(text)) {}

  Event Parse() {
    Event e;
    e.index = index_;
    e.text = text_;
    e.action = ParseAction(Expect("an action (kill, restart, pause)"));
    e.target =
        ParseTarget(Expect("a target (world, supervisor, agent-N, agent-random, "
                           "agent-specialist-COLOUR)"));
    if (Peek() == "fresh") {
      if (e.action != Action::kRestart || e.target.kind == Target::Kind::kWorld ||
          e.target.kind == Target::Kind::kSupervisor) {
        Fail(tokens_[pos_], "'fresh' goes only with the restart of an agent");
      }
      e.fresh = true;
      ++pos_;
    }
    ParseTrigger(&e);
    if (Peek() == "for") {
      const Token& t = tokens_[pos_++];
      if (e.action != Action::kPause) Fail(t, "'for' goes only with pause");
      e.for_s = ParseDuration(Expect("a duration after 'for' (e.g. 4s)"), "");
    } else if (e.action == Action::kPause) {
      Fail(End(), "pause needs 'for DURATION' (e.g. 'pause agent-1 @cycle 5 for 4s')");
    }
    if (pos_ < tokens_.size()) Fail(tokens_[pos_], "unexpected '" + tokens_[pos_].text + "'");
    return e;
  }

  [[noreturn]] void Fail(const Token& at, const std::string& message) const {
    throw FaultSpecError(source_ + ": fault " + std::to_string(index_) + " ('" + text_ +
                         "'), column " + std::to_string(at.column) + ": " + message);
  }

 private:
  Token End() const { return Token{"", static_cast<int>(text_.size()) + 1}; }
  std::string Peek() const { return pos_ < tokens_.size() ? Lower(tokens_[pos_].text) : ""; }
  const Token& Expect(const std::string& what) {
    if (pos_ >= tokens_.size()) Fail(End(), "expected " + what);
    return tokens_[pos_++];
  }

  Action ParseAction(const Token& t) const {
    const std::string a = Lower(t.text);
    if (a == "kill") return Action::kKill;
    if (a == "restart") return Action::kRestart;
    if (a == "pause") return Action::kPause;
    Fail(t, "unknown action '" + t.text + "' (kill, restart, pause)");
  }

  Target ParseTarget(const Token& t) const {
    Target target;
    target.text = Lower(t.text);
    const std::string& s = target.text;
    if (s == "world") return target;
    target.kind = Target::Kind::kSupervisor;
    if (s == "supervisor") return target;
    target.kind = Target::Kind::kAgentRandom;
    if (s == "agent-random") return target;
    const std::string specialist = "agent-specialist-";
    if (s.rfind(specialist, 0) == 0) {
      target.kind = Target::Kind::kAgentSpecialist;
      target.colour = ParseColour(s.substr(specialist.size()));
      if (target.colour == 0) {
        Fail(t, "unknown colour '" + t.text.substr(specialist.size()) +
                    "' (a colour name such as blue, or its letter)");
      }
      return target;
    }
    if (s.rfind("agent-", 0) == 0 && s.size() > 6 &&
        std::all_of(s.begin() + 6, s.end(), [](char c) { return std::isdigit(c) != 0; }) &&
        s.size() < 6 + 7) {
      target.kind = Target::Kind::kAgent;
      target.agent = std::stoi(s.substr(6));
      return target;
    }
    Fail(t, "unknown target '" + t.text +
                "' (world, supervisor, agent-N, agent-random, agent-specialist-COLOUR)");
  }

  static int ParseColour(const std::string& s) {
    for (int c = 1; c <= kNumColours; ++c) {
      if (s == Info(c).name) return c;
    }
    if (s.size() == 1) return ColourFromLetter(s[0]);
    return 0;
  }

  void ParseTrigger(Event* e) {
    const Token& t = Expect("a trigger (@cycle N, @tick N, @+Ns)");
    const std::string s = Lower(t.text);
    if (s == "@cycle" || s == "@tick") {
      e->trigger = s == "@cycle" ? Trigger::kCycle : Trigger::kTick;
      const Token& n = Expect("a number after " + t.text);
      e->at = ParseCount(n);
      return;
    }
    if (s.rfind("@+", 0) == 0) {
      e->trigger = Trigger::kAfter;
      e->after_s = ParseDuration(t, "@+");
      return;
    }
    Fail(t, "expected a trigger (@cycle N, @tick N, @+Ns), got '" + t.text + "'");
  }

  int64_t ParseCount(const Token& t) const {
    const bool digits =
        !t.text.empty() && t.text.size() < 16 &&
        std::all_of(t.text.begin(), t.text.end(), [](char c) { return std::isdigit(c) != 0; });
    if (!digits) Fail(t, "expected a whole number >= 0, got '" + t.text + "'");
    return std::stoll(t.text);
  }

  // "1s", "2.5s" (after `prefix`): seconds >= 0.
  double ParseDuration(const Token& t, const std::string& prefix) const {
    const std::string body = t.text.substr(prefix.size());
    const std::string msg =
        "expected a duration such as " + prefix + "2s or " + prefix + "0.5s, got '" + t.text + "'";
    if (body.size() < 2 || std::tolower(body.back()) != 's') Fail(t, msg);
    const std::string number = body.substr(0, body.size() - 1);
    if (!std::all_of(number.begin(), number.end(),
                     [](char c) { return std::isdigit(c) != 0 || c == '.'; })) {
      Fail(t, msg);
    }
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(number, &used);
    } catch (const std::exception&) {
      Fail(t, msg);
    }
    if (used != number.size() || !std::isfinite(v) || v > 1e6) Fail(t, msg);
    return v;
  }

  const std::string& source_;
  int index_;
  std::string text_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
};

}  // namespace

std::vector<Event> ParseSchedule(const std::string& spec, const std::string& source) {
  if (!ValidUtf8(spec)) throw FaultSpecError(source + ": not valid UTF-8 text");
  std::vector<Event> events;
  std::string current;
  bool comment = false;
  auto flush = [&] {
    const std::string text = Trim(current);
    current.clear();
    if (text.empty()) return;
    EventParser parser(source, static_cast<int>(events.size()) + 1, text);
    events.push_back(parser.Parse());
  };
  for (char c : spec) {
    if (c == '\n') {
      comment = false;
      flush();
    } else if (comment) {
      continue;
    } else if (c == '#') {
      comment = true;
    } else if (c == ';') {
      flush();
    } else {
      current += c;
    }
  }
  flush();
  return events;
}

Event ParseKillAgent(const std::string& text, const std::string& source) {
  const size_t at = text.find('@');
  auto digits = [](const std::string& s, size_t most) {
    return !s.empty() && s.size() <= most &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (at == std::string::npos || !digits(text.substr(0, at), 6) ||
      !digits(text.substr(at + 1), 15)) {
    throw FaultSpecError(source +
                         " wants ID@K (kill agent ID once K Rw cycles are done), e.g. 1@2, "
                         "got '" +
                         text + "'");
  }
  const std::string id = std::to_string(std::stoi(text.substr(0, at)));
  const std::string cycle = std::to_string(std::stoll(text.substr(at + 1)));
  return ParseSchedule("kill agent-" + id + " @cycle " + cycle, source).at(0);
}

void ValidateSchedule(const std::vector<Event>& events, const config::Experiment& cfg,
                      const std::string& source) {
  std::set<int> colours;
  for (const config::Target& t : cfg.target()) colours.insert(t.colour());
  for (const Event& e : events) {
    const std::string where = source + ": fault " + std::to_string(e.index) + " ('" + e.text + "')";
    if (e.target.kind == Target::Kind::kAgent && e.target.agent >= cfg.robots()) {
      throw FaultSpecError(where + ": no robot " + std::to_string(e.target.agent) +
                           " in a run of " + std::to_string(cfg.robots()) +
                           " robots (agent-0 .. agent-" + std::to_string(cfg.robots() - 1) + ")");
    }
    if (e.target.kind == Target::Kind::kAgentSpecialist && colours.count(e.target.colour) == 0) {
      throw FaultSpecError(where + ": the config has no " + Info(e.target.colour).name + " target");
    }
  }
}

const char* ToString(Action action) {
  switch (action) {
    case Action::kKill:
      return "kill";
    case Action::kRestart:
      return "restart";
    case Action::kPause:
      return "pause";
  }
  return "?";
}

ChaosOptions ParseChaos(const std::string& text) {
  ChaosOptions o;
  const std::string msg =
      "--chaos wants SEED or SEED:MEAN_S (MEAN_S seconds > 0), e.g. 7:30, got '" + text + "'";
  const size_t colon = text.find(':');
  const std::string seed = text.substr(0, colon);
  if (seed.empty() || seed.size() > 19 ||
      !std::all_of(seed.begin(), seed.end(), [](char c) { return std::isdigit(c) != 0; })) {
    throw FaultSpecError(msg);
  }
  o.seed = std::stoull(seed);
  if (colon == std::string::npos) return o;
  const std::string mean = text.substr(colon + 1);
  size_t used = 0;
  try {
    o.mean_s = std::stod(mean, &used);
  } catch (const std::exception&) {
    throw FaultSpecError(msg);
  }
  if (used != mean.size() || !std::isfinite(o.mean_s) || o.mean_s <= 0) throw FaultSpecError(msg);
  return o;
}

Chaos::Chaos(const ChaosOptions& options, int robots)
    : options_(options), robots_(robots), rng_(options.seed ^ 0x6368616f73ULL) {}

Chaos::Fault Chaos::Next() {
  // Drawn by hand (not std::exponential_distribution) so a seed gives the same schedule with
  // every standard library.
  const double u = (static_cast<double>(rng_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  Fault f;
  f.wait_s = -options_.mean_s * std::log(u);
  const int choices = robots_ + (options_.all ? 2 : 0);
  const int pick = static_cast<int>(rng_() % static_cast<uint64_t>(choices));
  f.process = pick < robots_ ? AgentName(pick) : (pick == robots_ ? "world" : "supervisor");
  return f;
}

double LostWaitFor(const std::vector<Event>& events, const config::Timing& timing) {
  double wait = timing.lost_wait_s();
  for (const Event& e : events) {
    const bool peer =
        e.target.kind == Target::Kind::kWorld || e.target.kind == Target::Kind::kSupervisor;
    if (e.action == Action::kPause && peer) {
      wait = std::max(wait, e.for_s - timing.peer_timeout_s() + kLostWaitMarginS);
    }
  }
  return wait;
}

std::string AgentName(int id) { return "agent-" + std::to_string(id); }

}  // namespace bioforage::faults
