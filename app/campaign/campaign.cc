#include "app/campaign/campaign.h"

#include <fcntl.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/colours.h"
#include "core/config.h"
#include "core/record_io.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using google::protobuf::FieldDescriptor;
using google::protobuf::TextFormat;

constexpr int kMaxDomain = 232;  // the largest DDS domain id with the default RTPS port mapping

// ----- Small helpers --------------------------------------------------------------------------

std::string Num(double v, int precision) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

std::string Trim(const std::string& s) {
  size_t b = 0;
  size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

double NowUnix() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[64];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", s);
  }
  return buf;
}

// ----- Spec parsing ---------------------------------------------------------------------------

// Collects the first parse error with its line (the parser reports 0-based lines).
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber, const std::string& message) override {
    if (!has_error_) {
      has_error_ = true;
      line_ = line + 1;
      message_ = message;
    }
  }
  void AddWarning(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  bool has_error() const { return has_error_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  bool has_error_ = false;
  int line_ = 0;
  std::string message_;
};

// Lines of the spec's fields, for errors.
class SpecLocator {
 public:
  SpecLocator(const TextFormat::ParseInfoTree* tree, std::string file, const std::string& text)
      : tree_(tree), file_(std::move(file)) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) lines_.push_back(line);
  }

  // The 1-based line of element `index` of a field (a list written as [a, b] has one location
  // for all its elements); for a field not written, the line that names it (an empty list) or
  // else the last line of the file.
  int Line(const char* field_name, int index = 0) const {
    const FieldDescriptor* field = Spec::descriptor()->FindFieldByName(field_name);
    if (field != nullptr && tree_ != nullptr) {
      const int first = field->is_repeated() ? index : -1;
      for (int i = first; i >= (field->is_repeated() ? 0 : -1); --i) {
        const auto loc = tree_->GetLocation(field, i);
        if (loc.line >= 0) return loc.line + 1;
        if (!field->is_repeated()) break;
      }
    }
    const std::string name(field_name);
    for (size_t i = 0; i < lines_.size(); ++i) {
      std::string l = lines_[i];
      const size_t hash = l.find('#');
      if (hash != std::string::npos) l.resize(hash);
      l = Trim(l);
      if (l.rfind(name, 0) == 0) {
        const std::string rest = Trim(l.substr(name.size()));
        if (!rest.empty() && (rest[0] == ':' || rest[0] == '[')) return static_cast<int>(i) + 1;
      }
    }
    return std::max<int>(1, static_cast<int>(lines_.size()));
  }

  [[noreturn]] void Fail(const char* field, int index, const std::string& message) const {
    throw ConfigError(file_, Line(field, index), message);
  }

 private:
  const TextFormat::ParseInfoTree* tree_;
  std::string file_;
  std::vector<std::string> lines_;
};

std::string NormalisedSequence(const std::vector<config::Colour>& colours) {
  std::string out;
  for (config::Colour c : colours) {
    if (!out.empty()) out += "-";
    out += Letter(c);
  }
  return out;
}

struct ArenaEntry {
  std::string name;
  std::string file;
  config::Experiment config;
  int line = 0;
};

}  // namespace

// ----- Locations ------------------------------------------------------------------------------

std::string FindRepoRoot(const std::string& exe, const std::string& fallback) {
  if (const char* env = std::getenv("BIOFORAGE_ROOT"); env != nullptr && *env != '\0') {
    return env;
  }
  if (!exe.empty()) {
    std::error_code ec;
    fs::path dir = fs::weakly_canonical(fs::path(exe), ec).parent_path();
    for (int i = 0; i < 8 && !dir.empty(); ++i) {
      if (IsFile(dir / "configs" / "default.textproto")) return dir.string();
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
  }
  return fallback;
}

std::string ResolveArena(const std::string& entry, const std::string& spec_dir,
                         const std::string& repo_root) {
  if (entry.empty()) return "";
  std::vector<fs::path> bases;
  const fs::path p(entry);
  if (p.is_absolute()) {
    bases.push_back(p);
  } else {
    bases.push_back(fs::path(spec_dir.empty() ? "." : spec_dir) / p);
    if (!repo_root.empty()) bases.push_back(fs::path(repo_root) / "configs" / "arenas" / p);
  }
  for (const fs::path& base : bases) {
    if (IsFile(base)) return base.lexically_normal().string();
    fs::path with_ext = base;
    with_ext += ".textproto";
    if (IsFile(with_ext)) return with_ext.lexically_normal().string();
  }
  return "";
}

// ----- Spec and runs --------------------------------------------------------------------------

std::string FormatAlpha(double alpha) {
  char buf[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, alpha);
    if (std::strtod(buf, nullptr) == alpha) break;
  }
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string RunId(const std::string& arena, int robots, const std::string& sequence, double alpha,
                  uint64_t seed) {
  std::string name;
  for (char c : arena) {
    name += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.') ? c : '_';
  }
  std::string seq;
  for (char c : sequence) {
    if (std::isalnum(static_cast<unsigned char>(c))) seq += c;
  }
  return name + "-r" + std::to_string(robots) + "-" + seq + "-a" + FormatAlpha(alpha) + "-s" +
         std::to_string(seed);
}

Campaign ParseCampaign(const std::string& text, const std::string& name,
                       const std::string& spec_dir, const std::string& repo_root) {
  Campaign campaign;
  campaign.spec_file = name;
  Spec& spec = campaign.spec;
  TextFormat::Parser parser;
  FirstError errors;
  TextFormat::ParseInfoTree tree;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &spec)) {
    throw ConfigError(name, errors.line(),
                      errors.has_error() ? errors.message() : "cannot parse the campaign spec");
  }
  const SpecLocator at(&tree, name, text);

  // Every set must name something: an empty one gives no run at all.
  if (spec.arena_size() == 0) {
    at.Fail("arena", 0, "the spec lists no arena (e.g. arena: \"A1\"); an empty set gives no run");
  }
  if (spec.robots_size() == 0) {
    at.Fail("robots", 0,
            "the spec lists no group size (e.g. robots: 4); an empty set gives no run");
  }
  if (spec.sequence_size() == 0) {
    at.Fail("sequence", 0,
            "the spec lists no activation sequence (e.g. sequence: \"B-Y-R-V\"); an empty set "
            "gives no run");
  }
  if (spec.alpha_size() == 0) {
    at.Fail("alpha", 0, "the spec lists no alpha (e.g. alpha: 1.0); an empty set gives no run");
  }
  if (spec.seed_size() == 0) {
    at.Fail("seed", 0, "the spec lists no seed (e.g. seed: 1); an empty set gives no run");
  }
  if (spec.cycles() < 1) {
    at.Fail("cycles", 0, "cycles must be at least 1, got " + std::to_string(spec.cycles()));
  }
  if (spec.first_domain() < 0 || spec.first_domain() > kMaxDomain) {
    at.Fail("first_domain", 0,
            "first_domain must be in 0.." + std::to_string(kMaxDomain) + ", got " +
                std::to_string(spec.first_domain()));
  }
  if (!(spec.max_sim_time_s() >= 0)) {
    at.Fail("max_sim_time_s", 0, "max_sim_time_s must be >= 0");
  }
  if (spec.record_pose_every() < 0) {
    at.Fail("record_pose_every", 0, "record_pose_every must be >= 0 (0 keeps the arena's)");
  }

  std::set<int> robots_seen;
  for (int i = 0; i < spec.robots_size(); ++i) {
    const int r = spec.robots(i);
    if (r < 1) at.Fail("robots", i, "robots must be at least 1, got " + std::to_string(r));
    if (!robots_seen.insert(r).second) {
      at.Fail("robots", i, "group size " + std::to_string(r) + " is listed twice");
    }
  }
  std::set<std::string> alphas_seen;
  for (int i = 0; i < spec.alpha_size(); ++i) {
    const double a = spec.alpha(i);
    if (!(a >= 0.0 && a <= 1.0)) {
      at.Fail("alpha", i, "alpha must be in [0, 1], got " + FormatAlpha(a));
    }
    if (!alphas_seen.insert(FormatAlpha(a)).second) {
      at.Fail("alpha", i, "alpha " + FormatAlpha(a) + " is listed twice");
    }
  }
  std::set<uint64_t> seeds_seen;
  for (int i = 0; i < spec.seed_size(); ++i) {
    if (!seeds_seen.insert(spec.seed(i)).second) {
      at.Fail("seed", i, "seed " + std::to_string(spec.seed(i)) + " is listed twice");
    }
  }
  std::vector<std::vector<config::Colour>> sequences;
  std::set<std::string> sequences_seen;
  for (int i = 0; i < spec.sequence_size(); ++i) {
    std::vector<config::Colour> seq;
    try {
      seq = ParseSequence(spec.sequence(i));
    } catch (const std::invalid_argument& e) {
      at.Fail("sequence", i, e.what());
    }
    std::set<int> colours;
    for (config::Colour c : seq) {
      if (!colours.insert(c).second) {
        at.Fail("sequence", i,
                "sequence \"" + spec.sequence(i) + "\" names " + Letter(c) + " twice");
      }
    }
    if (!sequences_seen.insert(NormalisedSequence(seq)).second) {
      at.Fail("sequence", i, "sequence " + NormalisedSequence(seq) + " is listed twice");
    }
    sequences.push_back(seq);
  }

  std::vector<ArenaEntry> arenas;
  std::set<std::string> arena_names;
  for (int i = 0; i < spec.arena_size(); ++i) {
    const std::string& entry = spec.arena(i);
    ArenaEntry arena;
    arena.line = at.Line("arena", i);
    arena.file = ResolveArena(entry, spec_dir, repo_root);
    if (arena.file.empty()) {
      std::string where = "in " + (spec_dir.empty() ? std::string(".") : spec_dir);
      if (!repo_root.empty())
        where += " or in " + (fs::path(repo_root) / "configs/arenas").string();
      throw ConfigError(
          name, arena.line,
          "unknown arena \"" + entry + "\": no " + entry + " or " + entry + ".textproto " + where);
    }
    arena.config = LoadExperiment(arena.file);  // its errors name the arena file and line
    arena.name = arena.config.arena().name();
    if (arena.name.empty()) arena.name = fs::path(arena.file).stem().string();
    if (!arena_names.insert(arena.name).second) {
      throw ConfigError(name, arena.line, "two arenas are named " + arena.name);
    }
    std::set<int> colours;
    for (const config::Target& t : arena.config.target()) colours.insert(t.colour());
    for (size_t s = 0; s < sequences.size(); ++s) {
      for (config::Colour c : sequences[s]) {
        if (!colours.count(c)) {
          at.Fail("sequence", static_cast<int>(s),
                  "sequence " + NormalisedSequence(sequences[s]) + " names " + Info(c).name + " (" +
                      Letter(c) + ") but arena " + arena.name + " (" + arena.file + ") has no " +
                      Info(c).name + " target");
        }
      }
    }
    arenas.push_back(std::move(arena));
  }

  std::set<std::string> ids;
  for (const ArenaEntry& arena : arenas) {
    for (int r = 0; r < spec.robots_size(); ++r) {
      for (size_t s = 0; s < sequences.size(); ++s) {
        for (int a = 0; a < spec.alpha_size(); ++a) {
          for (int sd = 0; sd < spec.seed_size(); ++sd) {
            Run run;
            run.index = campaign.runs.size();
            run.arena = arena.name;
            run.arena_class = arena.config.arena().arena_class();
            run.arena_file = arena.file;
            run.robots = spec.robots(r);
            run.sequence = NormalisedSequence(sequences[s]);
            run.alpha = spec.alpha(a);
            run.seed = spec.seed(sd);
            run.cycles = spec.cycles();
            run.id = RunId(run.arena, run.robots, run.sequence, run.alpha, run.seed);
            if (!ids.insert(run.id).second) {
              throw ConfigError(name, arena.line, "two runs would share the id " + run.id);
            }
            config::Experiment& e = run.experiment;
            e = arena.config;
            e.set_robots(run.robots);
            e.set_sequence(run.sequence);
            e.mutable_brain()->set_alpha(run.alpha);
            e.set_seed(run.seed);
            e.set_cycles(run.cycles);
            if (spec.max_sim_time_s() > 0) e.set_max_sim_time_s(spec.max_sim_time_s());
            if (spec.record_pose_every() > 0) {
              e.mutable_timing()->set_record_pose_every(spec.record_pose_every());
            }
            if (!spec.keep_start_poses()) {
              e.clear_start();
            } else {
              auto* starts = e.mutable_start();
              for (int k = starts->size() - 1; k >= 0; --k) {
                if (starts->Get(k).id() >= run.robots) starts->DeleteSubrange(k, 1);
              }
            }
            try {
              ValidateExperiment(e, run.id);
            } catch (const ConfigError& err) {
              throw ConfigError(name, at.Line("robots", r),
                                "run " + run.id + " (arena " + arena.file + "): " + err.message());
            }
            campaign.runs.push_back(std::move(run));
          }
        }
      }
    }
  }
  return campaign;
}

Campaign LoadCampaign(const std::string& path, const std::string& repo_root) {
  const std::string text = ReadFileOrThrow(path);
  return ParseCampaign(text, path, fs::path(path).parent_path().string(), repo_root);
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  auto bad = [&]() {
    return std::invalid_argument("--shard wants i/n with 0 <= i < n, got \"" + text + "\"");
  };
  if (slash == std::string::npos) throw bad();
  Shard shard;
  try {
    size_t used = 0;
    const std::string a = text.substr(0, slash);
    const std::string b = text.substr(slash + 1);
    shard.index = std::stoi(a, &used);
    if (used != a.size()) throw bad();
    shard.count = std::stoi(b, &used);
    if (used != b.size()) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) throw bad();
  return shard;
}

std::vector<size_t> ShardIndices(size_t total, const Shard& shard) {
  std::vector<size_t> out;
  for (size_t i = 0; i < total; ++i) {
    if (i % static_cast<size_t>(shard.count) == static_cast<size_t>(shard.index)) out.push_back(i);
  }
  return out;
}

// ----- Run records ----------------------------------------------------------------------------

RunRecord ReadRunRecord(const std::string& path) {
  if (!IsFile(path)) throw std::runtime_error("no record " + path);
  RunRecord rec;
  std::vector<int> sequence;
  std::map<int, std::map<int, std::vector<float>>> telemetry;  // cycle -> robot -> thresholds
  std::map<int, std::vector<int>> colours;                     // robot -> colours
  std::vector<std::pair<int, metrics::CycleRecord>> cycles;
  const bool whole = ReadRecord(path, [&](const record::RecordEntry& entry) {
    switch (entry.entry_case()) {
      case record::RecordEntry::kHeader:
        rec.has_header = true;
        rec.config = entry.header().config();
        rec.domain = entry.header().has_domain() ? entry.header().domain() : -1;
        sequence.clear();
        try {
          for (config::Colour c : ParseSequence(rec.config.sequence())) sequence.push_back(c);
        } catch (const std::invalid_argument&) {
        }
        break;
      case record::RecordEntry::kCycle: {
        const record::Cycle& c = entry.cycle();
        metrics::CycleRecord cr;
        cr.cycle = c.cycle();
        cr.rw_time_s = c.rw_time_s();
        cr.space = c.space();
        cr.distance_m.assign(c.distance_m().begin(), c.distance_m().end());
        const size_t n = std::min(sequence.size(), static_cast<size_t>(c.retriever_size()));
        for (size_t p = 0; p < n; ++p) {
          cr.colours.push_back(sequence[p]);
          cr.retrievers.push_back(c.retriever(static_cast<int>(p)));
        }
        cycles.emplace_back(c.cycle(), std::move(cr));
        break;
      }
      case record::RecordEntry::kTelemetry: {
        const record::Telemetry& t = entry.telemetry();
        telemetry[t.cycle()][t.robot_id()].assign(t.threshold().begin(), t.threshold().end());
        std::vector<int> cs;
        for (int c : t.colour()) cs.push_back(c);
        colours[t.robot_id()] = cs;
        break;
      }
      case record::RecordEntry::kEnd:
        rec.has_end = true;
        rec.cycles_completed = entry.end().cycles_completed();
        rec.end_reason = entry.end().reason();
        rec.wall_time_s = entry.end().wall_time_s();
        break;
      default:
        break;
    }
  });
  rec.truncated = !whole;
  std::stable_sort(cycles.begin(), cycles.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [number, cycle] : cycles) rec.cycles.push_back(std::move(cycle));
  const int robots = std::max(rec.config.robots(), 0);
  rec.telemetry_colours.assign(static_cast<size_t>(robots), {});
  for (const auto& [robot, cs] : colours) {
    if (robot >= 0 && robot < robots) rec.telemetry_colours[static_cast<size_t>(robot)] = cs;
  }
  rec.telemetry.assign(rec.cycles.size(), std::vector<std::vector<float>>(robots));
  for (size_t k = 0; k < rec.cycles.size(); ++k) {
    const auto it = telemetry.find(rec.cycles[k].cycle);
    if (it == telemetry.end()) continue;
    for (const auto& [robot, thresholds] : it->second) {
      if (robot >= 0 && robot < robots) rec.telemetry[k][static_cast<size_t>(robot)] = thresholds;
    }
  }
  return rec;
}

RunState CheckRun(const std::string& run_dir, const Run& run) {
  const std::string path = (fs::path(run_dir) / "run.pb").string();
  if (!IsFile(path)) return RunState::kMissing;
  RunRecord rec;
  try {
    rec = ReadRunRecord(path);
  } catch (const std::exception&) {
    return RunState::kPartial;
  }
  if (!rec.has_header || !rec.has_end) return RunState::kPartial;
  const config::Experiment& c = rec.config;
  if (c.robots() != run.robots || c.seed() != run.seed || c.sequence() != run.sequence ||
      FormatAlpha(c.brain().alpha()) != FormatAlpha(run.alpha) || c.cycles() != run.cycles ||
      c.arena().name() != run.experiment.arena().name()) {
    return RunState::kPartial;  // a record of another run: redo it
  }
  if (rec.cycles_completed >= run.cycles) return RunState::kComplete;
  if (run.experiment.max_sim_time_s() > 0 && rec.end_reason == "max sim time") {
    return RunState::kComplete;
  }
  return RunState::kPartial;
}

// ----- Per-run measures -----------------------------------------------------------------------

namespace {

double MeanOf(const std::vector<metrics::CycleRecord>& cycles, size_t begin, size_t end,
              double metrics::CycleRecord::*field) {
  if (end <= begin) return std::nan("");
  double sum = 0.0;
  for (size_t k = begin; k < end; ++k) sum += cycles[k].*field;
  return sum / static_cast<double>(end - begin);
}

}  // namespace

RunMetrics AnalyseRun(const RunRecord& record, int window) {
  RunMetrics m;
  const config::Experiment& c = record.config;
  m.arena = c.arena().name();
  m.arena_class = c.arena().arena_class();
  m.robots = c.robots();
  m.sequence = c.sequence();
  try {
    const auto seq = ParseSequence(c.sequence());
    m.sequence = NormalisedSequence(seq);
    for (config::Colour col : seq) m.sequence_colours.push_back(col);
  } catch (const std::invalid_argument&) {
  }
  m.alpha = c.brain().alpha();
  m.seed = c.seed();
  m.cycles_requested = c.cycles();
  const size_t n = record.cycles.size();
  m.cycles = static_cast<int>(n);
  m.complete = record.has_header && record.has_end &&
               (record.cycles_completed >= c.cycles() || record.end_reason == "max sim time") &&
               n > 0;
  window = std::max(window, 1);
  m.window = static_cast<int>(std::min<size_t>(static_cast<size_t>(window), n));
  m.early_window = n >= 2 ? static_cast<int>(std::min<size_t>(static_cast<size_t>(window), n / 2))
                          : static_cast<int>(n);
  m.solution = metrics::SolutionOverWindow(record.cycles, m.robots, n, std::max(m.window, 1));
  m.solution_string = metrics::SolutionString(m.solution, m.sequence_colours);
  if (m.window >= 1)
    m.specialisation = metrics::SpecialisationIndex(record.cycles, m.solution, m.window);
  m.solution_entropy = metrics::SocialEntropy(m.solution);

  const size_t ew = static_cast<size_t>(m.early_window);
  m.rw_time_first = MeanOf(record.cycles, 0, ew, &metrics::CycleRecord::rw_time_s);
  m.rw_time_last = MeanOf(record.cycles, n - ew, n, &metrics::CycleRecord::rw_time_s);
  m.space_first = MeanOf(record.cycles, 0, ew, &metrics::CycleRecord::space);
  m.space_last = MeanOf(record.cycles, n - ew, n, &metrics::CycleRecord::space);

  // D(k): k = 0 is the start (every vision neuron at vth_initial), then after each Rw; a robot
  // whose telemetry for a cycle is missing keeps its last known thresholds.
  const size_t robots = static_cast<size_t>(std::max(m.robots, 0));
  std::vector<int> arena_colours;
  for (const config::Target& t : c.target()) arena_colours.push_back(t.colour());
  std::vector<std::vector<int>> colours(robots, arena_colours);
  std::vector<std::vector<float>> current(robots);
  for (size_t r = 0; r < robots; ++r) {
    if (r < record.telemetry_colours.size() && !record.telemetry_colours[r].empty()) {
      colours[r] = record.telemetry_colours[r];
    }
    current[r].assign(colours[r].size(), static_cast<float>(c.brain().vth_initial()));
  }
  const double i_ina = c.brain().i_ina();
  m.diversity.push_back(metrics::Diversity(current, i_ina));
  m.caste_diversity.push_back(metrics::CasteDiversity(current, i_ina));
  for (size_t k = 0; k < n; ++k) {
    if (k < record.telemetry.size()) {
      for (size_t r = 0; r < robots && r < record.telemetry[k].size(); ++r) {
        if (!record.telemetry[k][r].empty()) {
          current[r] = record.telemetry[k][r];
          m.has_telemetry = true;
        }
      }
    }
    m.diversity.push_back(metrics::Diversity(current, i_ina));
    m.caste_diversity.push_back(metrics::CasteDiversity(current, i_ina));
  }
  m.diversity_rise = metrics::RiseTime(m.diversity);
  m.caste_diversity_rise = metrics::RiseTime(m.caste_diversity);
  m.learned_entropy = metrics::SocialEntropy(metrics::ActiveSets(colours, current, i_ina));

  std::string distances;
  for (int i = 0; i < c.target_size(); ++i) {
    for (int j = i + 1; j < c.target_size(); ++j) {
      const auto& a = c.target(i);
      const auto& b = c.target(j);
      if (a.colour() < 1 || a.colour() > kNumColours || b.colour() < 1 ||
          b.colour() > kNumColours) {
        continue;
      }
      if (!distances.empty()) distances += ", ";
      distances +=
          std::string(1, Letter(a.colour())) + Letter(b.colour()) + " = " +
          Num(std::hypot(a.position().x() - b.position().x(), a.position().y() - b.position().y()),
              2);
    }
  }
  m.target_distances = distances;
  return m;
}

// ----- runs.csv -------------------------------------------------------------------------------

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string RunsCsvHeader() {
  return "id,arena,arena_class,robots,sequence,alpha,seed,domain,status,cycles_completed,"
         "solution,rw_time_first_s,rw_time_last_s,space_first,space_last,wall_time_s,exit_code,"
         "start_unix_s,end_unix_s\n";
}

std::string RunsCsvLine(const RunRow& row) {
  const Run& r = *row.run;
  auto opt = [](bool has, double v, int precision) { return has ? Num(v, precision) : ""; };
  std::ostringstream os;
  os << CsvField(r.id) << ',' << CsvField(r.arena) << ',' << CsvField(r.arena_class) << ','
     << r.robots << ',' << r.sequence << ',' << FormatAlpha(r.alpha) << ',' << r.seed << ','
     << (row.domain >= 0 ? std::to_string(row.domain) : "") << ',' << row.status << ','
     << (row.has_metrics ? std::to_string(row.metrics.cycles) : "") << ','
     << CsvField(row.has_metrics ? row.metrics.solution_string : "") << ','
     << opt(row.has_metrics, row.metrics.rw_time_first, 3) << ','
     << opt(row.has_metrics, row.metrics.rw_time_last, 3) << ','
     << opt(row.has_metrics, row.metrics.space_first, 4) << ','
     << opt(row.has_metrics, row.metrics.space_last, 4) << ','
     << opt(row.wall_time_s > 0, row.wall_time_s, 2) << ','
     << (row.exit_code >= 0 ? std::to_string(row.exit_code) : "") << ','
     << opt(row.start_unix_s > 0, row.start_unix_s, 3) << ','
     << opt(row.end_unix_s > 0, row.end_unix_s, 3) << '\n';
  return os.str();
}

// ----- The campaign command -------------------------------------------------------------------

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_stop_count = 0;

void OnStopSignal(int sig) {
  g_stop_signal = sig;
  g_stop_count = g_stop_count + 1;
}

// Installs SIGINT/SIGTERM handlers for the life of the object and restores the old ones.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    g_stop_count = 0;
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: sleeps end early
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

void Usage(FILE* out) {
  std::fprintf(out,
               "usage: bioforage campaign SPEC --jobs J --out DIR [--shard i/n] "
               "[--first-domain D]\n"
               "  Runs every combination of SPEC (arenas x robots x sequences x alphas x seeds),\n"
               "  J at a time, each as `bioforage run` on its own DDS domain (first_domain ..\n"
               "  first_domain + J - 1). DIR/runs/<id>/ holds each run; DIR/runs.csv lists them.\n"
               "  Runs already complete in DIR are skipped, so a stopped campaign resumes.\n"
               "  --shard i/n runs only the runs with index %% n == i (0 <= i < n).\n"
               "  Exit: 0 all runs succeeded, 1 some failed, 2 bad input, 130 interrupted.\n");
}

// Holds DIR/.campaign.lock while the campaign and any process it started live (children inherit
// the descriptor), so a second campaign in DIR waits for the first one's processes to go.
int LockCampaignDir(const std::string& dir, double wait_s) {
  const std::string path = (fs::path(dir) / ".campaign.lock").string();
  const int fd = ::open(path.c_str(), O_CREAT | O_RDWR, 0644);  // no O_CLOEXEC: inherited
  if (fd < 0) return -1;
  const auto start = std::chrono::steady_clock::now();
  bool told = false;
  while (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (!told) {
      std::fprintf(stderr,
                   "bioforage campaign: %s is locked by another campaign or by the processes of "
                   "a stopped one; waiting up to %.0f s\n",
                   dir.c_str(), wait_s);
      told = true;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > wait_s ||
        g_stop_signal != 0) {
      ::close(fd);
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return fd;
}

// Takes the host-wide locks of DDS domains first .. first + count - 1 (the files `bioforage run`
// takes for the domains it picks itself), so two campaigns on one host never share a domain.
// Children inherit the descriptors, so a domain stays taken while a run on it lives. Returns the
// descriptors, or the domain that is taken.
std::vector<int> LockDomains(int first, int count, double wait_s, int* taken) {
  std::vector<int> fds;
  for (int d = first; d < first + count; ++d) {
    const std::string path = "/tmp/bioforage-domain-" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR, 0644);  // no O_CLOEXEC: inherited
    const auto start = std::chrono::steady_clock::now();
    bool locked = fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0;
    while (fd >= 0 && !locked && g_stop_signal == 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
               wait_s) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      locked = flock(fd, LOCK_EX | LOCK_NB) == 0;
    }
    if (!locked) {
      if (fd >= 0) ::close(fd);
      for (int f : fds) ::close(f);
      *taken = d;
      return {};
    }
    fds.push_back(fd);
  }
  return fds;
}

// Starts `bioforage run` for one run in its own process group; -1 if fork failed.
pid_t StartChild(const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const char* log = log_path.c_str();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // the campaign died (even by SIGKILL): stop the run
    if (getppid() != parent) _exit(1);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGINT, &dfl, nullptr);
    sigaction(SIGTERM, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, 0);
    const int out = ::open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) {
      dup2(out, 1);
      dup2(out, 2);
    }
    execv(argv[0], argv.data());
    const char msg[] = "bioforage campaign: cannot exec the bioforage binary\n";
    (void)!write(2, msg, sizeof msg - 1);
    _exit(127);
  }
  setpgid(pid, pid);  // also in the parent, so the group exists before any kill
  return pid;
}

// The exit code of a wait status: the code, or 128 + signal.
int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

struct Slot {
  pid_t pid = -1;
  size_t row = 0;  // index into rows
  std::chrono::steady_clock::time_point started;
};

class Progress {
 public:
  Progress(size_t total, int jobs) : total_(total), jobs_(jobs), tty_(isatty(2) != 0) {}

  void set_done(size_t done) { done_ = done; }
  void Finished(const std::string& line, bool ok, double seconds) {
    ++done_;
    if (!ok) ++failed_;
    if (seconds > 0) {
      ++measured_;
      run_seconds_ += seconds;
      running_elapsed_ = std::max(0.0, running_elapsed_ - seconds);  // it was counted there
    }
    if (tty_) {
      if (!ok) std::fprintf(stderr, "\r\033[K%s\n", line.c_str());
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s; %d running, %d failed, ETA %s\n", done_, total_,
                   line.c_str(), running_, failed_, Eta().c_str());
    }
    last_draw_ = {};
    Draw();
  }
  void set_running(int running) { running_ = running; }
  // Seconds the running runs have been going, summed: the ETA counts them as partly done.
  void set_running_elapsed(double seconds) { running_elapsed_ = seconds; }
  void Draw() {
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(250)) return;
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled =
        total_ == 0 ? kWidth : static_cast<int>(kWidth * static_cast<double>(done_) / total_);
    std::string bar(static_cast<size_t>(filled), '#');
    bar += std::string(static_cast<size_t>(kWidth - filled), '.');
    std::fprintf(stderr, "\r\033[K[%s] %zu/%zu done, %d running, %d failed, ETA %s", bar.c_str(),
                 done_, total_, running_, failed_, Eta().c_str());
    std::fflush(stderr);
  }
  void End() {
    if (tty_) {
      last_draw_ = {};
      Draw();
      std::fprintf(stderr, "\n");
    }
  }
  int failed() const { return failed_; }

 private:
  std::string Eta() const {
    if (done_ >= total_) return "0s";
    if (measured_ == 0) return "?";
    const double mean = run_seconds_ / measured_;
    const double left = static_cast<double>(total_ - done_);
    // Runs still to go at the mean run time, less what the running ones have done already.
    const double work = std::max(0.0, mean * left - running_elapsed_);
    return FormatDuration(work / std::max(1, std::min<int>(jobs_, static_cast<int>(left))));
  }

  size_t total_;
  int jobs_;
  bool tty_;
  size_t done_ = 0;
  int failed_ = 0;
  int running_ = 0;
  int measured_ = 0;
  double run_seconds_ = 0.0;
  double running_elapsed_ = 0.0;
  std::chrono::steady_clock::time_point last_draw_{};
};

// The status of a run that max_sim_time_s stopped before all its cycles: a success.
constexpr const char* kStoppedByTime = "max_sim_time";
bool IsSuccess(const std::string& status) { return status == "ok" || status == kStoppedByTime; }

// Fills a row's measures from the run's record, if there is one.
void LoadRowRecord(const std::string& run_dir, RunRow* row) {
  try {
    const RunRecord rec = ReadRunRecord((fs::path(run_dir) / "run.pb").string());
    row->metrics = AnalyseRun(rec);
    row->has_metrics = true;
    if (row->domain < 0 && rec.domain >= 0) row->domain = rec.domain;  // from an earlier session
    if (row->wall_time_s <= 0 && rec.wall_time_s > 0) row->wall_time_s = rec.wall_time_s;
  } catch (const std::exception&) {
    row->has_metrics = false;
  }
}

// Splits one CSV line (fields may be quoted, with "" for a quote).
std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

// An earlier runs.csv of DIR as id -> column -> value (empty if there is none).
std::map<std::string, std::map<std::string, std::string>> ReadRunsCsv(const std::string& path) {
  std::map<std::string, std::map<std::string, std::string>> rows;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = SplitCsvLine(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.empty() || f[0].empty()) continue;
    auto& row = rows[f[0]];
    for (size_t i = 0; i < f.size() && i < header.size(); ++i) row[header[i]] = f[i];
  }
  return rows;
}

double ToDouble(const std::map<std::string, std::string>& row, const std::string& key,
                double fallback) {
  const auto it = row.find(key);
  if (it == row.end() || it->second.empty()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : fallback;
}

void WriteRunsCsv(const std::string& out_dir, const std::vector<RunRow>& rows) {
  std::string text = RunsCsvHeader();
  for (const RunRow& row : rows) text += RunsCsvLine(row);
  WriteFileAtomically((fs::path(out_dir) / "runs.csv").string(), text);
}

}  // namespace

int CampaignCommand(int argc, char** argv, const CommandEnv& env) {
  std::string spec_path;
  std::string out_dir;
  int jobs = 1;
  Shard shard;
  int first_domain = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "-h" || a == "--help") {
        Usage(stdout);
        return 0;
      } else if (a == "--jobs" || a == "-j") {
        const std::string v = value("--jobs");
        size_t used = 0;
        jobs = std::stoi(v, &used);
        if (used != v.size() || jobs < 1) throw std::invalid_argument("--jobs wants a number >= 1");
      } else if (a == "--out") {
        out_dir = value("--out");
      } else if (a == "--shard") {
        shard = ParseShard(value("--shard"));
      } else if (a == "--first-domain") {
        const std::string v = value("--first-domain");
        size_t used = 0;
        first_domain = std::stoi(v, &used);
        if (used != v.size() || first_domain < 0) {
          throw std::invalid_argument("--first-domain wants a domain id >= 0");
        }
      } else if (!a.empty() && a[0] == '-') {
        throw std::invalid_argument("unknown option " + a);
      } else if (spec_path.empty()) {
        spec_path = a;
      } else {
        throw std::invalid_argument("one SPEC only, got " + spec_path + " and " + a);
      }
    } catch (const std::logic_error& e) {
      std::fprintf(stderr, "bioforage campaign: %s\n", e.what());
      Usage(stderr);
      return kExitBadInput;
    }
  }
  if (spec_path.empty() || out_dir.empty()) {
    std::fprintf(stderr, "bioforage campaign: %s\n",
                 spec_path.empty() ? "no SPEC given" : "no --out DIR given");
    Usage(stderr);
    return kExitBadInput;
  }

  Campaign campaign;
  try {
    campaign = LoadCampaign(spec_path, env.repo_root);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  if (first_domain < 0) first_domain = campaign.spec.first_domain();
  if (first_domain < 0 || first_domain + jobs - 1 > kMaxDomain) {
    std::fprintf(stderr,
                 "bioforage campaign: DDS domains %d..%d do not fit in 0..%d (first_domain, "
                 "--jobs)\n",
                 first_domain, first_domain + jobs - 1, kMaxDomain);
    return kExitBadInput;
  }
  std::string exe = env.exe;
  if (exe.empty() || ::access(exe.c_str(), X_OK) != 0) {
    std::fprintf(stderr, "bioforage campaign: cannot run the bioforage binary \"%s\"\n",
                 exe.c_str());
    return 1;
  }

  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "runs", ec);
  if (ec) {
    std::fprintf(stderr, "bioforage campaign: cannot create %s/runs: %s\n", out_dir.c_str(),
                 ec.message().c_str());
    return 1;
  }

  StopSignals signals;
  const int lock_fd = LockCampaignDir(out_dir, 60.0);
  if (lock_fd < 0) {
    if (g_stop_signal != 0) return 130;
    std::fprintf(stderr, "bioforage campaign: %s is in use by another campaign\n", out_dir.c_str());
    return 1;
  }
  int taken = -1;
  std::vector<int> locks = LockDomains(first_domain, jobs, 2.0, &taken);
  if (locks.empty()) {
    ::close(lock_fd);
    if (g_stop_signal != 0) return 130;
    std::fprintf(stderr,
                 "bioforage campaign: DDS domain %d is in use by another bioforage process on "
                 "this host (/tmp/bioforage-domain-%d.lock); choose other domains with "
                 "--first-domain or first_domain\n",
                 taken, taken);
    return 1;
  }
  locks.push_back(lock_fd);
  struct LockCloser {
    std::vector<int> fds;
    ~LockCloser() {
      for (int fd : fds) ::close(fd);
    }
  } lock_closer{locks};

  try {
    WriteFileAtomically((fs::path(out_dir) / "campaign.textproto").string(),
                        ReadFileOrThrow(spec_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bioforage campaign: %s\n", e.what());
    return 1;
  }

  const std::vector<size_t> indices = ShardIndices(campaign.runs.size(), shard);
  // What an earlier session measured of the runs it finished (domain, wall and clock times).
  const auto earlier = ReadRunsCsv((fs::path(out_dir) / "runs.csv").string());
  std::vector<RunRow> rows;
  std::deque<size_t> pending;  // indices into rows
  size_t already = 0;
  for (size_t idx : indices) {
    RunRow row;
    row.run = &campaign.runs[idx];
    const std::string run_dir = (fs::path(out_dir) / "runs" / row.run->id).string();
    const RunState state = CheckRun(run_dir, *row.run);
    if (state == RunState::kComplete) {
      row.status = "ok";
      if (const auto it = earlier.find(row.run->id); it != earlier.end()) {
        row.domain = static_cast<int>(ToDouble(it->second, "domain", -1));
        row.wall_time_s = ToDouble(it->second, "wall_time_s", 0);
        row.exit_code = static_cast<int>(ToDouble(it->second, "exit_code", -1));
        row.start_unix_s = ToDouble(it->second, "start_unix_s", 0);
        row.end_unix_s = ToDouble(it->second, "end_unix_s", 0);
      }
      LoadRowRecord(run_dir, &row);
      if (row.has_metrics && row.metrics.cycles < row.run->cycles) row.status = kStoppedByTime;
      ++already;
    } else {
      row.status = "pending";
      pending.push_back(rows.size());
    }
    rows.push_back(std::move(row));
  }
  std::fprintf(
      stderr,
      "bioforage campaign %s: %zu runs%s, %zu already complete, %zu to run, %d at a "
      "time on DDS domains %d..%d, into %s\n",
      campaign.spec.name().empty() ? spec_path.c_str() : campaign.spec.name().c_str(), rows.size(),
      shard.count > 1
          ? (" (shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + " of " +
             std::to_string(campaign.runs.size()) + ")")
                .c_str()
          : "",
      already, pending.size(), jobs, first_domain, first_domain + jobs - 1, out_dir.c_str());
  try {
    WriteRunsCsv(out_dir, rows);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bioforage campaign: %s\n", e.what());
    return 1;
  }

  Progress progress(rows.size(), jobs);
  progress.set_done(already);
  std::vector<Slot> slots(static_cast<size_t>(jobs));
  int running = 0;
  bool any_failed = false;

  auto finish = [&](Slot& slot, int status) {
    RunRow& row = rows[slot.row];
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - slot.started).count();
    row.wall_time_s = seconds;
    row.end_unix_s = NowUnix();
    row.exit_code = ExitCode(status);
    const std::string run_dir = (fs::path(out_dir) / "runs" / row.run->id).string();
    const RunState state = CheckRun(run_dir, *row.run);
    LoadRowRecord(run_dir, &row);
    row.wall_time_s = seconds;
    // `bioforage run` exits 3 when max_sim_time_s stopped the run: a complete run too.
    const bool by_time =
        state == RunState::kComplete && row.has_metrics && row.metrics.cycles < row.run->cycles;
    const bool ok =
        state == RunState::kComplete && (row.exit_code == 0 || (row.exit_code == 3 && by_time));
    row.status = ok ? (by_time ? kStoppedByTime : "ok") : "failed";
    if (!ok) any_failed = true;
    slot.pid = -1;
    --running;
    progress.set_running(running);
    std::string line = row.run->id + " " + row.status + " in " + FormatDuration(seconds) +
                       " (domain " + std::to_string(row.domain) + ", cycles " +
                       (row.has_metrics ? std::to_string(row.metrics.cycles) : "0") + "/" +
                       std::to_string(row.run->cycles);
    if (!ok) {
      line += ", exit " + std::to_string(row.exit_code) + "; see " + run_dir + "/launcher.log";
    }
    line += ")";
    progress.Finished(line, ok, seconds);
    try {
      WriteRunsCsv(out_dir, rows);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bioforage campaign: %s\n", e.what());
    }
  };

  auto start = [&](size_t slot_index, size_t row_index) {
    RunRow& row = rows[row_index];
    const Run& run = *row.run;
    const fs::path run_dir = fs::path(out_dir) / "runs" / run.id;
    std::error_code err;
    fs::remove_all(run_dir, err);  // a partial run is redone from scratch
    fs::create_directories(run_dir, err);
    row.domain = first_domain + static_cast<int>(slot_index);
    row.start_unix_s = NowUnix();
    row.has_metrics = false;
    const std::string input = (run_dir / "input.textproto").string();
    try {
      WriteFileAtomically(input, "# Run " + run.id + " of campaign " + campaign.spec_file +
                                     " (arena " + run.arena_file + ")\n" +
                                     ExperimentToText(run.experiment));
    } catch (const std::exception& e) {
      row.status = "failed";
      any_failed = true;
      progress.Finished(run.id + " failed: " + e.what(), false, 0.0);
      return;
    }
    const std::vector<std::string> args = {exe,        "run",
                                           "--config", input,
                                           "--out",    run_dir.string(),
                                           "--domain", std::to_string(row.domain),
                                           "--quiet"};
    Slot& slot = slots[slot_index];
    slot.pid = StartChild(args, (run_dir / "launcher.log").string());
    slot.row = row_index;
    slot.started = std::chrono::steady_clock::now();
    if (slot.pid < 0) {
      slot.pid = -1;
      row.status = "failed";
      any_failed = true;
      progress.Finished(run.id + " failed: cannot fork", false, 0.0);
      return;
    }
    row.status = "running";
    ++running;
    progress.set_running(running);
  };

  while ((!pending.empty() || running > 0) && g_stop_signal == 0) {
    bool changed = false;
    for (size_t s = 0; s < slots.size() && !pending.empty() && g_stop_signal == 0; ++s) {
      if (slots[s].pid >= 0) continue;
      const size_t row_index = pending.front();
      pending.pop_front();
      start(s, row_index);
      changed = true;
    }
    if (changed) {
      try {
        WriteRunsCsv(out_dir, rows);
      } catch (const std::exception&) {
      }
    }
    for (Slot& slot : slots) {
      if (slot.pid < 0) continue;
      int status = 0;
      const pid_t r = waitpid(slot.pid, &status, WNOHANG);
      if (r == slot.pid) {
        finish(slot, status);
      } else if (r < 0 && errno == ECHILD) {
        finish(slot, 1 << 8);
      }
    }
    double elapsed = 0.0;
    for (const Slot& slot : slots) {
      if (slot.pid >= 0) {
        elapsed +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - slot.started).count();
      }
    }
    progress.set_running_elapsed(elapsed);
    progress.Draw();
    if (running > 0 || !pending.empty()) {
      struct timespec ts = {0, 100 * 1000 * 1000};
      nanosleep(&ts, nullptr);  // a signal ends it early
    }
  }

  if (g_stop_signal != 0) {
    progress.End();
    std::fprintf(stderr, "bioforage campaign: %s: stopping %d running run(s)\n",
                 strsignal(g_stop_signal), running);
    for (Slot& slot : slots) {
      if (slot.pid >= 0) kill(-slot.pid, SIGTERM);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    const int count_at_stop = g_stop_count;
    while (running > 0) {
      for (Slot& slot : slots) {
        if (slot.pid < 0) continue;
        int status = 0;
        const pid_t r = waitpid(slot.pid, &status, WNOHANG);
        if (r == slot.pid || (r < 0 && errno == ECHILD)) {
          RunRow& row = rows[slot.row];
          row.status = "interrupted";
          row.exit_code = r == slot.pid ? ExitCode(status) : -1;
          row.end_unix_s = NowUnix();
          row.wall_time_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - slot.started)
                  .count();
          slot.pid = -1;
          --running;
        }
      }
      if (running == 0) break;
      if (std::chrono::steady_clock::now() > deadline || g_stop_count > count_at_stop) {
        for (Slot& slot : slots) {
          if (slot.pid >= 0) kill(-slot.pid, SIGKILL);  // too slow, or a second Ctrl-C
        }
      }
      struct timespec ts = {0, 50 * 1000 * 1000};
      nanosleep(&ts, nullptr);
    }
    // The runs' other processes (world, agents) may be in their own groups; they hold the lock
    // until they are gone. Give them a moment so a restart finds DIR free.
    try {
      WriteRunsCsv(out_dir, rows);
    } catch (const std::exception&) {
    }
    std::fprintf(stderr, "bioforage campaign: interrupted; run it again to resume\n");
    return 130;
  }
  progress.End();
  int ok = 0;
  int failed = 0;
  for (const RunRow& row : rows) (IsSuccess(row.status) ? ok : failed)++;
  std::fprintf(stderr, "bioforage campaign: %d ok, %d failed; %s\n", ok, failed,
               (fs::path(out_dir) / "runs.csv").string().c_str());
  return any_failed || failed > 0 ? 1 : 0;
}

// ----- Report ---------------------------------------------------------------------------------

namespace {

constexpr const char* kNoRuns = "n/a (no runs)";
const std::vector<std::string> kKnownClasses = {"asymmetric", "competitive", "symmetric"};

struct Stat {
  size_t n = 0;
  double mean = std::nan("");
  double sem = std::nan("");
  double median = std::nan("");
  double q1 = std::nan("");
  double q3 = std::nan("");
  double min = std::nan("");
  double max = std::nan("");
};

// Linear interpolation between order statistics (numpy's default).
double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Stat Describe(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  Stat s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() >= 2) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sem = std::sqrt(ss / static_cast<double>(v.size() - 1)) / std::sqrt(double(v.size()));
  }
  s.median = Quantile(v, 0.5);
  s.q1 = Quantile(v, 0.25);
  s.q3 = Quantile(v, 0.75);
  s.min = v.front();
  s.max = v.back();
  return s;
}

// "12.3 ± 0.4" (SEM over the runs), "12.3" for a single run, kNoRuns for none.
std::string MeanSem(const std::vector<double>& v, int precision) {
  const Stat s = Describe(v);
  if (s.n == 0) return kNoRuns;
  if (s.n == 1) return Num(s.mean, precision);
  return Num(s.mean, precision) + " ± " + Num(s.sem, precision);
}

std::string MeanSemN(const std::vector<double>& v, int precision) {
  const Stat s = Describe(v);
  if (s.n == 0) return kNoRuns;
  return MeanSem(v, precision) + " (n=" + std::to_string(s.n) + ")";
}

std::string EarlyLate(const std::vector<double>& early, const std::vector<double>& late,
                      int precision) {
  if (Describe(early).n == 0) return kNoRuns;
  return MeanSem(early, precision) + " → " + MeanSem(late, precision);
}

std::string MemoryLabel(double alpha) {
  if (alpha == 1.0) return "STM (alpha = 1)";
  if (alpha == 0.0) return "LTM only (alpha = 0)";
  return "STM + LTM (alpha = " + FormatAlpha(alpha) + ")";
}

std::string ClassLabel(const std::string& c) { return c.empty() ? "unclassified" : c; }

double Improvement(double first, double last) {
  if (!(std::isfinite(first) && std::isfinite(last)) || first <= 0) return std::nan("");
  return 100.0 * (first - last) / first;
}

// A Markdown table; every cell must be non-empty.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void Row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str() const {
    auto line = [](const std::vector<std::string>& cells) {
      std::string out = "|";
      for (const std::string& c : cells) {
        const std::string cell = c.empty() ? kNoRuns : c;
        std::string escaped;
        for (char ch : cell) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
        out += " " + escaped + " |";
      }
      return out + "\n";
    };
    std::string out = line(header_);
    out += "|";
    for (size_t i = 0; i < header_.size(); ++i) out += " --- |";
    out += "\n";
    for (const auto& r : rows_) out += line(r);
    return out + "\n";
  }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// What the report is grouped by.
struct Axes {
  std::vector<std::string> classes;  // the three of the paper, then any other found
  std::vector<int> robots;           // group sizes found ({3, 4} if none)
  std::vector<double> alphas;        // found, descending ({1} if none)
  std::vector<double> memories;      // 1 and 0.5 always, then any other found
  std::vector<std::string> arenas;   // found, by class then name
  std::map<std::string, std::string> arena_class;
};

Axes MakeAxes(const ReportInput& input) {
  Axes ax;
  ax.classes = kKnownClasses;
  std::set<int> robots;
  std::set<double, std::greater<double>> alphas;
  std::map<std::string, std::string> arena_class;
  for (const ReportRun& r : input.runs) {
    const RunMetrics& m = r.metrics;
    if (std::find(ax.classes.begin(), ax.classes.end(), m.arena_class) == ax.classes.end()) {
      ax.classes.push_back(m.arena_class);
    }
    robots.insert(m.robots);
    alphas.insert(m.alpha);
    arena_class.emplace(m.arena, m.arena_class);
  }
  ax.robots.assign(robots.begin(), robots.end());
  if (ax.robots.empty()) ax.robots = {3, 4};
  ax.alphas.assign(alphas.begin(), alphas.end());
  if (ax.alphas.empty()) ax.alphas = {1.0};
  ax.memories = {1.0, 0.5};
  for (double a : ax.alphas) {
    if (a != 1.0 && a != 0.5) ax.memories.push_back(a);
  }
  ax.arena_class = arena_class;
  for (const std::string& c : ax.classes) {
    for (const auto& [arena, cls] : arena_class) {
      if (cls == c) ax.arenas.push_back(arena);
    }
  }
  return ax;
}

template <typename Pred>
std::vector<const RunMetrics*> Select(const ReportInput& input, Pred pred) {
  std::vector<const RunMetrics*> out;
  for (const ReportRun& r : input.runs) {
    if (pred(r.metrics)) out.push_back(&r.metrics);
  }
  return out;
}

template <typename F>
std::vector<double> Values(const std::vector<const RunMetrics*>& runs, F f) {
  std::vector<double> out;
  for (const RunMetrics* m : runs) out.push_back(f(*m));
  return out;
}

std::string SolutionsCell(const std::vector<const RunMetrics*>& runs) {
  if (runs.empty()) return kNoRuns;
  std::map<std::string, int> counts;
  for (const RunMetrics* m : runs) {
    counts[m->solution_string.empty() ? "(no robot kept a target)" : m->solution_string]++;
  }
  std::vector<std::pair<int, std::string>> sorted;
  for (const auto& [s, n] : counts) sorted.emplace_back(-n, s);
  std::sort(sorted.begin(), sorted.end());
  std::string out;
  for (const auto& [neg, s] : sorted) {
    if (!out.empty()) out += "<br>";
    out += "`" + s + "` " + std::to_string(-neg) + "/" + std::to_string(runs.size());
  }
  return out;
}

// Window ends of S(w) shown in Table 4: multiples of w and each run's last end.
std::vector<int> SpecialisationRows(const ReportInput& input) {
  std::set<int> rows;
  for (const ReportRun& r : input.runs) {
    const RunMetrics& m = r.metrics;
    if (m.specialisation.empty()) continue;
    const int first_end = m.window;
    const int last_end = m.window + static_cast<int>(m.specialisation.size()) - 1;
    for (int e = first_end; e <= last_end; ++e) {
      if (e % input.window == 0) rows.insert(e);
    }
    rows.insert(last_end);
  }
  return {rows.begin(), rows.end()};
}

double SpecialisationAt(const RunMetrics& m, int end) {
  const int j = end - m.window;
  if (j < 0 || j >= static_cast<int>(m.specialisation.size())) return std::nan("");
  return m.specialisation[static_cast<size_t>(j)];
}

double DiversityAt(const std::vector<double>& d, int k) {
  if (k < 0 || k >= static_cast<int>(d.size())) return std::nan("");
  return d[static_cast<size_t>(k)];
}

std::vector<int> DiversitySamples(const ReportInput& input) {
  int kmax = 0;
  for (const ReportRun& r : input.runs) kmax = std::max(kmax, r.metrics.cycles);
  std::vector<int> ks;
  if (kmax <= 6) {
    for (int k = 0; k <= kmax; ++k) ks.push_back(k);
  } else {
    for (int j = 0; j <= 5; ++j) {
      const int k = static_cast<int>(std::lround(kmax * j / 5.0));
      if (ks.empty() || ks.back() != k) ks.push_back(k);
    }
  }
  return ks;
}

std::string RiseCell(const std::vector<const RunMetrics*>& runs, bool caste) {
  if (runs.empty()) return kNoRuns;
  std::vector<double> rises;
  for (const RunMetrics* m : runs) {
    const int rise = caste ? m->caste_diversity_rise : m->diversity_rise;
    if (rise >= 0) rises.push_back(rise);
  }
  if (rises.empty()) {
    return "n/a (D never rose in " + std::to_string(runs.size()) + " run" +
           (runs.size() == 1 ? "" : "s") + ")";
  }
  std::string out = MeanSem(rises, 1);
  if (rises.size() < runs.size()) {
    out += " (" + std::to_string(runs.size() - rises.size()) + " never rose)";
  }
  return out;
}

std::string JsonNum(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string JsonStr(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

template <typename T, typename F>
std::string JsonArray(const std::vector<T>& v, F f) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += f(v[i]);
  }
  return out + "]";
}

std::string JsonNums(const std::vector<double>& v) { return JsonArray(v, JsonNum); }

}  // namespace

std::vector<std::string> PlotFiles() {
  return {"fig3_improvement.png", "table4_specialisation.png", "table5_diversity.png",
          "fig4_rise_time.png"};
}

ReportInput CollectRuns(const std::vector<std::string>& dirs, int window) {
  ReportInput input;
  input.window = std::max(window, 1);
  std::set<std::string> seen;
  for (const std::string& dir : dirs) {
    const fs::path runs_dir = fs::path(dir) / "runs";
    std::error_code ec;
    if (!fs::is_directory(runs_dir, ec)) {
      throw ConfigError(dir, 0, "not a campaign folder: it has no runs/ folder");
    }
    input.sources.push_back(dir);
    if (input.title.empty()) {
      Spec spec;
      try {
        const std::string text = ReadFileOrThrow((fs::path(dir) / "campaign.textproto").string());
        TextFormat::Parser parser;
        parser.AllowUnknownField(true);
        if (parser.ParseFromString(text, &spec)) input.title = spec.name();
      } catch (const ConfigError&) {
      }
    }
    std::vector<fs::path> run_dirs;
    for (const auto& entry : fs::directory_iterator(runs_dir, ec)) {
      if (entry.is_directory()) run_dirs.push_back(entry.path());
    }
    std::sort(run_dirs.begin(), run_dirs.end());
    for (const fs::path& run_dir : run_dirs) {
      const std::string id = run_dir.filename().string();
      const fs::path pb = run_dir / "run.pb";
      if (!IsFile(pb)) {
        ++input.incomplete;
        continue;
      }
      RunRecord rec;
      try {
        rec = ReadRunRecord(pb.string());
      } catch (const std::exception& e) {
        ++input.unreadable;
        input.notes.push_back("cannot read " + pb.string() + ": " + e.what());
        continue;
      }
      RunMetrics m = AnalyseRun(rec, input.window);
      if (!m.complete) {
        ++input.incomplete;
        continue;
      }
      if (!seen.insert(id).second) {
        ++input.duplicates;
        input.notes.push_back("run " + id + " is in more than one folder; the first is used");
        continue;
      }
      if (m.cycles < m.cycles_requested) ++input.stopped_by_time;
      input.runs.push_back({id, run_dir.string(), std::move(m)});
    }
  }
  std::sort(input.runs.begin(), input.runs.end(),
            [](const ReportRun& a, const ReportRun& b) { return a.id < b.id; });
  return input;
}

std::string ReportMarkdown(const ReportInput& input, const std::vector<std::string>& plots,
                           const std::string& plot_error) {
  const Axes ax = MakeAxes(input);
  const int w = input.window;
  std::ostringstream md;
  md << "# Campaign report" << (input.title.empty() ? "" : ": " + input.title) << "\n\n";
  md << "Sources: ";
  for (size_t i = 0; i < input.sources.size(); ++i)
    md << (i ? ", " : "") << "`" << input.sources[i] << "`";
  md << ".\n\n";
  md << "Runs: " << input.runs.size() << " complete";
  md << "; " << input.incomplete << " incomplete or not started (left out)";
  if (input.unreadable > 0) md << "; " << input.unreadable << " unreadable";
  if (input.duplicates > 0) md << "; " << input.duplicates << " duplicates";
  if (input.stopped_by_time > 0) {
    md << "; " << input.stopped_by_time
       << " of the complete runs were ended by max_sim_time_s before all their cycles (their "
          "completed cycles are used)";
  }
  md << ".\n\n";
  for (const std::string& note : input.notes) md << "- " << note << "\n";
  if (!input.notes.empty()) md << "\n";
  md << "Measures (see `core/metrics.h`): w = " << w
     << " Rw. The solution of a run is taken over its last w cycles (a robot keeps a colour it "
        "retrieved in at least 20 % of them). *Early* and *late* are the means over the first "
        "and the last min(w, cycles / 2) cycles. Rw time: simulated seconds between two Rw. "
        "Space: the group's distance in a cycle divided by the closed tour through the targets "
        "in sequence order. S(w) (eq. 6): the share of the last w cycles whose retrievals all "
        "fit the run's final solution. D(k) (eqs. 7, 8 as printed): 1 - sum_i (q_i / R)^2, q_i "
        "the share of robot i's vision neurons with g_a V_th >= I_ina; it starts at 1 - 1/R. "
        "Caste D: Simpson's diversity of the robots' sets of active neurons (0 while all robots "
        "are alike). Rise time: cycles until a series first reaches 90 % of its range. Runs "
        "shorter than w use their length as the window. Mean ± SEM over runs.\n\n";
  if (!plot_error.empty()) {
    md << "**Plots missing**: " << plot_error << "\n\n";
  }
  auto image = [&](const std::string& file, const std::string& caption) {
    if (std::find(plots.begin(), plots.end(), file) != plots.end()) {
      md << "![" << caption << "](" << file << ")\n\n";
    } else {
      md << "*Plot " << file << " missing" << (plot_error.empty() ? "" : " (see above)")
         << ".*\n\n";
    }
  };

  // Tables 1-3.
  md << "## Tables 1-3 like: emerging solutions, Rw time and space per arena\n\n";
  for (double alpha : ax.alphas) {
    for (size_t ci = 0; ci < ax.classes.size(); ++ci) {
      const std::string& cls = ax.classes[ci];
      md << "### Table " << (ci < 3 ? std::to_string(ci + 1) : "3+") << " like: " << ClassLabel(cls)
         << " arenas, " << MemoryLabel(alpha) << "\n\n";
      std::vector<std::string> arenas;
      for (const std::string& a : ax.arenas) {
        if (ax.arena_class.at(a) == cls) arenas.push_back(a);
      }
      if (arenas.empty()) {
        Table t({"Arena class", ClassLabel(cls)});
        t.Row({"Runs", kNoRuns});
        md << t.str();
        continue;
      }
      std::vector<std::string> header = {"Arena"};
      for (const std::string& a : arenas) header.push_back(a);
      Table t(header);
      std::vector<std::string> dist = {"Target distances (m)"};
      for (const std::string& a : arenas) {
        const auto any = Select(input, [&](const RunMetrics& m) { return m.arena == a; });
        dist.push_back(any.empty() || any[0]->target_distances.empty() ? kNoRuns
                                                                       : any[0]->target_distances);
      }
      t.Row(dist);
      for (int robots : ax.robots) {
        std::vector<std::string> count = {"**" + std::to_string(robots) + " robots**: runs"};
        std::vector<std::string> sol = {"Solutions (" + std::to_string(robots) + " robots)"};
        std::vector<std::string> rw = {"Rw time (s), early → late (" + std::to_string(robots) +
                                       " robots)"};
        std::vector<std::string> space = {"Space, early → late (" + std::to_string(robots) +
                                          " robots)"};
        for (const std::string& a : arenas) {
          const auto runs = Select(input, [&](const RunMetrics& m) {
            return m.arena == a && m.robots == robots && m.alpha == alpha;
          });
          count.push_back(runs.empty() ? kNoRuns : std::to_string(runs.size()));
          sol.push_back(SolutionsCell(runs));
          rw.push_back(EarlyLate(Values(runs, [](const RunMetrics& m) { return m.rw_time_first; }),
                                 Values(runs, [](const RunMetrics& m) { return m.rw_time_last; }),
                                 1));
          space.push_back(EarlyLate(Values(runs, [](const RunMetrics& m) { return m.space_first; }),
                                    Values(runs, [](const RunMetrics& m) { return m.space_last; }),
                                    2));
        }
        t.Row(count);
        t.Row(sol);
        t.Row(rw);
        t.Row(space);
      }
      md << t.str();
    }
  }

  // Fig. 3.
  md << "## Fig. 3 like: improvement through learning\n\n"
        "Improvement = (early - late) / early, per run, then mean ± SEM over the runs. Space per "
        "robot = space / robots.\n\n";
  {
    Table t({"Arena class", "Robots", "Memory", "Runs", "Space per robot, early → late",
             "Space improvement (%)", "Rw time (s), early → late", "Rw time improvement (%)"});
    for (const std::string& cls : ax.classes) {
      for (int robots : ax.robots) {
        for (double alpha : ax.alphas) {
          const auto runs = Select(input, [&](const RunMetrics& m) {
            return m.arena_class == cls && m.robots == robots && m.alpha == alpha;
          });
          auto per_robot = [](double v, const RunMetrics& m) { return v / std::max(1, m.robots); };
          t.Row({ClassLabel(cls), std::to_string(robots), MemoryLabel(alpha),
                 runs.empty() ? kNoRuns : std::to_string(runs.size()),
                 EarlyLate(
                     Values(runs, [&](const RunMetrics& m) { return per_robot(m.space_first, m); }),
                     Values(runs, [&](const RunMetrics& m) { return per_robot(m.space_last, m); }),
                     3),
                 MeanSem(Values(runs,
                                [](const RunMetrics& m) {
                                  return Improvement(m.space_first, m.space_last);
                                }),
                         1),
                 EarlyLate(Values(runs, [](const RunMetrics& m) { return m.rw_time_first; }),
                           Values(runs, [](const RunMetrics& m) { return m.rw_time_last; }), 1),
                 MeanSem(Values(runs,
                                [](const RunMetrics& m) {
                                  return Improvement(m.rw_time_first, m.rw_time_last);
                                }),
                         1)});
        }
      }
    }
    md << t.str();
  }
  image("fig3_improvement.png", "Fig. 3 like: improvement of space per robot and Rw time");

  // Table 4.
  md << "## Table 4 like: specialisation index S(w), w = " << w << "\n\n"
     << "Rows: the Rw at the end of the window. Cells: mean ± SEM (n = runs).\n\n";
  const std::vector<int> s_rows = SpecialisationRows(input);
  for (double alpha : ax.alphas) {
    md << "### S(w), " << MemoryLabel(alpha) << "\n\n";
    std::vector<std::string> header = {"Window end (Rw)"};
    for (const std::string& cls : ax.classes) {
      for (int robots : ax.robots)
        header.push_back(ClassLabel(cls) + ", " + std::to_string(robots) + " robots");
    }
    Table t(header);
    if (s_rows.empty()) {
      std::vector<std::string> row = {"any"};
      for (size_t i = 1; i < header.size(); ++i) row.push_back(kNoRuns);
      t.Row(row);
    }
    for (int end : s_rows) {
      std::vector<std::string> row = {std::to_string(end)};
      for (const std::string& cls : ax.classes) {
        for (int robots : ax.robots) {
          const auto runs = Select(input, [&](const RunMetrics& m) {
            return m.arena_class == cls && m.robots == robots && m.alpha == alpha;
          });
          row.push_back(MeanSemN(
              Values(runs, [&](const RunMetrics& m) { return SpecialisationAt(m, end); }), 2));
        }
      }
      t.Row(row);
    }
    md << t.str();
  }
  image("table4_specialisation.png", "Table 4 like: S(w) against Rw windows");

  // Table 5.
  const std::vector<int> ks = DiversitySamples(input);
  md << "## Table 5 like: diversity D(k), STM alone against STM + LTM\n\n"
     << "D(k) (eq. 7 as printed) after k Rw, mean ± SEM over the runs; rise time of D in "
        "cycles.\n\n";
  {
    std::vector<std::string> header = {"Arena", "Robots", "Memory", "Runs"};
    for (int k : ks) header.push_back("D(" + std::to_string(k) + ")");
    header.push_back("Rise time of D (cycles)");
    Table t(header);
    const std::vector<std::string> arenas =
        ax.arenas.empty() ? std::vector<std::string>{"any"} : ax.arenas;
    for (const std::string& arena : arenas) {
      for (int robots : ax.robots) {
        for (double alpha : ax.memories) {
          const auto runs = Select(input, [&](const RunMetrics& m) {
            return m.arena == arena && m.robots == robots && m.alpha == alpha;
          });
          std::vector<std::string> row = {arena, std::to_string(robots), MemoryLabel(alpha),
                                          runs.empty() ? kNoRuns : std::to_string(runs.size())};
          for (int k : ks) {
            row.push_back(MeanSem(
                Values(runs, [&](const RunMetrics& m) { return DiversityAt(m.diversity, k); }), 3));
          }
          row.push_back(RiseCell(runs, false));
          t.Row(row);
        }
      }
    }
    md << t.str();
    md << "Second view: Simpson's diversity of the robots' sets of active vision neurons (caste "
          "D), and Balch's simple social entropy H (bits) of the final solution and of the "
          "final sets of active neurons.\n\n";
    Table v({"Arena", "Robots", "Memory", "Runs", "Caste D, start → end",
             "Rise time of caste D (cycles)", "H of the solution", "H of the active sets"});
    for (const std::string& arena : arenas) {
      for (int robots : ax.robots) {
        for (double alpha : ax.memories) {
          const auto runs = Select(input, [&](const RunMetrics& m) {
            return m.arena == arena && m.robots == robots && m.alpha == alpha;
          });
          v.Row({arena, std::to_string(robots), MemoryLabel(alpha),
                 runs.empty() ? kNoRuns : std::to_string(runs.size()),
                 EarlyLate(
                     Values(runs, [](const RunMetrics& m) { return m.caste_diversity.front(); }),
                     Values(runs, [](const RunMetrics& m) { return m.caste_diversity.back(); }), 3),
                 RiseCell(runs, true),
                 MeanSem(Values(runs, [](const RunMetrics& m) { return m.solution_entropy; }), 3),
                 MeanSem(Values(runs, [](const RunMetrics& m) { return m.learned_entropy; }), 3)});
        }
      }
    }
    md << v.str();
  }
  image("table5_diversity.png", "Table 5 like: D(k) with STM alone and with STM + LTM");

  // Fig. 4.
  md << "## Fig. 4 like: rise time of D, STM alone against STM + LTM\n\n";
  {
    Table t({"Robots", "Memory", "Runs", "Runs where D rose", "Median (cycles)", "25th pct",
             "75th pct", "Min", "Max", "Mean ± SEM"});
    for (int robots : ax.robots) {
      for (double alpha : ax.memories) {
        const auto runs = Select(
            input, [&](const RunMetrics& m) { return m.robots == robots && m.alpha == alpha; });
        std::vector<double> rises;
        for (const RunMetrics* m : runs) {
          if (m->diversity_rise >= 0) rises.push_back(m->diversity_rise);
        }
        const Stat s = Describe(rises);
        const std::string none = runs.empty() ? kNoRuns : "n/a (D never rose)";
        auto cell = [&](double v) { return s.n == 0 ? none : Num(v, 1); };
        t.Row({std::to_string(robots), MemoryLabel(alpha),
               runs.empty() ? kNoRuns : std::to_string(runs.size()),
               runs.empty() ? kNoRuns : std::to_string(rises.size()), cell(s.median), cell(s.q1),
               cell(s.q3), cell(s.min), cell(s.max), s.n == 0 ? none : MeanSem(rises, 1)});
      }
    }
    md << t.str();
  }
  image("fig4_rise_time.png", "Fig. 4 like: box plots of the rise time of D");

  // Every run.
  md << "## All runs\n\n";
  {
    Table t({"Run", "Cycles", "Solution", "S(w) at the end", "Rise time of D",
             "Rw time (s), early → late", "Space, early → late"});
    if (input.runs.empty()) t.Row({kNoRuns, kNoRuns, kNoRuns, kNoRuns, kNoRuns, kNoRuns, kNoRuns});
    for (const ReportRun& r : input.runs) {
      const RunMetrics& m = r.metrics;
      t.Row(
          {r.id, std::to_string(m.cycles),
           m.solution_string.empty() ? "(no robot kept a target)" : "`" + m.solution_string + "`",
           m.specialisation.empty() ? "n/a (fewer cycles than w)" : Num(m.specialisation.back(), 2),
           m.diversity_rise >= 0 ? std::to_string(m.diversity_rise) : "n/a (never rose)",
           Num(m.rw_time_first, 1) + " → " + Num(m.rw_time_last, 1),
           Num(m.space_first, 2) + " → " + Num(m.space_last, 2)});
    }
    md << t.str();
  }
  return md.str();
}

std::string ReportJson(const ReportInput& input) {
  const Axes ax = MakeAxes(input);
  std::ostringstream js;
  js << "{\n  \"format\": \"bioforage-report-data/1\",\n";
  js << "  \"title\": " << JsonStr(input.title) << ",\n";
  js << "  \"window\": " << input.window << ",\n";
  js << "  \"classes\": " << JsonArray(ax.classes, JsonStr) << ",\n";
  js << "  \"robots\": " << JsonArray(ax.robots, [](int r) { return std::to_string(r); }) << ",\n";
  js << "  \"alphas\": " << JsonNums(ax.alphas) << ",\n";
  js << "  \"memories\": " << JsonNums(ax.memories) << ",\n";
  js << "  \"groups\": [";
  bool first = true;
  std::vector<double> all_alphas = ax.alphas;
  for (double m : ax.memories) {
    if (std::find(all_alphas.begin(), all_alphas.end(), m) == all_alphas.end())
      all_alphas.push_back(m);
  }
  for (const std::string& cls : ax.classes) {
    for (int robots : ax.robots) {
      for (double alpha : all_alphas) {
        const auto runs = Select(input, [&](const RunMetrics& m) {
          return m.arena_class == cls && m.robots == robots && m.alpha == alpha;
        });
        // Mean and SEM curves of S(w) by window end and of D(k) by k.
        int max_end = 0;
        int max_k = -1;
        for (const RunMetrics* m : runs) {
          if (!m->specialisation.empty()) {
            max_end = std::max(max_end, m->window + static_cast<int>(m->specialisation.size()) - 1);
          }
          max_k = std::max(max_k, static_cast<int>(m->diversity.size()) - 1);
        }
        std::vector<double> s_end, s_mean, s_sem, d_k, d_mean, d_sem, c_mean, c_sem;
        for (int e = 1; e <= max_end; ++e) {
          const Stat s =
              Describe(Values(runs, [&](const RunMetrics& m) { return SpecialisationAt(m, e); }));
          if (s.n == 0) continue;
          s_end.push_back(e);
          s_mean.push_back(s.mean);
          s_sem.push_back(std::isfinite(s.sem) ? s.sem : 0.0);
        }
        for (int k = 0; k <= max_k; ++k) {
          const Stat d = Describe(
              Values(runs, [&](const RunMetrics& m) { return DiversityAt(m.diversity, k); }));
          const Stat c = Describe(
              Values(runs, [&](const RunMetrics& m) { return DiversityAt(m.caste_diversity, k); }));
          if (d.n == 0) continue;
          d_k.push_back(k);
          d_mean.push_back(d.mean);
          d_sem.push_back(std::isfinite(d.sem) ? d.sem : 0.0);
          c_mean.push_back(c.mean);
          c_sem.push_back(std::isfinite(c.sem) ? c.sem : 0.0);
        }
        std::vector<double> space_imp, rw_imp, rise;
        for (const RunMetrics* m : runs) {
          space_imp.push_back(Improvement(m->space_first, m->space_last));
          rw_imp.push_back(Improvement(m->rw_time_first, m->rw_time_last));
          if (m->diversity_rise >= 0) rise.push_back(m->diversity_rise);
        }
        js << (first ? "\n" : ",\n");
        first = false;
        js << "    {\"arena_class\": " << JsonStr(cls) << ", \"robots\": " << robots
           << ", \"alpha\": " << JsonNum(alpha) << ", \"memory\": " << JsonStr(MemoryLabel(alpha))
           << ", \"runs\": " << runs.size() << ",\n"
           << "     \"space_improvement\": " << JsonNums(space_imp) << ",\n"
           << "     \"rw_improvement\": " << JsonNums(rw_imp) << ",\n"
           << "     \"s_end\": " << JsonNums(s_end) << ", \"s_mean\": " << JsonNums(s_mean)
           << ", \"s_sem\": " << JsonNums(s_sem) << ",\n"
           << "     \"d_k\": " << JsonNums(d_k) << ", \"d_mean\": " << JsonNums(d_mean)
           << ", \"d_sem\": " << JsonNums(d_sem) << ",\n"
           << "     \"caste_mean\": " << JsonNums(c_mean) << ", \"caste_sem\": " << JsonNums(c_sem)
           << ",\n"
           << "     \"rise\": " << JsonNums(rise) << "}";
      }
    }
  }
  js << "\n  ]\n}\n";
  return js.str();
}

namespace {

// Runs the plotting script; "" on success, else why it failed.
std::string RunPlots(const std::string& python, const std::string& script, const std::string& data,
                     const std::string& out_dir, const std::string& log_path) {
  if (!IsFile(script)) return "the plotting script " + script + " is missing";
  if (::access(python.c_str(), X_OK) != 0) {
    return "cannot run " + python + " (Debian's python3 with numpy and matplotlib is needed)";
  }
  const std::vector<std::string> args = {python, script, data, out_dir};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const char* log = log_path.c_str();
  const pid_t pid = fork();
  if (pid < 0) return "cannot fork to run " + python;
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, 0);
    const int out = ::open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) {
      dup2(out, 1);
      dup2(out, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) return "lost the plotting process";
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return python + " " + script + " took more than 10 minutes";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (ExitCode(status) != 0) {
    std::string tail;
    std::ifstream in(log_path);
    std::deque<std::string> lines;
    for (std::string l; std::getline(in, l);) {
      lines.push_back(l);
      if (lines.size() > 4) lines.pop_front();
    }
    for (const std::string& l : lines) tail += (tail.empty() ? "" : " / ") + l;
    return python + " " + script + " exited with " + std::to_string(ExitCode(status)) +
           (tail.empty() ? "" : ": " + tail) + " (log: " + log_path + ")";
  }
  return "";
}

void ReportUsage(FILE* out) {
  std::fprintf(out,
               "usage: bioforage report DIR [DIR2 ...] [--out OUTDIR] [--window W]\n"
               "  Reads the runs of one or more campaign folders (shards are merged) and writes\n"
               "  OUTDIR/report.md (default: the first DIR) with the paper's tables, and PNG\n"
               "  plots drawn by scripts/report_plots.py with /usr/bin/python3.\n"
               "  Exit: 0 done, 1 the plots could not be drawn (report.md says why), 2 bad "
               "input.\n");
}

}  // namespace

int ReportCommand(int argc, char** argv, const CommandEnv& env) {
  std::vector<std::string> dirs;
  std::string out_dir;
  std::string python = env.python;
  int window = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    try {
      auto value = [&](const char* flag) -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value");
        return argv[++i];
      };
      if (a == "-h" || a == "--help") {
        ReportUsage(stdout);
        return 0;
      } else if (a == "--out") {
        out_dir = value("--out");
      } else if (a == "--window") {
        const std::string v = value("--window");
        size_t used = 0;
        window = std::stoi(v, &used);
        if (used != v.size() || window < 1) throw std::invalid_argument("--window wants W >= 1");
      } else if (a == "--python") {
        python = value("--python");
      } else if (!a.empty() && a[0] == '-') {
        throw std::invalid_argument("unknown option " + a);
      } else {
        dirs.push_back(a);
      }
    } catch (const std::logic_error& e) {
      std::fprintf(stderr, "bioforage report: %s\n", e.what());
      ReportUsage(stderr);
      return kExitBadInput;
    }
  }
  if (dirs.empty()) {
    std::fprintf(stderr, "bioforage report: no campaign folder given\n");
    ReportUsage(stderr);
    return kExitBadInput;
  }
  if (out_dir.empty()) out_dir = dirs.front();
  ReportInput input;
  try {
    input = CollectRuns(dirs, window);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  const std::string data = (fs::path(out_dir) / "report_data.json").string();
  std::string plot_error;
  std::vector<std::string> plots;
  try {
    WriteFileAtomically(data, ReportJson(input));
    for (const std::string& f : PlotFiles()) fs::remove(fs::path(out_dir) / f, ec);
    plot_error =
        RunPlots(python, (fs::path(env.repo_root) / "scripts" / "report_plots.py").string(), data,
                 out_dir, (fs::path(out_dir) / "report_plots.log").string());
  } catch (const std::exception& e) {
    plot_error = e.what();
  }
  std::vector<std::string> missing;
  for (const std::string& f : PlotFiles()) {
    if (IsFile(fs::path(out_dir) / f)) {
      plots.push_back(f);
    } else {
      missing.push_back(f);
    }
  }
  if (plot_error.empty() && !missing.empty()) {
    plot_error = "the plotting script did not write";
    for (const std::string& f : missing) plot_error += " " + f;
  }
  const std::string report = (fs::path(out_dir) / "report.md").string();
  try {
    WriteFileAtomically(report, ReportMarkdown(input, plots, plot_error));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bioforage report: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "bioforage report: %zu runs (%d incomplete left out) -> %s\n",
               input.runs.size(), input.incomplete, report.c_str());
  if (!plot_error.empty()) {
    std::fprintf(stderr, "bioforage report: plots missing: %s\n", plot_error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace bioforage::campaign
