#include "app/campaign/spec.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "app/runs/format.h"
#include "app/runs/runs.h"
#include "core/colours.h"
#include "core/config.h"
#include "core/faults.h"
#include "core/util/text_proto.h"
#include "core/util/utf8.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using google::protobuf::FieldDescriptor;
using google::protobuf::TextFormat;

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

  // The line of field `nested` inside element `index` of the message field `field`; Line(field,
  // index) if it cannot be told.
  int NestedLine(const char* field, int index, const char* nested) const {
    const FieldDescriptor* f = Spec::descriptor()->FindFieldByName(field);
    const auto* tree =
        f != nullptr && tree_ != nullptr ? tree_->GetTreeForNested(f, index) : nullptr;
    const FieldDescriptor* n = f != nullptr && f->message_type() != nullptr
                                   ? f->message_type()->FindFieldByName(nested)
                                   : nullptr;
    const int line = tree != nullptr && n != nullptr ? tree->GetLocation(n, -1).line : -1;
    return line >= 0 ? line + 1 : Line(field, index);
  }

  [[noreturn]] void Fail(const char* field, int index, const std::string& message) const {
    throw ConfigError(file_, Line(field, index), message);
  }
  const std::string& file() const { return file_; }

 private:
  const TextFormat::ParseInfoTree* tree_;
  std::string file_;
  std::vector<std::string> lines_;
};

using Sequences = std::vector<std::vector<config::Colour>>;

struct ArenaEntry {
  std::string name;
  std::string file;
  config::Experiment config;
  int line = 0;
};

// Every set must name something: an empty one gives no run at all. Then the scalar fields.
void CheckSetsAndScalars(const Spec& spec, const SpecLocator& at) {
  const char* kEmpty = "; an empty set gives no run";
  if (spec.arena_size() == 0) {
    at.Fail("arena", 0, std::string("the spec lists no arena (e.g. arena: \"A1\")") + kEmpty);
  }
  if (spec.robots_size() == 0) {
    at.Fail("robots", 0, std::string("the spec lists no group size (e.g. robots: 4)") + kEmpty);
  }
  if (spec.sequence_size() == 0) {
    at.Fail(
        "sequence", 0,
        std::string("the spec lists no activation sequence (e.g. sequence: \"B-Y-R-V\")") + kEmpty);
  }
  if (spec.alpha_size() == 0) {
    at.Fail("alpha", 0, std::string("the spec lists no alpha (e.g. alpha: 1.0)") + kEmpty);
  }
  if (spec.seed_size() == 0) {
    at.Fail("seed", 0, std::string("the spec lists no seed (e.g. seed: 1)") + kEmpty);
  }
  if (spec.cycles() < 1) {
    at.Fail("cycles", 0, "cycles must be at least 1, got " + std::to_string(spec.cycles()));
  }
  if (spec.first_domain() < 0 || spec.first_domain() > kMaxDomain) {
    at.Fail("first_domain", 0,
            "first_domain must be in 0.." + std::to_string(kMaxDomain) + ", got " +
                std::to_string(spec.first_domain()));
  }
  if (!(spec.max_sim_time_s() >= 0)) at.Fail("max_sim_time_s", 0, "max_sim_time_s must be >= 0");
  if (!(spec.stall_time_s() >= 0)) at.Fail("stall_time_s", 0, "stall_time_s must be >= 0");
  if (spec.record_pose_every() < 0) {
    at.Fail("record_pose_every", 0, "record_pose_every must be >= 0 (0 keeps the arena's)");
  }
  if (!ValidUtf8(spec.name())) at.Fail("name", 0, "name is not valid UTF-8 text");
  if (spec.sequence_per_seed() && spec.seed_size() < spec.sequence_size()) {
    at.Fail("sequence_per_seed", 0,
            "sequence_per_seed pairs the i-th seed with sequence i mod " +
                std::to_string(spec.sequence_size()) + ", so it needs at least " +
                std::to_string(spec.sequence_size()) + " seeds, got " +
                std::to_string(spec.seed_size()));
  }
}

// Group sizes >= 1, alphas in [0, 1], seeds: none listed twice.
void CheckValues(const Spec& spec, const SpecLocator& at) {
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
  std::set<int> ltm_seen;
  const bool any_ltm =
      std::any_of(spec.alpha().begin(), spec.alpha().end(), [](double a) { return a < 1.0; });
  for (int i = 0; i < spec.ltm_mode_size(); ++i) {
    const std::string name = config::Brain::LtmMode_Name(spec.ltm_mode(i));
    if (!ltm_seen.insert(spec.ltm_mode(i)).second) {
      at.Fail("ltm_mode", i, "ltm_mode " + name + " is listed twice");
    }
    if (!any_ltm) {
      at.Fail("ltm_mode", i,
              "ltm_mode " + name + " is listed but no alpha is below 1, so no run uses the LTM");
    }
  }
  std::set<uint64_t> seeds_seen;
  for (int i = 0; i < spec.seed_size(); ++i) {
    if (!seeds_seen.insert(spec.seed(i)).second) {
      at.Fail("seed", i, "seed " + std::to_string(spec.seed(i)) + " is listed twice");
    }
  }
}

Sequences ParseSequences(const Spec& spec, const SpecLocator& at) {
  Sequences sequences;
  std::set<std::string> seen;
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
    if (!seen.insert(NormalisedSequence(seq)).second) {
      at.Fail("sequence", i, "sequence " + NormalisedSequence(seq) + " is listed twice");
    }
    sequences.push_back(seq);
  }
  return sequences;
}

ArenaEntry LoadArena(const Spec& spec, int i, const Sequences& sequences, const SpecLocator& at,
                     const std::string& spec_dir, const std::string& data_dir) {
  const std::string& entry = spec.arena(i);
  ArenaEntry arena;
  arena.line = at.Line("arena", i);
  arena.file = ResolveArena(entry, spec_dir, data_dir);
  if (arena.file.empty()) {
    std::string where = "in " + (spec_dir.empty() ? std::string(".") : spec_dir);
    if (!data_dir.empty()) where += " or in " + (fs::path(data_dir) / "arenas").string();
    throw ConfigError(
        at.file(), arena.line,
        "unknown arena \"" + entry + "\": no " + entry + " or " + entry + ".textproto " + where);
  }
  arena.config = LoadExperiment(arena.file);  // its errors name the arena file and line
  arena.name = arena.config.arena().name();
  if (arena.name.empty()) arena.name = fs::path(arena.file).stem().string();
  std::set<int> colours;
  for (const config::Target& t : arena.config.target()) colours.insert(t.colour());
  for (size_t s = 0; s < sequences.size(); ++s) {
    for (config::Colour c : sequences[s]) {
      if (colours.count(c)) continue;
      at.Fail("sequence", static_cast<int>(s),
              "sequence " + NormalisedSequence(sequences[s]) + " names " + Info(c).name + " (" +
                  Letter(c) + ") but arena " + arena.name + " (" + arena.file + ") has no " +
                  Info(c).name + " target");
    }
  }
  return arena;
}

// A name of a variant or fault: unique, and [A-Za-z0-9._]+ (it goes into run ids); an empty
// variant name is the plain run's. Fault schedules need a name; a fault without one is "none".
// A fault's `kill_agent: "ID@K"`, refused: `faults` is the one syntax (core/faults.h). The message
// names the line to write instead.
std::string KillAgentRefusal(const Fault& f) {
  std::string schedule = "kill agent-ID @cycle K";
  const std::string& text = f.kill_agent();
  if (text.rfind("random@", 0) == 0) {
    schedule = "kill agent-random @cycle " + text.substr(7);
  } else {
    try {
      schedule = faults::ParseKillAgent(text, "kill_agent").text;
    } catch (const faults::FaultSpecError&) {
    }
  }
  return "fault \"" + f.name() + "\": kill_agent \"" + text +
         "\" is no longer read; write faults: \"" + schedule + "\" (docs/faults.md)";
}

void CheckAxisNames(const Spec& spec, const SpecLocator& at) {
  auto good = [](const std::string& name) {
    return std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_';
    });
  };
  std::set<std::string> seen;
  for (int i = 0; i < spec.variant_size(); ++i) {
    const std::string& name = spec.variant(i).name();
    if (!good(name)) at.Fail("variant", i, "variant name \"" + name + "\" not [A-Za-z0-9._]*");
    if (!seen.insert(name).second) {
      at.Fail("variant", i, "variant \"" + name + "\" is listed twice");
    }
  }
  seen.clear();
  for (int i = 0; i < spec.controller_size(); ++i) {
    const std::string& name = spec.controller(i).name();
    if (name.empty() || !good(name)) {
      at.Fail("controller", i, "controller name \"" + name + "\" not [A-Za-z0-9._]+ (e.g. \"rt\")");
    }
    if (!seen.insert(name).second) {
      at.Fail("controller", i, "controller \"" + name + "\" is listed twice");
    }
    const bool program =
        spec.controller(i).controller().kind() == config::Controller::CONTROLLER_PROGRAM;
    if (program && spec.executor() == "inproc") {
      at.Fail("controller", i,
              "controller \"" + name + "\": executor \"inproc\" runs no program: use \"dds\"");
    }
  }
  seen.clear();
  for (int i = 0; i < spec.fault_size(); ++i) {
    const Fault& f = spec.fault(i);
    if (f.name().empty() || !good(f.name())) {
      at.Fail("fault", i, "fault name \"" + f.name() + "\" not [A-Za-z0-9._]+ (e.g. \"killY\")");
    }
    if (!seen.insert(f.name()).second) at.Fail("fault", i, "fault \"" + f.name() + "\" twice");
    if (f.has_kill_agent()) {
      throw ConfigError(at.file(), at.NestedLine("fault", i, "kill_agent"), KillAgentRefusal(f));
    }
  }
  if (spec.executor() != "dds" && spec.executor() != "inproc") {
    at.Fail("executor", 0,
            "executor must be \"dds\" or \"inproc\", got \"" + spec.executor() + "\"");
  }
  if (spec.executor() == "inproc" && spec.fault_size() > 0) {
    at.Fail("executor", 0,
            "executor \"inproc\" runs no processes, so a fault has none to kill: use \"dds\"");
  }
}

// The run's fault, its `faults` schedule checked as the launcher will (core/faults.h); throws
// ConfigError at the fault's line.
void CheckFault(const Fault& f, int index, const Run& run, const SpecLocator& at) {
  const std::string source = "fault \"" + f.name() + "\"";
  try {
    const std::vector<faults::Event> events = faults::ParseSchedule(f.faults(), source);
    faults::ValidateSchedule(events, run.experiment, source + " in run " + run.id);
  } catch (const faults::FaultSpecError& e) {
    throw ConfigError(at.file(), at.Line("fault", index), e.what());
  }
}

// The run's experiment: the arena config with the run's values and the spec's overrides.
config::Experiment RunExperiment(const Spec& spec, const ArenaEntry& arena, const Run& run,
                                 const Variant* variant, const ControllerChoice* controller) {
  config::Experiment e = arena.config;
  if (controller != nullptr) {  // the team's controllers replace the arena config's
    *e.mutable_controller() = controller->controller();
    *e.mutable_robot_controller() = controller->robot_controller();
  }
  if (variant != nullptr) {
    e.mutable_brain()->MergeFrom(variant->brain());
    e.mutable_retrieval()->MergeFrom(variant->retrieval());
    e.mutable_robot()->MergeFrom(variant->robot());
  }
  e.set_robots(run.robots);
  e.set_sequence(run.sequence);
  e.mutable_brain()->set_alpha(run.alpha);
  if (run.ltm_mode >= 0) {
    e.mutable_brain()->set_ltm_mode(static_cast<config::Brain::LtmMode>(run.ltm_mode));
  }
  e.set_seed(run.seed);
  e.set_cycles(run.cycles);
  if (spec.max_sim_time_s() > 0) e.set_max_sim_time_s(spec.max_sim_time_s());
  if (spec.stall_time_s() > 0) e.set_stall_time_s(spec.stall_time_s());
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
  return e;
}

// One value of the controller x variant x fault axes (nullptr: the axis is not used).
struct AxisValue {
  const Variant* variant = nullptr;
  const Fault* fault = nullptr;
  int fault_index = -1;
  const ControllerChoice* controller = nullptr;
};
std::vector<AxisValue> AxisValues(const Spec& spec) {
  std::vector<const Variant*> variants;
  for (const Variant& v : spec.variant()) variants.push_back(&v);
  if (variants.empty()) variants.push_back(nullptr);
  std::vector<const ControllerChoice*> controllers;
  for (const ControllerChoice& c : spec.controller()) controllers.push_back(&c);
  if (controllers.empty()) controllers.push_back(nullptr);
  std::vector<AxisValue> out;
  for (const ControllerChoice* c : controllers) {
    for (const Variant* v : variants) {
      for (int f = 0; f < spec.fault_size(); ++f) out.push_back({v, &spec.fault(f), f, c});
      if (spec.fault_size() == 0) out.push_back({v, nullptr, -1, c});
    }
  }
  return out;
}

// The LTM readings a run with `alpha` is made with: Spec.ltm_mode for alpha < 1 if listed, else
// the arena config's (-1).
std::vector<int> LtmModes(const Spec& spec, double alpha) {
  if (alpha >= 1.0 || spec.ltm_mode_size() == 0) return {-1};
  return {spec.ltm_mode().begin(), spec.ltm_mode().end()};
}

// The indices of one combination of the spec's axes.
struct Combination {
  int robots = 0;  // index into Spec.robots
  int alpha = 0;   // index into Spec.alpha
  int ltm_mode = -1;
  int seed = 0;  // index into Spec.seed
};

// The run of one combination of one arena, validated; its id must be new.
Run MakeRun(const ArenaEntry& arena, const std::vector<config::Colour>& sequence,
            const Combination& c, const AxisValue& axis, const SpecLocator& at, Campaign* campaign,
            std::set<std::string>* ids) {
  const Spec& spec = campaign->spec;
  Run run;
  run.index = campaign->runs.size();
  run.arena = arena.name;
  run.arena_class = arena.config.arena().arena_class();
  run.arena_file = arena.file;
  run.robots = spec.robots(c.robots);
  run.sequence = NormalisedSequence(sequence);
  run.alpha = spec.alpha(c.alpha);
  run.ltm_mode = c.ltm_mode;
  run.seed = spec.seed(c.seed);
  run.cycles = spec.cycles();
  run.variant = axis.variant ? axis.variant->name() : "";
  run.controller = axis.controller ? axis.controller->name() : "";
  run.fault_name = axis.fault ? axis.fault->name() : "";
  run.faults = axis.fault ? axis.fault->faults() : "";
  run.id =
      RunId(run.arena, run.robots, run.sequence, run.alpha, run.seed) + LtmSuffix(run.ltm_mode);
  if (!run.controller.empty()) run.id += "-" + run.controller;
  if (!run.variant.empty()) run.id += "-" + run.variant;
  if (!run.fault_name.empty()) run.id += "-" + run.fault_name;
  if (!ids->insert(run.id).second) {
    throw ConfigError(at.file(), arena.line, "two runs would share the id " + run.id);
  }
  run.experiment = RunExperiment(spec, arena, run, axis.variant, axis.controller);
  try {
    ValidateExperiment(run.experiment, run.id);
  } catch (const ConfigError& err) {
    throw ConfigError(at.file(), at.Line("robots", c.robots),
                      "run " + run.id + " (arena " + arena.file + "): " + err.message());
  }
  if (axis.fault) CheckFault(*axis.fault, axis.fault_index, run, at);
  return run;
}

// Whether the variant (nullptr: none) runs on this combination (Variant.only_*).
bool VariantCovers(const Variant* v, const std::string& arena, int robots, double alpha,
                   int ltm_mode) {
  if (v == nullptr) return true;
  auto listed = [](const auto& list, auto value) {
    return list.empty() || std::find(list.begin(), list.end(), value) != list.end();
  };
  return listed(v->only_arena(), arena) && listed(v->only_robots(), robots) &&
         listed(v->only_alpha(), alpha) &&
         (alpha >= 1.0 || ltm_mode < 0 || listed(v->only_ltm_mode(), ltm_mode));
}

// Each value a variant's only_* lists is one of the spec's (arena names as loaded).
void CheckVariantScopes(const Spec& spec, const std::set<std::string>& arenas,
                        const SpecLocator& at) {
  auto in = [](const auto& list, auto value) {
    return std::find(list.begin(), list.end(), value) != list.end();
  };
  for (int i = 0; i < spec.variant_size(); ++i) {
    const Variant& v = spec.variant(i);
    const std::string what = "variant \"" + v.name() + "\": ";
    for (const std::string& a : v.only_arena()) {
      if (!arenas.contains(a)) {
        at.Fail("variant", i, what + "only_arena \"" + a + "\" is no arena of the spec");
      }
    }
    for (const std::string& c : v.only_controller()) {
      if (std::none_of(spec.controller().begin(), spec.controller().end(),
                       [&](const ControllerChoice& x) { return x.name() == c; })) {
        at.Fail("variant", i, what + "only_controller \"" + c + "\" is no controller of the spec");
      }
    }
    for (int r : v.only_robots()) {
      if (!in(spec.robots(), r)) {
        at.Fail("variant", i, what + "only_robots " + std::to_string(r) + " is not in robots");
      }
    }
    for (double a : v.only_alpha()) {
      if (!in(spec.alpha(), a)) {
        at.Fail("variant", i, what + "only_alpha " + FormatAlpha(a) + " is not in alpha");
      }
    }
    for (int m : v.only_ltm_mode()) {
      if (!spec.ltm_mode().empty() && !in(spec.ltm_mode(), m)) {
        at.Fail("variant", i,
                what + "only_ltm_mode " +
                    config::Brain::LtmMode_Name(static_cast<config::Brain::LtmMode>(m)) +
                    " is not in ltm_mode");
      }
    }
  }
}

// Every combination of one arena, seed varying fastest.
void AddRuns(const ArenaEntry& arena, const Sequences& sequences, const SpecLocator& at,
             Campaign* campaign, std::set<std::string>* ids) {
  const Spec& spec = campaign->spec;
  Combination c;
  for (c.robots = 0; c.robots < spec.robots_size(); ++c.robots) {
    for (size_t s = 0; s < sequences.size(); ++s) {
      for (c.alpha = 0; c.alpha < spec.alpha_size(); ++c.alpha) {
        for (int ltm : LtmModes(spec, spec.alpha(c.alpha))) {
          c.ltm_mode = ltm;
          for (const AxisValue& axis : AxisValues(spec)) {
            if (!VariantCovers(axis.variant, arena.name, spec.robots(c.robots), spec.alpha(c.alpha),
                               ltm)) {
              continue;
            }
            if (axis.variant != nullptr && axis.controller != nullptr &&
                axis.variant->only_controller_size() > 0 &&
                std::find(axis.variant->only_controller().begin(),
                          axis.variant->only_controller().end(),
                          axis.controller->name()) == axis.variant->only_controller().end()) {
              continue;  // Variant.only_controller
            }
            for (c.seed = 0; c.seed < spec.seed_size(); ++c.seed) {
              // The paired design: seed i runs sequence i mod S only.
              if (spec.sequence_per_seed() && c.seed % sequences.size() != s) continue;
              campaign->runs.push_back(MakeRun(arena, sequences[s], c, axis, at, campaign, ids));
            }
          }
        }
      }
    }
  }
}

}  // namespace

std::string ResolveArena(const std::string& entry, const std::string& spec_dir,
                         const std::string& data_dir) {
  if (entry.empty()) return "";
  std::vector<fs::path> bases;
  const fs::path p(entry);
  if (p.is_absolute()) {
    bases.push_back(p);
  } else {
    bases.push_back(fs::path(spec_dir.empty() ? "." : spec_dir) / p);
    if (!data_dir.empty()) bases.push_back(fs::path(data_dir) / "arenas" / p);
  }
  for (const fs::path& base : bases) {
    if (IsFile(base)) return base.lexically_normal().string();
    fs::path with_ext = base;
    with_ext += ".textproto";
    if (IsFile(with_ext)) return with_ext.lexically_normal().string();
  }
  return "";
}

Campaign ParseCampaign(const std::string& text, const std::string& name,
                       const std::string& spec_dir, const std::string& data_dir) {
  Campaign campaign;
  campaign.spec_file = name;
  TextFormat::ParseInfoTree tree;
  ParseTextProto(text, name, &campaign.spec, &tree);
  const Spec& spec = campaign.spec;
  const SpecLocator at(&tree, name, text);
  CheckSetsAndScalars(spec, at);
  CheckValues(spec, at);
  CheckAxisNames(spec, at);
  const Sequences sequences = ParseSequences(spec, at);
  std::vector<ArenaEntry> arenas;
  std::set<std::string> arena_names;
  for (int i = 0; i < spec.arena_size(); ++i) {
    arenas.push_back(LoadArena(spec, i, sequences, at, spec_dir, data_dir));
    if (!arena_names.insert(arenas.back().name).second) {
      throw ConfigError(name, arenas.back().line, "two arenas are named " + arenas.back().name);
    }
  }
  CheckVariantScopes(spec, arena_names, at);
  std::set<std::string> ids;
  for (const ArenaEntry& arena : arenas) AddRuns(arena, sequences, at, &campaign, &ids);
  return campaign;
}

Campaign LoadCampaign(const std::string& path, const std::string& data_dir) {
  const std::string text = ReadFileOrThrow(path);
  return ParseCampaign(text, path, fs::path(path).parent_path().string(), data_dir);
}

void OverrideCycles(int cycles, Campaign* campaign) {
  for (Run& run : campaign->runs) {
    run.cycles = cycles;
    run.experiment.set_cycles(cycles);
  }
}

}  // namespace bioforage::campaign
