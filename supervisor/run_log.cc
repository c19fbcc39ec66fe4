#include "supervisor/run_log.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "core/colours.h"
#include "core/config.h"
#include "core/metrics.h"
#include "core/util/atomic_file.h"

namespace bioforage::supervisor {
namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string Letter1(int colour) { return std::string(1, Letter(colour)); }

}  // namespace

RunLog::RunLog(const std::string& out_dir, const config::Experiment& config, int domain, Open open)
    : out_dir_(out_dir), config_(config), domain_(domain) {
  std::filesystem::create_directories(out_dir);
  last_robots_.resize(config.robots());
  const std::string events = out_dir + "/events.csv";
  const std::string record = out_dir + "/run.pb";
  if (open == Open::kResume) LoadRecord(record);
  // Appended to (O_APPEND): the launcher appends its fault rows to the same file.
  events_ = std::fopen(events.c_str(), open == Open::kCreate ? "w" : "a");
  if (events_ != nullptr && open == Open::kCreate) {
    std::fputs("kind,cycle,tick,sim_time_s,robot,target,colour,sequence_pos,rw_time_s\n", events_);
    events_ = std::freopen(events.c_str(), "a", events_);
  }
  if (events_ == nullptr) {
    throw std::runtime_error("cannot create " + events + ": " + std::strerror(errno));
  }
  start_wall_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (open == Open::kResume) {
    record_ = std::make_unique<RecordWriter>(record, RecordWriter::Mode::kAppend);
    return;
  }
  record_ = std::make_unique<RecordWriter>(record);
  record::RecordEntry entry;
  record::Header* header = entry.mutable_header();
  header->set_format("bioforage-record/1");
  *header->mutable_config() = config;
  header->set_domain(domain);
  header->set_started_utc(UtcNow());
  record_->Write(entry);
  WriteSummary(false, metrics::RunStatusReason(metrics::RunStatus::kRunning), 0, 0.0, 0.0);
}

void RunLog::OnResumed(int cycle, int64_t tick, const std::string& detail) {
  std::fprintf(events_, "resumed:supervisor,%d,%lld,%.3f,,,,,\n", cycle,
               static_cast<long long>(tick),
               static_cast<double>(tick) * config_.physics().control_period_s());
  std::fflush(events_);
  record::RecordEntry entry;
  record::Fault* f = entry.mutable_fault();
  f->set_action("resumed");
  f->set_process("supervisor");
  f->set_robot_id(-1);
  f->set_cycle(cycle);
  f->set_tick(tick);
  f->set_detail(detail);
  record_->Write(entry);
}

RunLog::~RunLog() {
  if (events_ != nullptr) std::fclose(events_);
}

void RunLog::OnTick(int64_t tick, double sim_time, int active_target, int cycle,
                    const std::vector<RobotTick>& robots, bool force_pose) {
  last_tick_ = tick;
  last_sim_time_ = sim_time;
  last_robots_ = robots;
  if (!force_pose && tick % config_.timing().record_pose_every() != 0) return;
  record::RecordEntry entry;
  record::Poses* poses = entry.mutable_poses();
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
  record_->Write(entry);
}

void RunLog::OnRetrieval(const RetrievalEvent& e) {
  retrievals_.push_back(e);
  std::fprintf(events_, "retrieval,%d,%lld,%.3f,%d,%d,%c,%d,\n", e.cycle,
               static_cast<long long>(e.tick), e.sim_time, e.robot, e.target, Letter(e.colour),
               e.sequence_pos);
  std::fflush(events_);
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
  cycles_.push_back(e);
  std::fprintf(events_, "rw,%d,%lld,%.3f,,,,,%.3f\n", e.cycle, static_cast<long long>(e.tick),
               e.sim_time, e.rw_time_s);
  std::fflush(events_);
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
  WriteSummary(false, metrics::RunStatusReason(metrics::RunStatus::kRunning), e.tick, e.sim_time,
               0.0);
}

void RunLog::OnTelemetry(const TelemetryEntry& t) {
  // A restarted supervisor is sent the telemetry it recorded before again (transient-local).
  if (telemetry_.count({t.robot, t.cycle}) > 0) return;
  telemetry_[{t.robot, t.cycle}] = t;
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
  record::RecordEntry entry;
  record::Liveness* l = entry.mutable_liveness();
  l->set_tick(tick);
  l->set_robot_id(robot);
  l->set_alive(alive);
  record_->Write(entry);
}

int RunLog::telemetry_cycle(int robot) const {
  int best = -1;
  for (const auto& [key, t] : telemetry_) {
    if (key.first == robot) best = std::max(best, key.second);
  }
  return best;
}

void RunLog::Finish(const std::string& reason, int64_t ticks, double sim_time, double wall_time_s) {
  const std::optional<metrics::RunStatus> status = metrics::ParseRunStatus(reason);
  if (!status) throw std::invalid_argument("RunLog::Finish: unknown end reason \"" + reason + "\"");
  Finish(*status, ticks, sim_time, wall_time_s);
}

void RunLog::Finish(metrics::RunStatus status, int64_t ticks, double sim_time, double wall_time_s) {
  const std::string reason = metrics::RunStatusReason(status);
  record::RecordEntry entry;
  record::End* end = entry.mutable_end();
  end->set_cycles_completed(cycles_completed());
  end->set_ticks(ticks);
  end->set_sim_time(sim_time);
  end->set_wall_time_s(wall_time_s);
  end->set_reason(reason);
  const metrics::StableSolution stability = Stability();
  end->set_stable_window(stability.window());
  end->set_stable_since_cycle(stability.since());
  record_->Write(entry);
  WriteSummary(true, reason, ticks, sim_time, wall_time_s);
}

void RunLog::WriteSummary(bool finished, const std::string& reason, int64_t ticks, double sim_time,
                          double wall_time_s) const {
  WriteFileAtomically(out_dir_ + "/summary.json",
                      SummaryJson(finished, reason, ticks, sim_time, wall_time_s) + "\n");
}

namespace {

using Json = nlohmann::ordered_json;

// The cycles and their retrievals, as summary.json lists them.
Json CyclesJson(const std::vector<RwEvent>& cycles, const std::vector<RetrievalEvent>& retrievals) {
  Json out = Json::array();
  size_t next_retrieval = 0;
  for (const RwEvent& e : cycles) {
    Json c;
    c["cycle"] = e.cycle;
    c["tick"] = e.tick;
    c["sim_time_s"] = e.sim_time;
    c["rw_time_s"] = e.rw_time_s;
    c["distance_m"] = e.distance_m;
    c["space"] = e.space;
    Json rs = Json::array();
    while (next_retrieval < retrievals.size() && retrievals[next_retrieval].cycle <= e.cycle) {
      const RetrievalEvent& r = retrievals[next_retrieval++];
      if (r.cycle != e.cycle) continue;
      rs.push_back({{"colour", Letter1(r.colour)}, {"robot", r.robot}, {"tick", r.tick}});
    }
    c["retrievals"] = rs;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

std::vector<metrics::CycleRecord> RunLog::CycleRecords() const {
  std::vector<metrics::CycleRecord> records;
  for (const RwEvent& e : cycles_) {
    metrics::CycleRecord r;
    r.cycle = e.cycle;
    r.rw_time_s = e.rw_time_s;
    r.space = e.space;
    r.distance_m = e.distance_m;
    r.colours = e.colours;
    r.retrievers = e.retrievers;
    records.push_back(r);
  }
  return records;
}

metrics::StableSolution RunLog::Stability() const {
  const int w = config_.until_stable_cycles();
  metrics::StableSolution stability(config_.robots(), w > 0 ? w : metrics::kSolutionWindow);
  for (const metrics::CycleRecord& r : CycleRecords()) stability.Add(r);
  return stability;
}

metrics::DiversitySeries RunLog::Diversity() const {
  const int robots = config_.robots();
  std::vector<metrics::Thresholds> received(cycles_.size(), metrics::Thresholds(robots));
  for (size_t k = 0; k < cycles_.size(); ++k) {
    for (int r = 0; r < robots; ++r) {
      const auto it = telemetry_.find({r, cycles_[k].cycle});
      if (it != telemetry_.end()) received[k][r] = it->second.thresholds;
    }
  }
  // Every robot has one vision neuron per target colour (the colours its telemetry names).
  std::vector<size_t> neurons(robots, static_cast<size_t>(config_.target_size()));
  for (const auto& [key, t] : telemetry_) {
    if (key.first >= 0 && key.first < robots) neurons[key.first] = t.thresholds.size();
  }
  return metrics::DiversityOverCycles(received, neurons, config_.brain().vth_initial(),
                                      config_.brain().i_ina());
}

Json RunLog::RobotJson(int r, const metrics::Solution& solution,
                       const std::vector<int>& sequence) const {
  Json j;
  j["id"] = r;
  j["alive"] = r < static_cast<int>(last_robots_.size()) && last_robots_[r].alive;
  j["distance_m"] = r < static_cast<int>(last_robots_.size()) ? last_robots_[r].travelled_m : 0.0;
  Json retrieved = Json::object();
  for (const config::Target& t : config_.target()) {
    int n = 0;
    for (const RetrievalEvent& e : retrievals_) n += (e.robot == r && e.colour == t.colour());
    retrieved[Letter1(t.colour())] = n;
  }
  j["retrieved"] = retrieved;
  const int tc = telemetry_cycle(r);
  Json thresholds = Json::object();
  if (tc >= 0) {
    const TelemetryEntry& t = telemetry_.at({r, tc});
    for (size_t i = 0; i < t.colours.size() && i < t.thresholds.size(); ++i) {
      thresholds[Letter1(t.colours[i])] = static_cast<double>(t.thresholds[i]);
    }
  }
  j["thresholds"] = thresholds;
  j["telemetry_cycle"] = tc;
  std::string colours;
  if (r < static_cast<int>(solution.size())) {
    for (int c : sequence) {
      if (solution[r].count(c)) colours += Letter(c);
    }
  }
  j["solution_colours"] = colours;
  return j;
}

std::string RunLog::SummaryJson(bool finished, const std::string& reason, int64_t ticks,
                                double sim_time, double wall_time_s) const {
  const int robots = config_.robots();
  std::vector<int> sequence;
  for (config::Colour c : ParseSequence(config_.sequence())) sequence.push_back(c);
  const std::vector<metrics::CycleRecord> records = CycleRecords();
  const int window = metrics::SolutionWindow(records.size());
  const metrics::Solution solution =
      metrics::SolutionOverWindow(records, robots, records.size(), window);

  Json j;
  j["format"] = "bioforage-summary/1";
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
  j["cycles"] = CyclesJson(cycles_, retrievals_);
  j["robots"] = Json::array();
  for (int r = 0; r < robots; ++r) j["robots"].push_back(RobotJson(r, solution, sequence));
  j["solution"] = metrics::SolutionString(solution, sequence);
  j["solution_window"] = window;
  // The --until-stable rule (docs/model.md): the solution of the last Rw, the first Rw of the
  // stretch over which it has held (the emergence cycle) and whether that stretch reached W.
  const metrics::StableSolution stability = Stability();
  j["until_stable_cycles"] = config_.until_stable_cycles();
  j["stable"] = {{"window", stability.window()},
                 {"stable", stability.stable()},
                 {"since_cycle", stability.since()},
                 {"length_cycles", stability.length()},
                 {"solution", metrics::SolutionString(stability.solution(), sequence)}};
  // Only once the solution was stable: what the run report states as the emergence.
  if (stability.stable()) {
    j["emergence"] = {{"cycle", stability.since()},
                      {"solution", j["stable"]["solution"]},
                      {"stable_window", stability.window()}};
  }
  j["i_ina"] = config_.brain().i_ina();
  j["specialisation"] = {{"window", window},
                         {"values", metrics::SpecialisationIndex(records, solution, window)}};
  // D(k), k = 0 (the start) .. cycles_completed: metrics::DiversityOverCycles, as the report.
  const metrics::DiversitySeries d = Diversity();
  j["diversity"] = {{"values", d.diversity},
                    {"rise_time_cycles", d.rise},
                    {"caste_values", d.caste_diversity},
                    {"caste_rise_time_cycles", d.caste_rise}};
  // Balch's simple social entropy of the robots' target sets (robots with the same set are one
  // caste), over the solution of the last window.
  j["social_entropy_bits"] = metrics::SocialEntropy(solution);
  return j.dump(2);
}

}  // namespace bioforage::supervisor
