// "Is my peer gone?", one rule for every node: a peer not heard from yet is given
// startup_timeout_s from the start of the watch; once heard, it is gone after peer_timeout_s of
// silence. The world watches the supervisor's acks, the supervisor the world's states, an agent
// the world's frames (and the Rw a frame announces).
#ifndef BIOFORAGE_CORE_UTIL_PEER_WATCH_H_
#define BIOFORAGE_CORE_UTIL_PEER_WATCH_H_

namespace bioforage {

class PeerWatch {
 public:
  PeerWatch(double startup_timeout_s, double peer_timeout_s, double now_s)
      : startup_timeout_s_(startup_timeout_s), peer_timeout_s_(peer_timeout_s), last_s_(now_s) {}

  // The peer spoke at now_s.
  void Heard(double now_s) {
    heard_ = true;
    last_s_ = now_s;
  }
  bool heard() const { return heard_; }
  // Seconds since the peer last spoke (or since the watch began).
  double silent_s(double now_s) const { return now_s - last_s_; }
  // The timeout that applies now.
  double limit_s() const { return heard_ ? peer_timeout_s_ : startup_timeout_s_; }
  bool Gone(double now_s) const { return silent_s(now_s) > limit_s(); }

 private:
  double startup_timeout_s_;
  double peer_timeout_s_;
  double last_s_;
  bool heard_ = false;
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_PEER_WATCH_H_
