#include "app/report/analyse.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "app/runs/format.h"
#include "app/runs/records.h"
#include "app/runs/runs.h"
#include "core/config.h"
#include "core/controller_choice.h"
#include "core/proto/campaign.pb.h"

namespace bioforage::report {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kKnownClasses = {"asymmetric", "competitive", "symmetric"};

// The spec's name from DIR/campaign.textproto, "" if there is none.
std::string SpecTitle(const std::string& dir) {
  campaign::Spec spec;
  try {
    const std::string text = ReadFileOrThrow((fs::path(dir) / "campaign.textproto").string());
    google::protobuf::TextFormat::Parser parser;
    parser.AllowUnknownField(true);
    if (parser.ParseFromString(text, &spec)) return spec.name();
  } catch (const ConfigError&) {
  }
  return "";
}

// Field `key` of RUN_DIR/axes.json ("" without one); an unreadable file is a note.
std::string AxisOf(const fs::path& run_dir, const char* key, ReportInput* input) {
  const fs::path path = run_dir / "axes.json";
  if (!campaign::IsFile(path)) return "";
  try {
    return nlohmann::json::parse(ReadFileOrThrow(path.string())).value(key, "");
  } catch (const std::exception& e) {
    if (std::string(key) == "variant") {
      input->notes.push_back("cannot read " + path.string() + ": " + e.what());
    }
    return "";
  }
}

// With both, the runs of teams not all spiking go to other_controllers (analyse.h).
void SeparateControllers(ReportInput* input) {
  std::vector<ReportRun> spiking, other;
  for (ReportRun& r : input->runs) {
    (r.team.empty() || r.team == "spiking" ? spiking : other).push_back(std::move(r));
  }
  if (spiking.empty()) {
    input->runs = std::move(other);
    return;
  }
  input->runs = std::move(spiking);
  input->other_controllers = std::move(other);
}

// Adds the complete runs of one folder's runs/.
void CollectFolder(const fs::path& runs_dir, std::set<std::string>* seen, ReportInput* input) {
  std::error_code ec;
  std::vector<fs::path> run_dirs;
  for (const auto& entry : fs::directory_iterator(runs_dir, ec)) {
    if (entry.is_directory()) run_dirs.push_back(entry.path());
  }
  std::sort(run_dirs.begin(), run_dirs.end());
  for (const fs::path& run_dir : run_dirs) {
    const std::string id = run_dir.filename().string();
    const fs::path pb = run_dir / "run.pb";
    if (!campaign::IsFile(pb)) {
      ++input->incomplete;
      continue;
    }
    campaign::RunRecord rec;
    try {
      rec = campaign::ReadRunRecord(pb.string());
    } catch (const std::exception& e) {
      ++input->unreadable;
      input->notes.push_back("cannot read " + pb.string() + ": " + e.what());
      continue;
    }
    RunMetrics m = campaign::AnalyseRun(rec, input->window);
    if (!m.complete) {
      ++input->incomplete;
      continue;
    }
    if (!seen->insert(id).second) {
      ++input->duplicates;
      input->notes.push_back("run " + id + " is in more than one folder; the first is used");
      continue;
    }
    if (m.cycles < m.cycles_requested) ++input->stopped_by_time;
    std::optional<StallDiagnosis> stall;
    if (rec.end_status == metrics::RunStatus::kStalled) stall = DiagnoseStall(rec, m);
    input->runs.push_back({id, run_dir.string(), std::move(m), AxisOf(run_dir, "variant", input),
                           AxisOf(run_dir, "controller", input), TeamDescription(rec.config),
                           AxisOf(run_dir, "fault", input), std::move(stall)});
  }
}

}  // namespace

ReportInput CollectRuns(const std::vector<std::string>& dirs, int window) {
  ReportInput input;
  input.window = std::max(window, 1);
  std::set<std::string> seen;
  for (const std::string& dir : dirs) {
    const fs::path runs_dir = fs::path(dir) / "runs";
    std::error_code ec;
    if (!fs::is_directory(runs_dir, ec)) {
      throw ConfigError(dir, 0,
                        "not a campaign folder: it has no runs/ folder (one run's folder, with "
                        "run.pb, is reported on its own: bioforage report RUN_DIR)");
    }
    input.sources.push_back(dir);
    if (input.title.empty()) input.title = SpecTitle(dir);
    CollectFolder(runs_dir, &seen, &input);
  }
  std::sort(input.runs.begin(), input.runs.end(),
            [](const ReportRun& a, const ReportRun& b) { return a.id < b.id; });
  SeparateControllers(&input);
  return input;
}

Axes MakeAxes(const ReportInput& input) {
  Axes ax;
  ax.classes = kKnownClasses;
  std::set<int> robots;
  for (const ReportRun& r : input.runs) {
    const RunMetrics& m = r.metrics;
    if (std::find(ax.classes.begin(), ax.classes.end(), m.arena_class) == ax.classes.end()) {
      ax.classes.push_back(m.arena_class);
    }
    robots.insert(m.robots);
    const Memory mem = MemoryOf(m);
    if (std::find(ax.alphas.begin(), ax.alphas.end(), mem) == ax.alphas.end()) {
      ax.alphas.push_back(mem);
    }
    ax.arena_class.emplace(m.arena, m.arena_class);
  }
  ax.robots.assign(robots.begin(), robots.end());
  if (ax.robots.empty()) ax.robots = {3, 4};
  std::sort(ax.alphas.begin(), ax.alphas.end(), MemoryBefore);
  if (ax.alphas.empty()) ax.alphas = {Memory{}};
  ax.memories = {Memory{1.0, 0}, Memory{0.5, 0}};
  for (const Memory& a : ax.alphas) {
    if (std::find(ax.memories.begin(), ax.memories.end(), a) == ax.memories.end()) {
      ax.memories.push_back(a);
    }
  }
  std::sort(ax.memories.begin(), ax.memories.end(), MemoryBefore);
  for (const std::string& c : ax.classes) {
    for (const auto& [arena, cls] : ax.arena_class) {
      if (cls == c) ax.arenas.push_back(arena);
    }
  }
  return ax;
}

Memory MemoryOf(const RunMetrics& m) { return {m.alpha, m.alpha < 1.0 ? m.ltm_mode : 0}; }

bool MemoryBefore(const Memory& a, const Memory& b) {
  if (a.alpha != b.alpha) return a.alpha > b.alpha;
  return a.ltm_mode < b.ltm_mode;
}

std::string MemoryLabel(const Memory& memory) {
  if (memory.alpha >= 1.0 || memory.ltm_mode == config::Brain::LTM_LOSS_HISTORY) {
    return MemoryLabel(memory.alpha);
  }
  const std::string reading = LtmModeName(memory.ltm_mode);
  const std::string a = campaign::FormatAlpha(memory.alpha);
  if (memory.alpha == 0.0) return "LTM only, " + reading + " (alpha = 0)";
  return "STM + LTM " + reading + " (alpha = " + a + ")";
}

std::string LtmModeName(int ltm_mode) {
  if (!config::Brain::LtmMode_IsValid(ltm_mode)) return "mode " + std::to_string(ltm_mode);
  std::string name = config::Brain::LtmMode_Name(static_cast<config::Brain::LtmMode>(ltm_mode));
  if (name.rfind("LTM_", 0) == 0) name = name.substr(4);
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return name;
}

std::string MemoryLabel(double alpha) {
  if (alpha == 1.0) return "STM (alpha = 1)";
  if (alpha == 0.0) return "LTM only (alpha = 0)";
  return "STM + LTM (alpha = " + campaign::FormatAlpha(alpha) + ")";
}

std::string ClassLabel(const std::string& c) { return c.empty() ? "unclassified" : c; }

double SpecialisationAt(const RunMetrics& m, int end) {
  const int j = end - m.window;
  if (j < 0 || j >= static_cast<int>(m.specialisation.size())) return std::nan("");
  return m.specialisation[static_cast<size_t>(j)];
}

double RetrievalSpecialisationAt(const RunMetrics& m, int end) {
  const int j = end - m.window;
  if (j < 0 || j >= static_cast<int>(m.specialisation_retrievals.size())) return std::nan("");
  return m.specialisation_retrievals[static_cast<size_t>(j)];
}

double DiversityAt(const std::vector<double>& d, int k) {
  if (k < 0 || k >= static_cast<int>(d.size())) return std::nan("");
  return d[static_cast<size_t>(k)];
}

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

}  // namespace bioforage::report
