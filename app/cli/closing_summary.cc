#include "app/cli/closing_summary.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "app/report/run_report.h"

namespace bioforage::cli {
namespace {

using Json = nlohmann::json;

// "12.3 -> 4.5 (-63 %)": the early and late means and the change in percent of the early one.
std::string EarlyLate(double early, double late) {
  char buf[96];
  if (early > 0) {
    std::snprintf(buf, sizeof buf, "%.1f -> %.1f (%+.0f %%)", early, late,
                  100.0 * (late - early) / early);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f -> %.1f", early, late);
  }
  return buf;
}

// One column of the threshold table: the value right-aligned, then its mark.
std::string Cell(const std::string& value, const char* mark) {
  char cell[48];
  std::snprintf(cell, sizeof cell, "  %6s %-4s", value.c_str(), mark);
  return cell;
}

void TrimEnd(std::string& line) {
  while (!line.empty() && line.back() == ' ') line.pop_back();
}

std::string SolutionLines(const Json& s) {
  const Json stable = s.value("stable", Json::object());
  const int cycles = s.value("cycles_completed", 0);
  const int window = stable.value("window", 0);
  const std::string solution = stable.value("solution", std::string());
  std::string out;
  if (stable.value("stable", false) && !solution.empty()) {
    out += "  solution: " + solution + ", emerged at cycle " +
           std::to_string(stable.value("since_cycle", 0)) + " (unchanged for the last " +
           std::to_string(stable.value("length_cycles", 0)) +
           " Rw; stable: W = " + std::to_string(window) + ")\n";
  } else {
    out += "  no stable solution within " + std::to_string(cycles) + " cycles (stable means the " +
           "same for " + std::to_string(window) + " Rw)";
    if (!s.value("solution", std::string()).empty()) {
      out += "; the last " + std::to_string(s.value("solution_window", 0)) +
             " cycles: " + s.value("solution", std::string());
    }
    out += "\n";
  }
  const std::string team = s.value("team", std::string("spiking"));
  if (team != "spiking") out += "  controllers: " + team + " (docs/controllers.md)\n";
  return out;
}

// The sequence's colour letters, then any other colour a robot has a threshold for.
std::vector<std::string> ColourColumns(const Json& s) {
  std::vector<std::string> letters;
  for (char c : s.value("sequence", std::string())) {
    if (c != '-') letters.emplace_back(1, c);
  }
  for (const Json& r : s.value("robots", Json::array())) {
    const Json thresholds = r.value("thresholds", Json::object());
    for (const auto& [letter, v] : thresholds.items()) {
      if (std::find(letters.begin(), letters.end(), letter) == letters.end()) {
        letters.push_back(letter);
      }
    }
  }
  return letters;
}

std::string ThresholdTable(const Json& s) {
  const double i_ina = s.value("i_ina", 0.0);
  const std::vector<std::string> letters = ColourColumns(s);
  char head[120];
  std::snprintf(head, sizeof head,
                "  final thresholds g_a V_th per colour (attr: attracted, >= I_ina = %.2f; ign: "
                "ignored):\n",
                i_ina);
  std::string out = head;
  out += "    robot";
  for (const std::string& l : letters) out += Cell(l, "");
  TrimEnd(out);
  out += "\n";
  for (const Json& r : s.value("robots", Json::array())) {
    char id[16];
    std::snprintf(id, sizeof id, "    R%-4d", r.value("id", 0));
    out += id;
    const Json th = r.value("thresholds", Json::object());
    for (const std::string& l : letters) {
      if (!th.contains(l) || !th[l].is_number()) {
        out += Cell("-", "");
        continue;
      }
      const double v = th[l].get<double>();
      char value[24];
      std::snprintf(value, sizeof value, "%.2f", v);
      out += Cell(value, v >= i_ina ? "attr" : "ign");
    }
    // A team not all spiking: each robot's controller (docs/controllers.md).
    if (s.value("team", std::string("spiking")) != "spiking") {
      out += "   " + r.value("controller", std::string("?"));
    }
    TrimEnd(out);
    out += "\n";
  }
  return out;
}

std::string EarlyLateLines(const Json& s, const CycleEnds& cycles) {
  const int k = cycles.count();
  if (k < 2) return "  too few cycles to compare early with late\n";
  const metrics::EarlyLate rw = cycles.rw_time();
  const int late = k - rw.window;
  std::string out = "  early (cycles 1-" + std::to_string(rw.window) + ") -> late (cycles " +
                    std::to_string(late + 1) + "-" + std::to_string(k) + "), means:\n";
  auto row = [&](const std::string& label, const metrics::EarlyLate& e) {
    char head[40];
    std::snprintf(head, sizeof head, "    %-18s ", (label + ":").c_str());
    out += head + EarlyLate(e.early, e.late) + "\n";
  };
  row("Rw time, s", rw);
  row("space (group)", cycles.space());
  for (int r = 0; r < s.value("robot_count", 0); ++r) {
    row("R" + std::to_string(r) + " distance, m", cycles.distance(static_cast<size_t>(r)));
  }
  return out;
}

std::string FilesLines(const std::string& run_dir, const RunPictures& pictures) {
  std::string out =
      "  files in " + run_dir + ": summary.json, cycles.jsonl, events.csv, run.pb, logs/\n";
  if (!pictures.files.empty()) {
    out += "  pictures and report:";
    for (const std::string& f : pictures.files) {
      out += " " + std::filesystem::path(f).filename().string();
    }
    out += "\n";
  }
  if (!pictures.error.empty()) {
    out += std::string(pictures.files.empty() ? "  no pictures: " : "  some pictures missing: ") +
           pictures.error + "\n";
  }
  return out;
}

}  // namespace

void CycleEnds::Add(const Json& line) {
  ++count_;
  auto number = [](const Json& v) {
    return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  rw_time_.Add(number(line.value("rw_time_s", Json())));
  space_.Add(number(line.value("space", Json())));
  const Json distances = line.value("distance_m", Json::array());
  const size_t robots = distances.is_array() ? distances.size() : 0;
  if (distance_.size() < robots) distance_.resize(robots);
  for (size_t r = 0; r < distance_.size(); ++r) {
    distance_[r].Add(r < robots ? number(distances[r]) : std::numeric_limits<double>::quiet_NaN());
  }
}

CycleEnds ReadCycleEnds(const std::string& path) {
  CycleEnds ends;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    Json j = Json::parse(line, nullptr, false);
    if (j.is_object()) ends.Add(j);
  }
  return ends;
}

std::string ClosingSummary(const Json& s, const CycleEnds& cycles, const std::string& run_dir,
                           const RunPictures& pictures) {
  std::string out = "run ended: " + s.value("end_reason", std::string("?")) + ", after " +
                    std::to_string(s.value("cycles_completed", 0)) + " of " +
                    std::to_string(s.value("cycles_requested", 0)) + " Rw cycles\n";
  out += SolutionLines(s);
  out += ThresholdTable(s);
  out += EarlyLateLines(s, cycles);
  out += FilesLines(run_dir, pictures);
  return out;
}

RunPictures WriteRunPictures(const std::string& out_dir) {
  RunPictures pictures;
  try {
    pictures.files = report::WriteRunReport(out_dir, &pictures.error);
    if (pictures.files.empty() && pictures.error.empty()) pictures.error = "nothing was drawn";
  } catch (const std::exception& e) {
    pictures.error = e.what();
  }
  return pictures;
}

std::string ClosingSummaryOf(const std::string& out_dir, const RunPictures& pictures) {
  const std::string path = out_dir + "/summary.json";
  std::ifstream in(path);
  if (!in) return "bioforage: no summary: cannot read " + path + "\n";
  try {
    const nlohmann::json summary = nlohmann::json::parse(in);
    const std::string cycles = summary.value("/files/cycles"_json_pointer, "cycles.jsonl");
    return ClosingSummary(summary, ReadCycleEnds(out_dir + "/" + cycles), out_dir, pictures);
  } catch (const std::exception& e) {
    return "bioforage: no summary: " + path + ": " + e.what() + "\n";
  }
}

}  // namespace bioforage::cli
