#include "supervisor/sequencer.h"

#include <cmath>
#include <stdexcept>

#include "core/colours.h"

namespace bioforage::supervisor {

Sequencer::Sequencer(const config::Experiment& config)
    : robots_(config.robots()),
      cycles_wanted_(config.cycles()),
      until_stable_(config.until_stable_cycles()),
      max_sim_time_s_(config.max_sim_time_s()),
      travelled_at_last_rw_(config.robots(), 0.0),
      last_travelled_(config.robots(), 0.0),
      stability_(config.robots(), config.until_stable_cycles() > 0 ? config.until_stable_cycles()
                                                                   : metrics::kSolutionWindow) {
  for (config::Colour c : ParseSequence(config.sequence())) {
    int index = -1;
    for (int i = 0; i < config.target_size(); ++i) {
      if (config.target(i).colour() == c) index = i;
    }
    if (index < 0) throw std::invalid_argument("sequence colour without a target");
    sequence_targets_.push_back(index);
    sequence_colours_.push_back(c);
  }
  const size_t n = sequence_targets_.size();
  if (n > 1) {
    for (size_t i = 0; i < n; ++i) {
      const auto& a = config.target(sequence_targets_[i]).position();
      const auto& b = config.target(sequence_targets_[(i + 1) % n]).position();
      tour_length_m_ += std::hypot(a.x() - b.x(), a.y() - b.y());
    }
  }
  retrievers_.assign(n, -1);
}

void Sequencer::Resume(const std::vector<RwEvent>& cycles,
                       const std::vector<RetrievalEvent>& retrievals) {
  for (const RwEvent& rw : cycles) {
    cycles_ = rw.cycle;
    last_rw_time_ = rw.sim_time;
    for (int r = 0; r < robots_ && r < static_cast<int>(rw.distance_m.size()); ++r) {
      travelled_at_last_rw_[r] += rw.distance_m[r];
      last_travelled_[r] = travelled_at_last_rw_[r];
    }
    metrics::CycleRecord record;
    record.cycle = rw.cycle;
    record.colours = sequence_colours_;
    record.retrievers = rw.retrievers;
    stability_.Add(record);
  }
  retrievers_.assign(sequence_targets_.size(), -1);
  pos_ = 0;
  for (const RetrievalEvent& e : retrievals) {
    if (e.cycle != cycles_ + 1 || e.sequence_pos < 0 ||
        e.sequence_pos >= static_cast<int>(sequence_targets_.size())) {
      continue;  // of a cycle already counted
    }
    retrievers_[e.sequence_pos] = e.robot;
    pos_ = e.sequence_pos + 1;
  }
  FinishIfDone();
}

void Sequencer::FinishIfDone() {
  if (until_stable_ > 0 && stability_.stable()) {
    finished_ = true;
    end_reason_ = metrics::RunStatusReason(metrics::RunStatus::kStable);
  } else if (cycles_ >= cycles_wanted_) {
    finished_ = true;
    end_reason_ = "cycles done";
  }
}

int Sequencer::active_target() const { return finished_ ? -1 : sequence_targets_[pos_]; }

int Sequencer::active_colour() const { return finished_ ? 0 : sequence_colours_[pos_]; }

Sequencer::Result Sequencer::Step(int64_t tick, double sim_time, const std::vector<int>& on_target,
                                  const std::vector<double>& travelled_m) {
  Result result;
  if (finished_) return result;
  // A world restarted from its checkpoint puts robots back where they were, their travelled
  // distance too: what they travelled since the last Rw and lost is still counted.
  for (int r = 0; r < robots_ && r < static_cast<int>(travelled_m.size()); ++r) {
    if (travelled_m[r] < last_travelled_[r]) {
      travelled_at_last_rw_[r] -= last_travelled_[r] - travelled_m[r];
    }
    last_travelled_[r] = travelled_m[r];
  }
  if (!on_target.empty()) {
    RetrievalEvent ev;
    ev.tick = tick;
    ev.sim_time = sim_time;
    ev.cycle = cycles_ + 1;
    ev.robot = on_target.front();
    ev.target = sequence_targets_[pos_];
    ev.colour = sequence_colours_[pos_];
    ev.sequence_pos = pos_;
    retrievers_[pos_] = ev.robot;
    result.retrieval = ev;
    ++pos_;
    if (pos_ == static_cast<int>(sequence_targets_.size())) {
      RwEvent rw;
      rw.cycle = ++cycles_;
      rw.tick = tick;
      rw.sim_time = sim_time;
      rw.rw_time_s = sim_time - last_rw_time_;
      rw.distance_m.resize(robots_, 0.0);
      double group = 0.0;
      for (int r = 0; r < robots_; ++r) {
        const double now = r < static_cast<int>(travelled_m.size()) ? travelled_m[r] : 0.0;
        rw.distance_m[r] = now - travelled_at_last_rw_[r];
        travelled_at_last_rw_[r] = now;
        group += rw.distance_m[r];
      }
      rw.space = tour_length_m_ > 0 ? group / tour_length_m_ : group;
      rw.retrievers = retrievers_;
      rw.colours = sequence_colours_;
      result.rw = rw;
      last_rw_time_ = sim_time;
      retrievers_.assign(sequence_targets_.size(), -1);
      pos_ = 0;
      metrics::CycleRecord record;
      record.cycle = rw.cycle;
      record.colours = rw.colours;
      record.retrievers = rw.retrievers;
      stability_.Add(record);
      FinishIfDone();
    }
  }
  if (!finished_ && max_sim_time_s_ > 0 && sim_time >= max_sim_time_s_) {
    finished_ = true;
    end_reason_ = "max sim time";
  }
  return result;
}

}  // namespace bioforage::supervisor
