#include "supervisor/run_log.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "core/colours.h"
#include "core/config.h"
#include "core/controller_choice.h"
#include "core/util/atomic_file.h"

namespace bioforage::supervisor {
namespace {

using Json = nlohmann::ordered_json;

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

double WallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Letter1(int colour) { return std::string(1, Letter(colour)); }

std::FILE* OpenForWriting(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  return f;
}

std::FILE* OpenForAppending(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "a");
  if (f == nullptr) {
    throw std::runtime_error("cannot append to " + path + ": " + std::strerror(errno));
  }
  return f;
}

std::vector<int> SequenceColours(const config::Experiment& config) {
  std::vector<int> sequence;
  for (config::Colour c : ParseSequence(config.sequence())) sequence.push_back(c);
  return sequence;
}

metrics::CycleRecord ToCycleRecord(const RwEvent& e) {
  metrics::CycleRecord r;
  r.cycle = e.cycle;
  r.rw_time_s = e.rw_time_s;
  r.space = e.space;
  r.distance_m = e.distance_m;
  r.colours = e.colours;
  r.retrievers = e.retrievers;
  return r;
}

// Every robot has one vision neuron per target colour until its telemetry says otherwise.
metrics::DiversityTracker StartDiversity(const config::Experiment& config) {
  return metrics::DiversityTracker(std::vector<size_t>(static_cast<size_t>(config.robots()),
                                                       static_cast<size_t>(config.target_size())),
                                   config.brain().vth_initial(), config.brain().i_ina());
}

Json OrNull(const std::optional<double>& v) { return v ? Json(*v) : Json(); }
Json FiniteOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(); }

// A tick's poses into `poses` (cleared first; its robots' messages are reused).
void SetPoses(int64_t tick, double sim_time, int active_target, int cycle,
              const std::vector<RobotTick>& robots, record::Poses* poses) {
  poses->Clear();
  poses->set_tick(tick);
  poses->set_sim_time(sim_time);
  poses->set_active_target(active_target);
  poses->set_cycle(cycle);
  for (size_t r = 0; r < robots.size(); ++r) {
    record::RobotPose* p = poses->add_robot();
    p->set_robot_id(static_cast<int>(r));
    p->set_x(robots[r].pose.x);
    p->set_y(robots[r].pose.y);
    p->set_theta(robots[r].pose.theta);
    p->set_travelled_m(robots[r].travelled_m);
    p->set_alive(robots[r].alive);
  }
}

}  // namespace

RunLog::RunLog(const std::string& out_dir, const config::Experiment& config, int domain,
               RunLogOptions options, Open open)
    : out_dir_(out_dir),
      config_(config),
      domain_(domain),
      options_(options),
      sequence_(SequenceColours(config)),
      trail_(config.robots(), config.physics().control_period_s()),
      window_(config.robots(), metrics::kSolutionWindow),
      stability_(config.robots(), config.until_stable_cycles() > 0 ? config.until_stable_cycles()
                                                                   : metrics::kSolutionWindow),
      diversity_(StartDiversity(config)),
      retrieved_(static_cast<size_t>(config.robots())),
      latest_(static_cast<size_t>(config.robots())),
      last_robots_(static_cast<size_t>(config.robots())) {
  diversity_start_ = diversity_.diversity();
  caste_diversity_start_ = diversity_.caste_diversity();
  std::filesystem::create_directories(out_dir);
  start_wall_ = WallNow();
  if (open == Open::kResume) {
    LoadRecord(out_dir + "/run.pb");
    events_ = OpenForAppending(out_dir + "/events.csv");
    cycles_ = OpenForAppending(out_dir + "/" + kCyclesFile);
    record_ = std::make_unique<RecordWriter>(out_dir + "/run.pb", RecordWriter::Mode::kAppend);
    return;
  }
  events_ = OpenForWriting(out_dir + "/events.csv");
  std::fputs("kind,cycle,tick,sim_time_s,robot,target,colour,sequence_pos,rw_time_s\n", events_);
  // Appended to from here (O_APPEND): the launcher appends its fault rows to the same file.
  events_ = std::freopen((out_dir + "/events.csv").c_str(), "a", events_);
  if (events_ == nullptr) throw std::runtime_error("cannot append to " + out_dir + "/events.csv");
  cycles_ = OpenForWriting(out_dir + "/" + kCyclesFile);
  record_ = std::make_unique<RecordWriter>(out_dir + "/run.pb");
  record::RecordEntry entry;
  record::Header* header = entry.mutable_header();
  header->set_format("bioforage-record/1");
  *header->mutable_config() = WithDefaultsWritten(config);
  header->set_domain(domain);
  header->set_started_utc(UtcNow());
  record_->Write(entry);
  WriteSummary(false, metrics::RunStatusReason(metrics::RunStatus::kRunning), 0, 0.0, 0.0);
}

void RunLog::OnFault(const std::string& action, const std::string& process, int cycle, int64_t tick,
                     const std::string& detail) {
  std::fprintf(
      events_, "%s:%s,%d,%lld,%.3f,,,,,\n", action.c_str(), process.c_str(), cycle,
      static_cast<long long>(tick),
      static_cast<double>(std::max<int64_t>(0, tick)) * config_.physics().control_period_s());
  Flush(events_, out_dir_ + "/events.csv");
  record::RecordEntry entry;
  record::Fault* f = entry.mutable_fault();
  f->set_action(action);
  f->set_process(process);
  f->set_robot_id(-1);
  f->set_cycle(cycle);
  f->set_tick(tick);
  f->set_detail(detail);
  record_->Write(entry);
}

RunLog::~RunLog() {
  if (events_ != nullptr) std::fclose(events_);
  if (cycles_ != nullptr) std::fclose(cycles_);
}

void RunLog::OnTick(int64_t tick, double sim_time, int active_target, int cycle,
                    const std::vector<RobotTick>& robots, bool force_pose) {
  last_robots_ = robots;
  if (replaying_) return;
  trail_.Add(TickRecord{tick, sim_time, active_target, cycle, &robots, force_pose});
  if (!force_pose && tick % config_.timing().record_pose_every() != 0) return;
  // The kept entry: Clear() keeps the robots' messages for the next tick's add_robot().
  SetPoses(tick, sim_time, active_target, cycle, robots, pose_entry_.mutable_poses());
  record_->Write(pose_entry_);
}

void RunLog::WriteStallPoses() {
  record::RecordEntry entry;
  trail_.ForEach([&](const PoseTrail::Sample& s) {
    SetPoses(s.tick, s.sim_time, s.active_target, s.cycle, s.robots, entry.mutable_stall_poses());
    record_->Write(entry);
  });
}

void RunLog::OnRetrieval(const RetrievalEvent& e) {
  open_retrievals_.push_back(e);
  if (e.robot >= 0 && e.robot < static_cast<int>(retrieved_.size()))
    ++retrieved_[e.robot][e.colour];
  if (replaying_) return;
  std::fprintf(events_, "retrieval,%d,%lld,%.3f,%d,%d,%c,%d,\n", e.cycle,
               static_cast<long long>(e.tick), e.sim_time, e.robot, e.target, Letter(e.colour),
               e.sequence_pos);
  Flush(events_, out_dir_ + "/events.csv");
  record::RecordEntry entry;
  record::Retrieval* r = entry.mutable_retrieval();
  r->set_tick(e.tick);
  r->set_sim_time(e.sim_time);
  r->set_cycle(e.cycle - 1);
  r->set_robot_id(e.robot);
  r->set_target(e.target);
  r->set_colour(static_cast<config::Colour>(e.colour));
  r->set_sequence_pos(e.sequence_pos);
  record_->Write(entry);
}

void RunLog::OnRw(const RwEvent& e) {
  cycles_completed_ = std::max(cycles_completed_, e.cycle);
  // Resuming, an Rw whose row the supervisor before wrote (killed before its record entry) is
  // not written twice.
  if (!replaying_ && e.cycle > last_rw_row_) {
    std::fprintf(events_, "rw,%d,%lld,%.3f,,,,,%.3f\n", e.cycle, static_cast<long long>(e.tick),
                 e.sim_time, e.rw_time_s);
    Flush(events_, out_dir_ + "/events.csv");
  }
  if (!replaying_) {
    record::RecordEntry entry;
    record::Cycle* c = entry.mutable_cycle();
    c->set_cycle(e.cycle);
    c->set_tick(e.tick);
    c->set_sim_time(e.sim_time);
    c->set_rw_time_s(e.rw_time_s);
    for (double d : e.distance_m) c->add_distance_m(d);
    c->set_space(e.space);
    for (int r : e.retrievers) c->add_retriever(r);
    record_->Write(entry);
  }

  const metrics::CycleRecord record = ToCycleRecord(e);
  window_.Add(record);
  stability_.Add(record);
  rw_times_.Add(e.rw_time_s);
  const metrics::Solution solution = window_.solution();
  PendingCycle p;
  p.cycle = e.cycle;
  p.received.assign(static_cast<size_t>(config_.robots()), {});
  Json& row = p.row;
  row["cycle"] = e.cycle;
  row["tick"] = e.tick;
  row["sim_time_s"] = e.sim_time;
  row["rw_time_s"] = e.rw_time_s;
  row["distance_m"] = e.distance_m;
  row["space"] = e.space;
  row["wall_time_s"] = WallNow() - start_wall_;  // not deterministic: for timing only
  Json rs = Json::array();
  for (const RetrievalEvent& r : open_retrievals_) {
    if (r.cycle != e.cycle) continue;
    rs.push_back({{"colour", Letter1(r.colour)}, {"robot", r.robot}, {"tick", r.tick}});
  }
  open_retrievals_.clear();
  row["retrievals"] = std::move(rs);
  row["solution"] = metrics::SolutionString(solution, sequence_);
  row["specialisation"] = OrNull(window_.Specialisation(solution));
  row["social_entropy_bits"] = metrics::SocialEntropy(solution);
  row["stable_since_cycle"] = stability_.since();
  pending_.push_back(std::move(p));
  WriteReadyCycles(false);
  if (!replaying_ && WallNow() - last_summary_wall_ >= options_.summary_every_s) {
    WriteSummary(false, metrics::RunStatusReason(metrics::RunStatus::kRunning), e.tick, e.sim_time,
                 0.0);
  }
}

void RunLog::WriteReadyCycles(bool all) {
  while (!pending_.empty()) {
    PendingCycle& p = pending_.front();
    bool complete = true;
    for (const std::vector<float>& t : p.received) complete = complete && !t.empty();
    if (!all && !complete && cycles_completed_ - p.cycle < options_.telemetry_wait_cycles) return;
    diversity_.Add(p.received);
    p.row["diversity"] = diversity_.diversity();
    p.row["caste_diversity"] = diversity_.caste_diversity();
    // Resuming: the lines the supervisor before wrote are there already.
    if (!replaying_ && p.cycle > last_line_cycle_) {
      const std::string line = p.row.dump() + "\n";
      std::fwrite(line.data(), 1, line.size(), cycles_);
      Flush(cycles_, out_dir_ + "/" + kCyclesFile);
    }
    pending_.pop_front();
  }
}

void RunLog::OnTelemetry(const TelemetryEntry& t) {
  if (t.robot >= 0 && t.robot < config_.robots()) {
    std::optional<TelemetryEntry>& latest = latest_[static_cast<size_t>(t.robot)];
    // A restarted supervisor is sent the telemetry it recorded before again (transient-local).
    if (resumed_ && !replaying_ && latest && t.cycle <= latest->cycle) return;
    if (!latest || t.cycle >= latest->cycle) latest = t;
    bool used = false;
    for (PendingCycle& p : pending_) {
      if (p.cycle != t.cycle) continue;
      p.received[static_cast<size_t>(t.robot)] = t.thresholds;
      used = true;
    }
    if (!used) ++late_telemetry_;
    WriteReadyCycles(false);
  }
  if (replaying_) return;
  record::RecordEntry entry;
  record::Telemetry* out = entry.mutable_telemetry();
  out->set_robot_id(t.robot);
  out->set_cycle(t.cycle);
  for (int c : t.colours) out->add_colour(static_cast<config::Colour>(c));
  for (float v : t.thresholds) out->add_threshold(v);
  for (uint32_t s : t.spikes) out->add_spikes(s);
  for (int c : t.retrieved) out->add_retrieved(static_cast<config::Colour>(c));
  record_->Write(entry);
}

void RunLog::OnLiveness(int64_t tick, int robot, bool alive) {
  if (replaying_) return;
  record::RecordEntry entry;
  record::Liveness* l = entry.mutable_liveness();
  l->set_tick(tick);
  l->set_robot_id(robot);
  l->set_alive(alive);
  record_->Write(entry);
}

int RunLog::telemetry_cycle(int robot) const {
  if (robot < 0 || robot >= static_cast<int>(latest_.size())) return -1;
  const std::optional<TelemetryEntry>& t = latest_[static_cast<size_t>(robot)];
  return t ? t->cycle : -1;
}

void RunLog::Finish(const std::string& reason, int64_t ticks, double sim_time, double wall_time_s) {
  const std::optional<metrics::RunStatus> status = metrics::ParseRunStatus(reason);
  if (!status) throw std::invalid_argument("RunLog::Finish: unknown end reason \"" + reason + "\"");
  Finish(*status, ticks, sim_time, wall_time_s);
}

void RunLog::Finish(metrics::RunStatus status, int64_t ticks, double sim_time, double wall_time_s) {
  const std::string reason = metrics::RunStatusReason(status);
  WriteReadyCycles(true);
  if (status == metrics::RunStatus::kStalled) WriteStallPoses();
  record::RecordEntry entry;
  record::End* end = entry.mutable_end();
  end->set_cycles_completed(cycles_completed());
  end->set_ticks(ticks);
  end->set_sim_time(sim_time);
  end->set_wall_time_s(wall_time_s);
  end->set_reason(reason);
  end->set_stable_window(stability_.window());
  end->set_stable_since_cycle(stability_.since());
  record_->Write(entry);
  WriteSummary(true, reason, ticks, sim_time, wall_time_s);
}

bool RunLog::FinishWriteFailed(const WriteError& error, int64_t ticks, double sim_time,
                               double wall_time_s) {
  write_error_ = error;
  try {
    WriteSummary(true, metrics::RunStatusReason(metrics::RunStatus::kWriteFailed), ticks, sim_time,
                 wall_time_s);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void RunLog::Flush(std::FILE* f, const std::string& path) {
  if (std::fflush(f) == 0 && std::ferror(f) == 0) return;
  const int err = errno;
  std::clearerr(f);
  throw WriteError(path, err);
}

void RunLog::WriteSummary(bool finished, const std::string& reason, int64_t ticks, double sim_time,
                          double wall_time_s) {
  WriteFileAtomically(out_dir_ + "/summary.json",
                      SummaryJson(finished, reason, ticks, sim_time, wall_time_s) + "\n");
  last_summary_wall_ = WallNow();
}

Json RunLog::RobotJson(int r, const metrics::Solution& solution,
                       const std::vector<int>& sequence) const {
  const size_t ri = static_cast<size_t>(r);
  Json j;
  j["id"] = r;
  j["controller"] = ControllerName(ControllerOf(config_, r));  // docs/controllers.md
  j["alive"] = ri < last_robots_.size() && last_robots_[ri].alive;
  j["distance_m"] = ri < last_robots_.size() ? last_robots_[ri].travelled_m : 0.0;
  Json retrieved = Json::object();
  for (const config::Target& t : config_.target()) {
    const auto it = retrieved_[ri].find(t.colour());
    retrieved[Letter1(t.colour())] = it == retrieved_[ri].end() ? 0 : it->second;
  }
  j["retrieved"] = retrieved;
  Json thresholds = Json::object();
  const std::optional<TelemetryEntry>& t = latest_[ri];
  if (t) {
    for (size_t i = 0; i < t->colours.size() && i < t->thresholds.size(); ++i) {
      thresholds[Letter1(t->colours[i])] = static_cast<double>(t->thresholds[i]);
    }
  }
  j["thresholds"] = thresholds;
  j["telemetry_cycle"] = telemetry_cycle(r);
  std::string colours;
  if (ri < solution.size()) {
    for (int c : sequence) {
      if (solution[ri].count(c)) colours += Letter(c);
    }
  }
  j["solution_colours"] = colours;
  return j;
}

std::string RunLog::SummaryJson(bool finished, const std::string& reason, int64_t ticks,
                                double sim_time, double wall_time_s) const {
  const int robots = config_.robots();
  const metrics::Solution solution = window_.solution();
  Json j;
  j["format"] = "bioforage-summary/3";
  j["seed"] = static_cast<uint64_t>(config_.seed());
  j["robot_count"] = robots;  // "robots" is the per-robot array below
  j["cycles_requested"] = config_.cycles();
  j["cycles_completed"] = cycles_completed();
  j["finished"] = finished;
  j["end_reason"] = reason;
  j["arena"] = config_.arena().name();
  j["arena_class"] = config_.arena().arena_class();
  j["sequence"] = config_.sequence();
  j["alpha"] = config_.brain().alpha();
  j["ticks"] = ticks;
  j["sim_time_s"] = sim_time;
  j["wall_time_s"] = wall_time_s;
  j["ticks_per_second"] = wall_time_s > 0 ? static_cast<double>(ticks) / wall_time_s : 0.0;
  j["domain"] = domain_;
  j["config"] = ExperimentToText(config_);
  // The per-cycle files (in this folder): a line per Rw in cycles.jsonl, once its D(k) is known.
  j["files"] = {{"events", "events.csv"},
                {"record", "run.pb"},
                {"cycles", kCyclesFile},
                {"cycles_written", cycles_written()}};
  j["team"] = TeamDescription(config_);  // the robots' controllers, e.g. "spiking"
  j["robots"] = Json::array();
  for (int r = 0; r < robots; ++r) j["robots"].push_back(RobotJson(r, solution, sequence_));
  j["solution"] = metrics::SolutionString(solution, sequence_);
  j["solution_window"] = metrics::SolutionWindow(static_cast<size_t>(cycles_completed()));
  // The --until-stable rule (docs/model.md): the solution of the last Rw, the first Rw of the
  // stretch over which it has held (the emergence cycle) and whether that stretch reached W.
  j["until_stable_cycles"] = config_.until_stable_cycles();
  j["stable"] = {{"window", stability_.window()},
                 {"stable", stability_.stable()},
                 {"since_cycle", stability_.since()},
                 {"length_cycles", stability_.length()},
                 {"solution", metrics::SolutionString(stability_.solution(), sequence_)}};
  // Only once the solution was stable: what the run report states as the emergence.
  if (stability_.stable()) {
    j["emergence"] = {{"cycle", stability_.since()},
                      {"solution", j["stable"]["solution"]},
                      {"stable_window", stability_.window()}};
  }
  // The Rw time at the start and at the end: the means of the first and of the last W =
  // min(10, n / 2) Rw times, the report's early and late (metrics::EarlyLate; null before the
  // first Rw).
  const metrics::EarlyLate rw = rw_times_.Get();
  j["rw_time"] = {{"window_cycles", rw.window},
                  {"early_mean_s", FiniteOrNull(rw.early)},
                  {"late_mean_s", FiniteOrNull(rw.late)}};
  j["i_ina"] = config_.brain().i_ina();
  // S(w) of the last window against the solution: the last value of the report's series.
  j["specialisation"] = {{"window", metrics::SolutionWindow(window_.cycles().size())},
                         {"latest", OrNull(window_.Specialisation(solution))}};
  // D(k) at k = 0 and at the last line of cycles.jsonl (which has every D(k)); the rise times are
  // over D(0..k) (metrics::DiversityTracker, as the report's metrics::DiversityOverCycles).
  j["diversity"] = {{"start", diversity_start_},
                    {"caste_start", caste_diversity_start_},
                    {"cycle", diversity_.k()},
                    {"latest", diversity_.diversity()},
                    {"caste_latest", diversity_.caste_diversity()},
                    {"rise_time_cycles", diversity_.rise()},
                    {"caste_rise_time_cycles", diversity_.caste_rise()},
                    {"late_telemetry", late_telemetry_}};
  // Balch's simple social entropy of the robots' target sets (robots with the same set are one
  // caste), over the solution of the last window.
  j["social_entropy_bits"] = metrics::SocialEntropy(solution);
  if (write_error_) {
    j["write_error"] = {{"file", write_error_->file()},
                        {"errno", write_error_->error_number()},
                        {"error", std::strerror(write_error_->error_number())},
                        {"message", write_error_->what()}};
  }
  return j.dump(2);
}

}  // namespace bioforage::supervisor
