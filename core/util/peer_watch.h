// "Is my peer gone?", one rule for every node: a peer not heard from yet is given
// startup_timeout_s from the start of the watch; once heard, it is *lost* after peer_timeout_s of
// silence (logged, and the run waits for it or for a restarted one) and *gone* after
// lost_wait_s more (the watcher gives up). The world watches the supervisor's acks, the
// supervisor the world's states, an agent the world's frames (and the Rw a frame announces).
//
// The watcher's own sleep is not the peer's silence: a watcher stopped (SIGSTOP, a suspended
// machine) and continued sees a jump of its clock between two looks; that time is taken off
// the silence (SleepWatch, Excuse), so a node that was the one asleep does not declare its peers
// lost.
#ifndef BIOFORAGE_CORE_UTIL_PEER_WATCH_H_
#define BIOFORAGE_CORE_UTIL_PEER_WATCH_H_

namespace bioforage {

// The watcher's own clock: a gap between two looks longer than kAsleepGapS means the process was
// asleep (stopped and continued); every node looks at least every 100 ms while it waits.
class SleepWatch {
 public:
  static constexpr double kAsleepGapS = 2.0;
  explicit SleepWatch(double now_s) : looked_s_(now_s) {}
  // Looks at the clock; returns the seconds asleep since the last look (0: it was not).
  double Look(double now_s) {
    const double gap = now_s - looked_s_;
    looked_s_ = now_s;
    return gap > kAsleepGapS ? gap : 0.0;
  }

 private:
  double looked_s_;
};

class PeerWatch {
 public:
  PeerWatch(double startup_timeout_s, double peer_timeout_s, double now_s, double lost_wait_s = 0.0)
      : startup_timeout_s_(startup_timeout_s),
        peer_timeout_s_(peer_timeout_s),
        lost_wait_s_(lost_wait_s),
        last_s_(now_s) {}

  // The peer spoke at now_s. Returns true if it had been lost (it is back).
  bool Heard(double now_s) {
    const bool back = lost_;
    heard_ = true;
    lost_ = false;
    last_s_ = now_s;
    return back;
  }
  // The watcher was asleep for slept_s (SleepWatch): not the peer's silence.
  void Excuse(double slept_s) { last_s_ += slept_s; }
  bool heard() const { return heard_; }
  // Seconds since the peer last spoke (or since the watch began), the watcher's sleep excused.
  double silent_s(double now_s) const { return now_s - last_s_; }
  // The timeout after which the watcher gives up now.
  double limit_s() const { return heard_ ? peer_timeout_s_ + lost_wait_s_ : startup_timeout_s_; }
  bool Gone(double now_s) const { return silent_s(now_s) > limit_s(); }
  // Heard once and silent past peer_timeout_s.
  bool Lost(double now_s) const { return heard_ && silent_s(now_s) > peer_timeout_s_; }
  // True once when the peer becomes lost (to log it); again only after it was heard again.
  bool TakeLost(double now_s) {
    if (lost_ || !Lost(now_s)) return false;
    lost_ = true;
    return true;
  }
  double peer_timeout_s() const { return peer_timeout_s_; }
  double lost_wait_s() const { return lost_wait_s_; }

 private:
  double startup_timeout_s_;
  double peer_timeout_s_;
  double lost_wait_s_;
  double last_s_;
  bool heard_ = false;
  bool lost_ = false;
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_PEER_WATCH_H_
