#include "app/report/run_report.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "app/report/analyse.h"
#include "app/report/html.h"
#include "app/report/markdown.h"
#include "app/report/run_charts.h"
#include "app/report/stall_diagnosis.h"
#include "app/report/stats.h"
#include "app/runs/format.h"
#include "app/runs/measures.h"
#include "app/runs/records.h"
#include "core/colours.h"
#include "core/config.h"
#include "core/util/atomic_file.h"
#include "viz/record_frames.h"

namespace bioforage::report {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using campaign::Num;

// One run: its record, its measures, and its summary.json (null if unreadable).
struct RunInput {
  std::string dir;
  campaign::RunRecord record;
  campaign::RunMetrics metrics;
  std::vector<std::vector<int>> colours;  // per robot: the colour of each threshold
  metrics::Thresholds final_thresholds;   // per robot: the last received, else the initial ones
  Json summary;
};

RunInput LoadRun(const std::string& dir) {
  RunInput in;
  in.dir = dir;
  in.record = campaign::ReadRunRecord((fs::path(dir) / "run.pb").string());
  if (!in.record.has_header) throw std::runtime_error(dir + "/run.pb has no header");
  in.metrics = campaign::AnalyseRun(in.record);
  const config::Experiment& c = in.record.config;
  std::vector<int> arena_colours;
  for (const config::Target& t : c.target()) arena_colours.push_back(t.colour());
  const size_t robots = static_cast<size_t>(std::max(c.robots(), 0));
  in.colours.assign(robots, arena_colours);
  in.final_thresholds.resize(robots);
  for (size_t r = 0; r < robots; ++r) {
    if (r < in.record.telemetry_colours.size() && !in.record.telemetry_colours[r].empty()) {
      in.colours[r] = in.record.telemetry_colours[r];
    }
    in.final_thresholds[r].assign(in.colours[r].size(),
                                  static_cast<float>(c.brain().vth_initial()));
    for (const metrics::Thresholds& k : in.record.telemetry) {
      if (r < k.size() && !k[r].empty()) in.final_thresholds[r] = k[r];
    }
  }
  try {
    in.summary = Json::parse(ReadFileOrThrow((fs::path(dir) / "summary.json").string()));
  } catch (const std::exception& e) {
    spdlog::debug("{}/summary.json not read: {}", dir, e.what());
  }
  return in;
}

std::string Letters(const std::vector<int>& colours) {
  std::string s;
  for (int c : colours) s += Letter(c);
  return s;
}

// run_data.json (format bioforage-run-data/1): what the run's charts draw (run_charts.h).
// thresholds[robot][j][k] is g_a V_th of colour colours[robot][j] after Rw k (k = 0: the start),
// null for a cycle without telemetry from that robot.
std::string RunJson(const RunInput& in) {
  const config::Experiment& c = in.record.config;
  const campaign::RunMetrics& m = in.metrics;
  Json js;
  js["format"] = "bioforage-run-data/1";
  js["title"] = fs::path(in.dir).filename().string();
  js["robots"] = m.robots;
  js["i_ina"] = c.brain().i_ina();
  js["solution"] = m.solution_string;
  Json cycles = Json::array(), rw = Json::array(), space = Json::array();
  for (const metrics::CycleRecord& cy : in.record.cycles) {
    cycles.push_back(cy.cycle);
    rw.push_back(cy.rw_time_s);
    space.push_back(cy.space);
  }
  js["cycle"] = cycles;
  js["rw_time_s"] = rw;
  js["space"] = space;
  js["early_window"] = m.early_window;
  Json robots = Json::array();
  for (size_t r = 0; r < in.colours.size(); ++r) {
    Json series = Json::array();
    for (size_t j = 0; j < in.colours[r].size(); ++j) {
      Json s = Json::array({c.brain().vth_initial()});
      for (const metrics::Thresholds& k : in.record.telemetry) {
        if (r < k.size() && j < k[r].size()) {
          s.push_back(k[r][j]);
        } else {
          s.push_back(nullptr);
        }
      }
      series.push_back(s);
    }
    robots.push_back({{"id", r}, {"colours", Letters(in.colours[r])}, {"thresholds", series}});
  }
  js["robot"] = robots;
  return js.dump(1) + "\n";
}

// The sentence on emergence from summary.json's "emergence" (written by `bioforage run`), "" if
// it has none.
std::string Emergence(const Json& summary) {
  if (!summary.is_object() || !summary.contains("emergence")) return "";
  const Json& e = summary["emergence"];
  if (e.is_number_integer()) return "The solution emerged at cycle " + e.dump() + ".";
  if (!e.is_object()) return "";
  if (e.contains("cycle") && e["cycle"].is_number_integer()) {
    std::string s = "The solution";
    if (e.contains("solution") && e["solution"].is_string()) {
      s += " **" + e["solution"].get<std::string>() + "**";
    }
    s += " emerged at cycle " + e["cycle"].dump();
    for (const char* key : {"stable_window", "window"}) {
      if (e.contains(key) && e[key].is_number_integer()) {
        s += " (stable for " + e[key].dump() + " cycles after it)";
        break;
      }
    }
    return s + ".";
  }
  std::string s = "Emergence:";
  for (const auto& [key, value] : e.items()) {
    s += " " + key + " = " + (value.is_string() ? value.get<std::string>() : value.dump()) + ";";
  }
  s.back() = '.';
  return s;
}

void ThresholdTable(const RunInput& in, std::ostringstream* md) {
  const double i_ina = in.record.config.brain().i_ina();
  const metrics::Solution active = metrics::ActiveSets(in.colours, in.final_thresholds, i_ina);
  std::vector<int> all;
  for (const config::Target& t : in.record.config.target()) all.push_back(t.colour());
  std::vector<std::string> header = {"Robot"};
  for (int c : all) header.push_back(std::string(1, Letter(c)));
  header.push_back("Attracted by");
  header.push_back("Ignores");
  header.push_back("Retrieves (solution)");
  MarkdownTable t(header, "n/a");
  for (size_t r = 0; r < in.colours.size(); ++r) {
    std::vector<std::string> row = {"R" + std::to_string(r)};
    std::string attracted, ignored;
    for (int c : all) {
      std::string cell = "–";
      for (size_t j = 0; j < in.colours[r].size(); ++j) {
        if (in.colours[r][j] == c && j < in.final_thresholds[r].size()) {
          cell = Num(in.final_thresholds[r][j], 1);
        }
      }
      row.push_back(cell);
      (active[r].count(c) ? attracted : ignored) += Letter(c);
    }
    std::string takes;
    if (r < in.metrics.solution.size()) {
      for (int c : in.metrics.solution[r]) takes += Letter(c);
    }
    row.push_back(attracted.empty() ? "none" : attracted);
    row.push_back(ignored.empty() ? "none" : ignored);
    row.push_back(takes.empty() ? "none" : takes);
    t.Row(row);
  }
  *md << "## Thresholds\n\nEach robot's final g_a V_th per colour (its last telemetry). A colour "
         "whose threshold is at least I_ina = "
      << Num(i_ina, 1)
      << " still drives its vision neuron: the robot is attracted by it; below I_ina the neuron "
         "is silent and the robot ignores that colour.\n\n"
      << t.str();
}

void RwTable(const RunInput& in, std::ostringstream* md) {
  const campaign::RunMetrics& m = in.metrics;
  const double robots = std::max(m.robots, 1);
  MarkdownTable t({"Measure", "Early (first " + std::to_string(m.early_window) + " cycles)",
                   "Late (last " + std::to_string(m.early_window) + " cycles)", "Improvement (%)"},
                  "n/a");
  auto row = [&](const std::string& name, double first, double last, int precision) {
    t.Row({name, Num(first, precision), Num(last, precision), Num(Improvement(first, last), 1)});
  };
  row("Rw time (s)", m.rw_time_first, m.rw_time_last, 1);
  row("Space (group distance / tour)", m.space_first, m.space_last, 2);
  row("Space per robot", m.space_first / robots, m.space_last / robots, 2);
  *md << "## Rw time and space\n\nRw time: simulated seconds between two Rw. Space: the group's "
         "distance in a cycle divided by the closed tour through the targets in sequence order. "
         "Improvement = (early - late) / early.\n\n"
      << t.str();
}

std::string RunMarkdown(const RunInput& in, const std::vector<std::string>& pictures,
                        const std::string& plot_error) {
  const campaign::RunMetrics& m = in.metrics;
  const config::Experiment& c = in.record.config;
  auto has = [&](const std::string& f) {
    return std::find(pictures.begin(), pictures.end(), f) != pictures.end();
  };
  auto image = [&](const std::string& file, const std::string& caption) {
    return has(file)
               ? "![" + caption + "](" + file + ")\n\n"
               : "*" + file + " missing" + (plot_error.empty() ? "" : " (see above)") + ".*\n\n";
  };
  std::ostringstream md;
  md << "# Run report: " << fs::path(in.dir).filename().string() << "\n\n";
  md << "Arena " << m.arena << " (" << ClassLabel(m.arena_class) << "), " << m.robots
     << " robots, sequence " << m.sequence << ", alpha = " << Num(m.alpha, 2) << ", seed " << m.seed
     << ": " << m.cycles << " of " << m.cycles_requested << " Rw cycles"
     << (m.complete ? "" : " (incomplete)") << ". I_ina = " << Num(c.brain().i_ina(), 1) << ".\n\n";
  if (!plot_error.empty()) md << "**Pictures missing**: " << plot_error << "\n\n";
  md << "## Solution\n\n";
  if (m.cycles == 0) {
    md << "No Rw cycle was completed: no solution yet.\n\n";
  } else {
    md << "**" << (m.solution_string.empty() ? "no robot kept a target" : m.solution_string)
       << "** over the last " << m.window << " cycles (a robot keeps a colour it retrieved in at "
       << "least 20 % of them)";
    if (!m.specialisation.empty()) {
      md << "; specialisation S(w) of the " << m.window
         << " cycles before them = " << Num(m.specialisation.back(), 2) << " by whole cycles, "
         << Num(m.specialisation_retrievals.back(), 2) << " by single retrievals";
    }
    md << ".\n\n";
  }
  if (const std::string e = Emergence(in.summary); !e.empty()) md << e << "\n\n";
  if (in.record.end_status == metrics::RunStatus::kStalled) {
    md << "## Stalled\n\nThe stall detector ended the run (no Rw for " << Num(c.stall_time_s(), 0)
       << " s). What its record shows (app/report/stall_diagnosis.h): "
       << report::DiagnoseStall(in.record, m).text << ".\n\n";
  }
  ThresholdTable(in, &md);
  md << image("thresholds.png", "Each robot's g_a V_th per colour against the Rw cycle");
  RwTable(in, &md);
  md << image("rw_time.png", "Rw time and the group's space per cycle");
  md << "## The arena at the end\n\n"
     << image("topdown.png", "The last cycle top-down, with each robot's trail");
  md << "Files: `run.pb` (the record), `summary.json`, `events.csv`, `run_data.json` (the plotted "
        "data), `report.html` (this page, self-contained).\n";
  return md.str();
}

// topdown.png: the last cycle with its trails, as `bioforage render --cycle LAST` draws it.
std::string WriteTopDown(const std::string& run_dir, const std::string& path) {
  const std::string record = (fs::path(run_dir) / "run.pb").string();
  const viz::Cycles cycles = viz::CountRecordCycles(record);
  const int k = std::max(cycles.complete, 1);
  const viz::DrawnRecord rec = viz::LoadDrawnRecord(record, viz::CycleRange{k, k});
  const cv::Mat img = viz::DrawCycleEnd(rec, cycles, k);
  if (img.empty()) return "the record has no poses to draw";
  if (!cv::imwrite(path, img)) return "cannot write " + path;
  return "";
}

}  // namespace

bool IsRunFolder(const std::string& dir) {
  std::error_code ec;
  return campaign::IsFile(fs::path(dir) / "run.pb") &&
         !fs::is_directory(fs::path(dir) / "runs", ec);
}

std::vector<std::string> WriteRunReport(const std::string& run_dir, std::string* error,
                                        const std::string& out_dir) {
  const RunInput in = LoadRun(run_dir);
  const fs::path out = out_dir.empty() ? fs::path(run_dir) : fs::path(out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  std::vector<std::string> errors;
  std::vector<std::string> pictures;
  const std::string data = (out / "run_data.json").string();
  try {
    const std::string json = RunJson(in);
    WriteFileAtomically(data, json);
    for (const std::string& f : RunChartFiles()) fs::remove(out / f, ec);
    const std::string why = WriteRunCharts(json, out.string());
    if (!why.empty()) errors.push_back(why);
    for (const std::string& f : RunChartFiles()) {
      if (campaign::IsFile(out / f)) pictures.push_back(f);
    }
  } catch (const std::exception& e) {
    errors.push_back(e.what());
  }
  try {
    fs::remove(out / "topdown.png", ec);
    const std::string why = WriteTopDown(run_dir, (out / "topdown.png").string());
    (why.empty() ? pictures : errors).push_back(why.empty() ? "topdown.png" : why);
  } catch (const std::exception& e) {
    errors.push_back(std::string("topdown.png: ") + e.what());
  }
  std::string plot_error;
  for (const std::string& e : errors) plot_error += (plot_error.empty() ? "" : "; ") + e;
  std::vector<std::string> written = {data};
  for (const std::string& f : pictures) written.push_back((out / f).string());
  try {
    const std::string md = RunMarkdown(in, pictures, plot_error);
    WriteFileAtomically((out / "report.md").string(), md);
    written.push_back((out / "report.md").string());
    written.push_back(
        WriteHtmlReport(md, "Run report: " + fs::path(run_dir).filename().string(), out.string()));
  } catch (const std::exception& e) {
    plot_error += (plot_error.empty() ? "" : "; ") + std::string(e.what());
  }
  if (error != nullptr) *error = plot_error;
  return written;
}

}  // namespace bioforage::report
