#include "app/cli/live_view.h"

#include <bioforage.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#if BIOFORAGE_HAVE_HIGHGUI
#include <opencv2/highgui.hpp>
#endif

#include "core/colours.h"
#include "core/metrics.h"
#include "core/util/clock.h"
#include "transport/dds.h"
#include "transport/topics.h"
#include "viz/topdown.h"

namespace bioforage::cli {

struct Observer::Impl {
  Impl(int domain, const config::Experiment& c, const ViewOptions& view, const std::string& out_dir,
       const NetworkFlags& net, const std::string& secure_dir)
      : cfg(c),
        participant(domain, dds::OnNetwork(net.resolved, {secure_dir, "observer"})),
        target_topic(participant, &bioforage_msg_TargetState_desc, topics::kTargetState),
        reward_topic(participant, &bioforage_msg_Reward_desc, topics::kReward),
        contact_topic(participant, &bioforage_msg_TargetContact_desc, topics::kTargetContact),
        targets(participant, target_topic, topics::LockstepQos()),
        rewards(participant, reward_topic, topics::RewardQos()),
        contacts(participant, contact_topic, topics::EventQos()),
        waitset(participant),
        out(out_dir),
        stability(c.robots(), c.until_stable_cycles() > 0 ? c.until_stable_cycles()
                                                          : metrics::kSolutionWindow) {
    for (config::Colour colour : ParseSequence(cfg.sequence())) sequence.push_back(colour);
    waitset.Attach(targets);
    waitset.Attach(rewards);
    waitset.Attach(contacts);
    snapshot_every = view.snapshot_every;
    if (view.view) {
      const char* display = std::getenv("DISPLAY");
      if (!BIOFORAGE_HAVE_HIGHGUI && snapshot_every == 0) {
        spdlog::warn(
            "--view: this build has no OpenCV highgui (scripts/deps video installs it); writing "
            "a snapshot after every Rw into {}/snapshots instead",
            out);
        snapshot_every = 1;
      } else if (!BIOFORAGE_HAVE_HIGHGUI) {
        spdlog::warn("--view: this build has no OpenCV highgui (scripts/deps video installs it)");
      } else if (display != nullptr && *display != '\0') {
        window = true;
      } else if (snapshot_every == 0) {
        spdlog::warn(
            "--view: no display (DISPLAY is unset); writing a snapshot after every Rw into "
            "{}/snapshots instead",
            out);
        snapshot_every = 1;
      }
    }
    if (window || snapshot_every > 0) {
      state_topic = std::make_unique<dds::Topic<bioforage_msg_WorldState>>(
          participant, &bioforage_msg_WorldState_desc, topics::kWorldState);
      states = std::make_unique<dds::Reader<bioforage_msg_WorldState>>(participant, *state_topic,
                                                                       topics::LockstepQos());
      waitset.Attach(*states);
      picture.poses.resize(cfg.robots());
      picture.alive.assign(cfg.robots(), true);
      picture.trails.resize(cfg.robots());
      picture.retrieved_by.assign(cfg.target_size(), -1);
    }
    if (snapshot_every > 0) std::filesystem::create_directories(out + "/snapshots");
  }

  ~Impl() {
#if BIOFORAGE_HAVE_HIGHGUI
    if (window) cv::destroyAllWindows();
#endif
  }

  void TakeStates() {
    if (!states) return;
    states->TakeAll([&](const bioforage_msg_WorldState* s, const dds_sample_info_t&) {
      if (s == nullptr) return;
      picture.active_target = s->active_target;
      for (uint32_t i = 0; i < s->robots._length; ++i) {
        const bioforage_msg_RobotState& r = s->robots._buffer[i];
        if (r.robot_id < 0 || r.robot_id >= cfg.robots()) continue;
        picture.poses[r.robot_id] = {r.pose.x, r.pose.y, r.pose.theta};
        picture.alive[r.robot_id] = r.alive;
        auto& trail = picture.trails[r.robot_id];
        const cv::Point2d p(r.pose.x, r.pose.y);
        if (trail.empty() || cv::norm(trail.back() - p) > 0.01) trail.push_back(p);
      }
      state_tick = s->tick;
    });
  }

  void Draw(const std::string& path) {
    char caption[160];
    std::snprintf(caption, sizeof caption, "%s  cycle %d of %d  tick %lld  %s",
                  cfg.arena().name().c_str(), cycle, cfg.cycles(),
                  static_cast<long long>(state_tick), current_takers.c_str());
    picture.caption = caption;
    const cv::Mat img = viz::DrawTopDown(cfg, picture);
    if (!path.empty()) {
      if (!cv::imwrite(path, img)) spdlog::error("cannot write {}", path);
    }
#if BIOFORAGE_HAVE_HIGHGUI
    if (window) {
      cv::imshow("bioforage", img);
      cv::waitKey(1);
    }
#endif
  }

  // A retrieval into the record of its cycle (only the first robot on a target in a tick).
  void Keep(const bioforage_msg_TargetContact& c) {
    if (c.colour <= 0 || c.cycle < 0) return;
    Retrievals& r = by_cycle[c.cycle + 1];
    if (c.tick == r.last_tick) return;
    r.last_tick = c.tick;
    r.record.colours.push_back(c.colour);
    r.record.retrievers.push_back(c.robot_id);
  }

  // Rw `cycle` closes its record: the solution so far moves on.
  void CloseCycle(int cycle) {
    const auto it = by_cycle.find(cycle);
    metrics::CycleRecord record;
    if (it != by_cycle.end()) record = std::move(it->second.record);
    record.cycle = cycle;
    stability.Add(record);
    by_cycle.erase(by_cycle.begin(), by_cycle.upper_bound(cycle));
  }

  void Poll(std::chrono::milliseconds timeout) {
    waitset.Wait(timeout);
    TakeStates();
    // Retrievals are kept before the Rw they belong to closes them.
    std::vector<bioforage_msg_TargetContact> fresh;
    contacts.TakeAll([&](const bioforage_msg_TargetContact* c, const dds_sample_info_t&) {
      if (c == nullptr) return;
      fresh.push_back(*c);
      Keep(*c);
    });
    targets.TakeAll([&](const bioforage_msg_TargetState* t, const dds_sample_info_t&) {
      if (t != nullptr && t->tick > tick) tick = t->tick;
    });
    rewards.TakeAll([&](const bioforage_msg_Reward* r, const dds_sample_info_t&) {
      if (r == nullptr || r->cycle <= cycle) return;
      for (int k = cycle + 1; k <= r->cycle; ++k) CloseCycle(k);
      cycle = r->cycle;
      last_rw_time = r->rw_time;
      last_cycle_takers = current_takers;
      if (snapshot_every > 0 && cycle % snapshot_every == 0) {
        TakeStates();
        Draw(out + "/snapshots/cycle-" + std::to_string(cycle) + ".png");
      }
      current_takers.clear();
      for (auto& t : picture.trails) t.clear();
      std::fill(picture.retrieved_by.begin(), picture.retrieved_by.end(), -1);
    });
    for (const bioforage_msg_TargetContact& contact : fresh) {
      const bioforage_msg_TargetContact* c = &contact;
      if (c->colour <= 0) continue;
      // Only the first robot on the target retrieves it; later ones in the same tick do not.
      if (c->tick == last_contact_tick) continue;
      last_contact_tick = c->tick;
      if (!current_takers.empty()) current_takers += " ";
      current_takers += std::string(1, Letter(c->colour)) + ":R" + std::to_string(c->robot_id);
      if (c->target >= 0 && c->target < static_cast<int>(picture.retrieved_by.size())) {
        picture.retrieved_by[c->target] = c->robot_id;
      }
    }
    const double now = NowSeconds();
    if (window && now - last_drawn > 0.05) {
      last_drawn = now;
      Draw("");
    }
  }

  config::Experiment cfg;
  dds::Participant participant;
  dds::Topic<bioforage_msg_TargetState> target_topic;
  dds::Topic<bioforage_msg_Reward> reward_topic;
  dds::Topic<bioforage_msg_TargetContact> contact_topic;
  dds::Reader<bioforage_msg_TargetState> targets;
  dds::Reader<bioforage_msg_Reward> rewards;
  dds::Reader<bioforage_msg_TargetContact> contacts;
  dds::WaitSet waitset;
  std::string out;
  struct Retrievals {
    metrics::CycleRecord record;
    long long last_tick = -1;
  };
  std::map<int, Retrievals> by_cycle;  // by Rw number, until that Rw arrives
  metrics::StableSolution stability;
  std::vector<int> sequence;  // colour values
  int cycle = 0;
  long long tick = 0;
  double last_rw_time = 0.0;
  long long last_contact_tick = -1;
  std::string current_takers;
  std::string last_cycle_takers;
  int snapshot_every = 0;
  bool window = false;
  double last_drawn = 0.0;
  std::unique_ptr<dds::Topic<bioforage_msg_WorldState>> state_topic;
  std::unique_ptr<dds::Reader<bioforage_msg_WorldState>> states;
  viz::TopDownState picture;
  long long state_tick = 0;
};

Observer::Observer(int domain, const config::Experiment& cfg, const ViewOptions& view,
                   const std::string& out, const NetworkFlags& net, const std::string& secure_dir)
    : impl_(std::make_unique<Impl>(domain, cfg, view, out, net, secure_dir)) {}
Observer::~Observer() = default;
void Observer::Poll(std::chrono::milliseconds timeout) { impl_->Poll(timeout); }
int Observer::cycle() const { return impl_->cycle; }
long long Observer::tick() const { return impl_->tick; }
double Observer::last_rw_time() const { return impl_->last_rw_time; }
std::string Observer::last_takers() const {
  return impl_->current_takers.empty() ? impl_->last_cycle_takers : impl_->current_takers;
}

std::string Observer::solution_so_far() const {
  return metrics::SolutionString(impl_->stability.solution(), impl_->sequence);
}
int Observer::solution_held() const { return impl_->stability.length(); }
int Observer::solution_window() const { return impl_->stability.window(); }

}  // namespace bioforage::cli
