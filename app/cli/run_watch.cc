#include "app/cli/run_watch.h"

#include <spdlog/spdlog.h>

#include <algorithm>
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
#include "viz/topdown.h"

namespace bioforage::cli {

struct RunWatch::Impl {
  Impl(const config::Experiment& c, const ViewOptions& view, const std::string& out_dir)
      : cfg(c),
        out(out_dir),
        stability(c.robots(), c.until_stable_cycles() > 0 ? c.until_stable_cycles()
                                                          : metrics::kSolutionWindow) {
    for (config::Colour colour : ParseSequence(cfg.sequence())) sequence.push_back(colour);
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

  bool draws() const { return window || snapshot_every > 0; }

  void OnState(const WorldStateMsg& s) {
    if (!draws()) return;
    picture.active_target = s.active_target;
    for (const RobotStateMsg& r : s.robots) {
      if (r.robot < 0 || r.robot >= cfg.robots()) continue;
      picture.poses[r.robot] = r.pose;
      picture.alive[r.robot] = r.alive;
      auto& trail = picture.trails[r.robot];
      const cv::Point2d p(r.pose.x, r.pose.y);
      if (trail.empty() || cv::norm(trail.back() - p) > 0.01) trail.push_back(p);
    }
    state_tick = s.tick;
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
  void Keep(const TargetContactMsg& c) {
    if (c.colour <= 0 || c.cycle < 0) return;
    Retrievals& r = by_cycle[c.cycle + 1];
    if (c.tick == r.last_tick) return;
    r.last_tick = c.tick;
    r.record.colours.push_back(c.colour);
    r.record.retrievers.push_back(c.robot);
  }

  // Rw `cycle` closes its record: the solution so far moves on.
  void CloseCycle(int closed) {
    const auto it = by_cycle.find(closed);
    metrics::CycleRecord record;
    if (it != by_cycle.end()) record = std::move(it->second.record);
    record.cycle = closed;
    stability.Add(record);
    by_cycle.erase(by_cycle.begin(), by_cycle.upper_bound(closed));
  }

  void OnReward(const RewardMsg& r) {
    if (r.cycle <= cycle) return;
    for (int k = cycle + 1; k <= r.cycle; ++k) CloseCycle(k);
    cycle = r.cycle;
    last_rw_time = r.rw_time_s;
    last_cycle_takers = current_takers;
    if (snapshot_every > 0 && cycle % snapshot_every == 0) {
      Draw(out + "/snapshots/cycle-" + std::to_string(cycle) + ".png");
    }
    current_takers.clear();
    for (auto& t : picture.trails) t.clear();
    std::fill(picture.retrieved_by.begin(), picture.retrieved_by.end(), -1);
  }

  void Took(const TargetContactMsg& c) {
    if (c.colour <= 0) return;
    // Only the first robot on the target retrieves it; later ones in the same tick do not.
    if (c.tick == last_contact_tick) return;
    last_contact_tick = c.tick;
    if (!current_takers.empty()) current_takers += " ";
    current_takers += std::string(1, Letter(c.colour)) + ":R" + std::to_string(c.robot);
    if (c.target >= 0 && c.target < static_cast<int>(picture.retrieved_by.size())) {
      picture.retrieved_by[c.target] = c.robot;
    }
  }

  void OnEvents(const std::vector<TargetContactMsg>& contacts,
                const std::vector<TargetStateMsg>& acks, const std::vector<RewardMsg>& rewards) {
    for (const TargetContactMsg& c : contacts) Keep(c);
    for (const TargetStateMsg& t : acks) tick = std::max<long long>(tick, t.tick);
    for (const RewardMsg& r : rewards) OnReward(r);
    for (const TargetContactMsg& c : contacts) Took(c);
    const double now = NowSeconds();
    if (window && now - last_drawn > 0.05) {
      last_drawn = now;
      Draw("");
    }
  }

  config::Experiment cfg;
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
  viz::TopDownState picture;
  long long state_tick = 0;
};

RunWatch::RunWatch(const config::Experiment& cfg, const ViewOptions& view, const std::string& out)
    : impl_(std::make_unique<Impl>(cfg, view, out)) {}
RunWatch::~RunWatch() = default;
bool RunWatch::wants_states() const { return impl_->draws(); }
void RunWatch::OnState(const WorldStateMsg& state) { impl_->OnState(state); }
void RunWatch::OnEvents(const std::vector<TargetContactMsg>& contacts,
                        const std::vector<TargetStateMsg>& acks,
                        const std::vector<RewardMsg>& rewards) {
  impl_->OnEvents(contacts, acks, rewards);
}
int RunWatch::cycle() const { return impl_->cycle; }
long long RunWatch::tick() const { return impl_->tick; }
double RunWatch::last_rw_time() const { return impl_->last_rw_time; }
std::string RunWatch::last_takers() const {
  return impl_->current_takers.empty() ? impl_->last_cycle_takers : impl_->current_takers;
}
std::string RunWatch::solution_so_far() const {
  return metrics::SolutionString(impl_->stability.solution(), impl_->sequence);
}
int RunWatch::solution_held() const { return impl_->stability.length(); }
int RunWatch::solution_window() const { return impl_->stability.window(); }

}  // namespace bioforage::cli
