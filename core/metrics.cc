#include "core/metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

#include "core/colours.h"

namespace bioforage::metrics {
namespace {

// Position of a colour in the sequence; colours not in it come after, by colour value.
int SequenceRank(int colour, const std::vector<int>& sequence) {
  const auto it = std::find(sequence.begin(), sequence.end(), colour);
  if (it != sequence.end()) return static_cast<int>(it - sequence.begin());
  return static_cast<int>(sequence.size()) + colour;
}

std::string ColourLetter(int colour) {
  if (colour >= 1 && colour <= kNumColours) return std::string(1, Letter(colour));
  return "?" + std::to_string(colour);
}

int CountActive(const std::vector<float>& thresholds, double i_ina) {
  int n = 0;
  for (float v : thresholds) {
    if (Attracted(v, i_ina)) ++n;
  }
  return n;
}

struct StatusNames {
  RunStatus status;
  const char* name;
  const char* reason;
};
constexpr StatusNames kStatusNames[] = {
    {RunStatus::kPending, "pending", "pending"},
    {RunStatus::kRunning, "running", "running"},
    {RunStatus::kOk, "ok", "cycles done"},
    {RunStatus::kMaxSimTime, "max_sim_time", "max sim time"},
    {RunStatus::kFailed, "failed", "failed"},
    {RunStatus::kInterrupted, "interrupted", "interrupted"},
    {RunStatus::kWorldGone, "world_gone", "world gone"},
    {RunStatus::kStable, "stable", "stable"},
    {RunStatus::kStalled, "stalled", "stalled"},
    {RunStatus::kLauncherKilled, "launcher_killed", "launcher killed"},
    {RunStatus::kCrashed, "crashed", "crashed"},
    {RunStatus::kWriteFailed, "write_failed", "write failed"},
};

const StatusNames& NamesOf(RunStatus status) {
  for (const StatusNames& n : kStatusNames) {
    if (n.status == status) return n;
  }
  return kStatusNames[static_cast<int>(RunStatus::kFailed)];
}

// The solution over the cycles [first, last) (SolutionOverWindow's rule): robot i takes colour
// c if it retrieved c in at least min_share of them.
template <typename It>
Solution SolutionOfCycles(It first, It last, int robots, double min_share) {
  Solution solution(static_cast<size_t>(std::max(robots, 0)));
  // counts[robot][colour]: the number of cycles of the window in which the robot retrieved it.
  std::vector<std::map<int, int>> counts(solution.size());
  size_t n = 0;
  for (It it = first; it != last; ++it, ++n) {
    const CycleRecord& cycle = *it;
    std::vector<std::set<int>> taken(solution.size());
    const size_t positions = std::min(cycle.colours.size(), cycle.retrievers.size());
    for (size_t p = 0; p < positions; ++p) {
      const int robot = cycle.retrievers[p];
      if (robot < 0 || robot >= static_cast<int>(solution.size())) continue;
      taken[static_cast<size_t>(robot)].insert(cycle.colours[p]);
    }
    for (size_t r = 0; r < taken.size(); ++r) {
      for (int c : taken[r]) ++counts[r][c];
    }
  }
  if (n == 0) return solution;
  const double needed = min_share * static_cast<double>(n);
  for (size_t r = 0; r < solution.size(); ++r) {
    for (const auto& [colour, count] : counts[r]) {
      if (static_cast<double>(count) >= needed - 1e-9) solution[r].insert(colour);
    }
  }
  return solution;
}

RetrievalCount operator+(RetrievalCount a, RetrievalCount b) {
  return {a.fitting + b.fitting, a.total + b.total};
}
RetrievalCount operator-(RetrievalCount a, RetrievalCount b) {
  return {a.fitting - b.fitting, a.total - b.total};
}

// N_s / N_i; 0 for N_i = 0.
double Share(RetrievalCount n) {
  return n.total == 0 ? 0.0 : static_cast<double>(n.fitting) / static_cast<double>(n.total);
}

// One cycle's contribution to N_s and N_i under `count`.
RetrievalCount Counted(const CycleRecord& cycle, const Solution& solution,
                       SpecialisationCount count) {
  if (count == SpecialisationCount::kRetrievals) return RetrievalMatches(cycle, solution);
  return {CycleMatches(cycle, solution) ? 1 : 0, 1};
}

}  // namespace

int SolutionWindow(size_t cycles, int window) {
  return static_cast<int>(std::max<size_t>(1, std::min<size_t>(std::max(window, 1), cycles)));
}

Solution SolutionOverWindow(const std::vector<CycleRecord>& cycles, int robots, size_t end,
                            int window, double min_share) {
  end = std::min(end, cycles.size());
  if (window < 1 || end == 0) return Solution(static_cast<size_t>(std::max(robots, 0)));
  const size_t begin = end > static_cast<size_t>(window) ? end - static_cast<size_t>(window) : 0;
  return SolutionOfCycles(cycles.begin() + static_cast<std::ptrdiff_t>(begin),
                          cycles.begin() + static_cast<std::ptrdiff_t>(end), robots, min_share);
}

std::string SolutionString(const Solution& solution, const std::vector<int>& sequence) {
  // Each robot with colours, as the sorted ranks of its colours; robots are ordered by their
  // rank lists (the earliest colour first, ties broken by the next colour, then by robot id).
  std::vector<std::pair<std::vector<int>, size_t>> robots;
  for (size_t r = 0; r < solution.size(); ++r) {
    if (solution[r].empty()) continue;
    std::vector<int> ranks;
    for (int c : solution[r]) ranks.push_back(SequenceRank(c, sequence));
    std::sort(ranks.begin(), ranks.end());
    robots.emplace_back(std::move(ranks), r);
  }
  std::sort(robots.begin(), robots.end());
  std::string out;
  for (const auto& [ranks, r] : robots) {
    std::vector<int> colours(solution[r].begin(), solution[r].end());
    std::sort(colours.begin(), colours.end(),
              [&](int a, int b) { return SequenceRank(a, sequence) < SequenceRank(b, sequence); });
    if (!out.empty()) out += " - ";
    out += "R_";
    if (colours.size() == 1) {
      out += ColourLetter(colours[0]);
    } else {
      out += "{";
      for (size_t i = 0; i < colours.size(); ++i) {
        if (i > 0) out += ",";
        out += ColourLetter(colours[i]);
      }
      out += "}";
    }
  }
  return out;
}

Solution SolutionAt(const std::vector<CycleRecord>& cycles, int robots, size_t end, int window) {
  return SolutionOverWindow(cycles, robots, end, SolutionWindow(end, window));
}

void CycleWindow::Add(const CycleRecord& cycle) {
  cycles_.push_back(cycle);
  while (cycles_.size() > static_cast<size_t>(window_)) cycles_.pop_front();
  ++added_;
}

Solution CycleWindow::solution() const {
  return SolutionOfCycles(cycles_.begin(), cycles_.end(), robots_, kSolutionShare);
}

std::optional<double> CycleWindow::Specialisation(const Solution& solution,
                                                  SpecialisationCount count) const {
  if (cycles_.empty()) return std::nullopt;
  RetrievalCount sum;
  for (const CycleRecord& c : cycles_) sum = sum + Counted(c, solution, count);
  return Share(sum);
}

void StableSolution::Add(const CycleRecord& cycle) {
  cycles_.Add(cycle);
  Solution now = cycles_.solution();
  if (since_ == 0 || now != solution_) since_ = added();
  solution_ = std::move(now);
}

bool CycleMatches(const CycleRecord& cycle, const Solution& solution) {
  const size_t positions = std::min(cycle.colours.size(), cycle.retrievers.size());
  for (size_t p = 0; p < positions; ++p) {
    const int robot = cycle.retrievers[p];
    if (robot < 0 || robot >= static_cast<int>(solution.size())) return false;
    if (!solution[static_cast<size_t>(robot)].count(cycle.colours[p])) return false;
  }
  return true;
}

RetrievalCount RetrievalMatches(const CycleRecord& cycle, const Solution& solution) {
  RetrievalCount n;
  const size_t positions = std::min(cycle.colours.size(), cycle.retrievers.size());
  for (size_t p = 0; p < positions; ++p) {
    const int robot = cycle.retrievers[p];
    ++n.total;
    if (robot >= 0 && robot < static_cast<int>(solution.size()) &&
        solution[static_cast<size_t>(robot)].count(cycle.colours[p])) {
      ++n.fitting;
    }
  }
  return n;
}

std::vector<double> SpecialisationIndex(const std::vector<CycleRecord>& cycles,
                                        const Solution& solution, int window,
                                        SpecialisationCount count) {
  std::vector<double> values;
  if (window < 1 || cycles.size() < static_cast<size_t>(window)) return values;
  std::vector<RetrievalCount> per_cycle(cycles.size());
  for (size_t k = 0; k < cycles.size(); ++k) per_cycle[k] = Counted(cycles[k], solution, count);
  RetrievalCount in_window;
  const size_t w = static_cast<size_t>(window);
  for (size_t k = 0; k < cycles.size(); ++k) {
    in_window = in_window + per_cycle[k];
    if (k >= w) in_window = in_window - per_cycle[k - w];
    if (k + 1 >= w) values.push_back(Share(in_window));
  }
  return values;
}

int HeldOutWindow(size_t cycles, int window) {
  if (cycles < 2) return 0;
  return static_cast<int>(std::min<size_t>(static_cast<size_t>(std::max(window, 1)), cycles / 2));
}

RunSpecialisation SpecialisationOfRun(const std::vector<CycleRecord>& cycles, int robots,
                                      int window) {
  RunSpecialisation out;
  out.window = HeldOutWindow(cycles.size(), window);
  out.solution = Solution(static_cast<size_t>(std::max(robots, 0)));
  if (out.window == 0) return out;
  out.solution = SolutionOverWindow(cycles, robots, cycles.size(), out.window);
  // The measured cycles: all but the held-out last W.
  const std::vector<CycleRecord> measured(cycles.begin(),
                                          cycles.end() - static_cast<std::ptrdiff_t>(out.window));
  out.cycles = SpecialisationIndex(measured, out.solution, out.window);
  out.retrievals =
      SpecialisationIndex(measured, out.solution, out.window, SpecialisationCount::kRetrievals);
  return out;
}

double Diversity(const std::vector<std::vector<float>>& thresholds, double i_ina) {
  const double r = static_cast<double>(thresholds.size());
  if (thresholds.empty()) return 0.0;
  double sum = 0.0;
  for (const std::vector<float>& robot : thresholds) {
    if (robot.empty()) continue;  // no vision neuron: q_i = 0
    const double q =
        static_cast<double>(CountActive(robot, i_ina)) / static_cast<double>(robot.size());
    sum += (q / r) * (q / r);
  }
  return 1.0 - sum;
}

double CasteDiversity(const std::vector<std::vector<float>>& thresholds, double i_ina) {
  if (thresholds.empty()) return 0.0;
  std::map<std::vector<bool>, int> castes;
  for (const std::vector<float>& robot : thresholds) {
    std::vector<bool> active;
    for (float v : robot) active.push_back(Attracted(v, i_ina));
    ++castes[active];
  }
  const double r = static_cast<double>(thresholds.size());
  double sum = 0.0;
  for (const auto& [active, n] : castes) sum += (n / r) * (n / r);
  return 1.0 - sum;
}

Solution ActiveSets(const std::vector<std::vector<int>>& colours,
                    const std::vector<std::vector<float>>& thresholds, double i_ina) {
  Solution sets(thresholds.size());
  for (size_t r = 0; r < thresholds.size() && r < colours.size(); ++r) {
    for (size_t j = 0; j < thresholds[r].size() && j < colours[r].size(); ++j) {
      if (Attracted(thresholds[r][j], i_ina)) sets[r].insert(colours[r][j]);
    }
  }
  return sets;
}

std::vector<int> UnattractedColours(const std::vector<int>& colours, const Solution& active) {
  std::vector<int> out;
  for (int c : colours) {
    const bool held = std::any_of(active.begin(), active.end(),
                                  [c](const std::set<int>& s) { return s.count(c); });
    if (!held) out.push_back(c);
  }
  return out;
}

void RiseTracker::Add(double value) {
  if (n_ == 0) {
    lo_ = hi_ = value;
    maxima_.emplace_back(0, value);
  } else {
    lo_ = std::min(lo_, value);
    if (value > hi_) {
      hi_ = value;
      maxima_.emplace_back(n_, value);
    }
  }
  ++n_;
}

int RiseTracker::rise() const {
  if (n_ == 0 || !(hi_ > lo_)) return -1;
  const double level = lo_ + fraction_ * (hi_ - lo_);
  // A small tolerance so that a series reaching the level exactly (up to rounding) counts.
  const double reached = level - 1e-12 * std::max(1.0, std::abs(level));
  for (const auto& [k, v] : maxima_) {
    if (v >= reached) return static_cast<int>(k);
  }
  return -1;
}

int RiseTime(const std::vector<double>& series, double fraction) {
  RiseTracker tracker(fraction);
  for (double v : series) tracker.Add(v);
  return tracker.rise();
}

DiversityTracker::DiversityTracker(const std::vector<size_t>& neurons, double initial, double i_ina)
    : i_ina_(i_ina) {
  for (size_t n : neurons) current_.emplace_back(n, static_cast<float>(initial));
  Measure();
}

void DiversityTracker::Add(const Thresholds& received) {
  for (size_t r = 0; r < current_.size() && r < received.size(); ++r) {
    if (received[r].empty()) continue;
    current_[r] = received[r];
    has_telemetry_ = true;
  }
  ++k_;
  Measure();
}

void DiversityTracker::Measure() {
  diversity_ = Diversity(current_, i_ina_);
  caste_diversity_ = CasteDiversity(current_, i_ina_);
  rise_.Add(diversity_);
  caste_rise_.Add(caste_diversity_);
}

DiversitySeries DiversityOverCycles(const std::vector<Thresholds>& received,
                                    const std::vector<size_t>& neurons, double initial,
                                    double i_ina) {
  DiversitySeries out;
  DiversityTracker tracker(neurons, initial, i_ina);
  out.diversity.push_back(tracker.diversity());
  out.caste_diversity.push_back(tracker.caste_diversity());
  for (const Thresholds& cycle : received) {
    tracker.Add(cycle);
    out.diversity.push_back(tracker.diversity());
    out.caste_diversity.push_back(tracker.caste_diversity());
  }
  out.rise = tracker.rise();
  out.caste_rise = tracker.caste_rise();
  out.last = tracker.last();
  out.has_telemetry = tracker.has_telemetry();
  return out;
}

std::string RunStatusName(RunStatus status) { return NamesOf(status).name; }
std::string RunStatusReason(RunStatus status) { return NamesOf(status).reason; }

std::optional<RunStatus> ParseRunStatus(const std::string& text) {
  for (const StatusNames& n : kStatusNames) {
    if (text == n.name || text == n.reason) return n.status;
  }
  return std::nullopt;
}

bool IsSuccess(RunStatus status) {
  return status == RunStatus::kOk || status == RunStatus::kMaxSimTime ||
         status == RunStatus::kStable || status == RunStatus::kStalled;
}

double SocialEntropy(const Solution& solution) {
  if (solution.empty()) return 0.0;
  std::map<std::set<int>, int> castes;
  for (const std::set<int>& s : solution) ++castes[s];
  const double r = static_cast<double>(solution.size());
  double h = 0.0;
  for (const auto& [set, n] : castes) {
    const double p = n / r;
    h -= p * std::log2(p);
  }
  return h;
}

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

int EarlyLateWindow(size_t n, int window) {
  if (n == 0) return 0;
  const size_t w = static_cast<size_t>(std::max(window, 1));
  return static_cast<int>(std::max<size_t>(1, std::min(w, n / 2)));
}

void EarlyLateTracker::Add(double value) {
  ++added_;
  if (first_.size() < window_) first_.push_back(value);
  last_.push_back(value);
  if (last_.size() > window_) last_.pop_front();
}

EarlyLate EarlyLateTracker::Get() const {
  EarlyLate e;
  e.window = EarlyLateWindow(added_, static_cast<int>(window_));
  if (e.window == 0) return e;
  const size_t w = static_cast<size_t>(e.window);
  e.early = std::accumulate(first_.begin(), first_.begin() + w, 0.0) / static_cast<double>(w);
  e.late = std::accumulate(last_.end() - w, last_.end(), 0.0) / static_cast<double>(w);
  return e;
}

EarlyLate EarlyLateOf(const std::vector<double>& series, int window) {
  EarlyLateTracker tracker(window);
  for (double v : series) tracker.Add(v);
  return tracker.Get();
}

}  // namespace bioforage::metrics
