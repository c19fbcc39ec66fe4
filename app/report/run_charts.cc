#include "app/report/run_charts.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <tuple>

#include "viz/charts.h"

namespace bioforage::report {
namespace {

namespace fs = std::filesystem;
using RunData = nlohmann::json;

// The lines' colours (BGR) per colour letter: matplotlib's tab:blue, gold, tab:red, darkviolet.
cv::Scalar LineColour(char letter) {
  switch (letter) {
    case 'B':
      return {180, 119, 31};
    case 'Y':
      return {0, 215, 255};
    case 'R':
      return {40, 39, 214};
    case 'V':
      return {211, 0, 148};
    case 'G':
      return {44, 160, 44};
    case 'O':
      return {14, 127, 255};
    default:
      return {90, 90, 90};
  }
}

const cv::Scalar kBlue(180, 119, 31), kEarly(14, 127, 255), kLate(44, 160, 44);

double Value(const RunData& v) {
  return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

std::string Format(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", v);
  return s;
}

cv::Mat ThresholdsChart(const RunData& data) {
  std::vector<viz::ChartPanel> panels;
  const double i_ina = data.at("i_ina").get<double>();
  for (const RunData& r : data.at("robot")) {
    viz::ChartPanel p;
    p.title = "robot " + r.at("id").dump();
    p.x_label = "Rw cycle";
    p.y_label = "g_a V_th";
    const std::string letters = r.at("colours").get<std::string>();
    const RunData& series = r.at("thresholds");
    for (size_t j = 0; j < letters.size() && j < series.size(); ++j) {
      viz::ChartSeries s;
      s.colour = LineColour(letters[j]);
      s.label = std::string(1, letters[j]);
      for (size_t k = 0; k < series[j].size(); ++k) {
        s.x.push_back(static_cast<double>(k));
        s.y.push_back(Value(series[j][k]));
      }
      p.series.push_back(std::move(s));
    }
    p.lines.push_back({i_ina, "I_ina = " + Format(i_ina)});
    panels.push_back(std::move(p));
  }
  std::string title =
      "Specialisation: thresholds per colour (attracted above I_ina, ignored below)";
  const std::string solution = data.value("solution", "");
  if (!solution.empty()) title += "\nsolution " + solution;
  viz::ChartStyle style;
  style.share_y = true;
  style.legend_lower_left = true;
  return viz::DrawCharts(panels, title, style);
}

cv::Mat RwTimeChart(const RunData& data) {
  std::vector<viz::ChartPanel> panels;
  const RunData& cycles = data.at("cycle");
  const size_t w = data.value("early_window", 0);
  for (const auto& [key, label, title] :
       {std::tuple{"rw_time_s", "Rw time (s)", "Rw time per cycle"},
        std::tuple{"space", "space (group distance / tour)", "The group's space per cycle"}}) {
    viz::ChartPanel p;
    p.title = title;
    p.x_label = "Rw cycle";
    p.y_label = label;
    p.empty_text = "no cycles";
    viz::ChartSeries s;
    s.colour = kBlue;
    s.dot_px = 3;
    const RunData& values = data.at(key);
    for (size_t i = 0; i < cycles.size() && i < values.size(); ++i) {
      s.x.push_back(Value(cycles[i]));
      s.y.push_back(Value(values[i]));
    }
    if (w > 0 && s.x.size() >= 2 * w) {
      p.bands.push_back({s.x.front() - 0.5, s.x[w - 1] + 0.5, kEarly, "early"});
      p.bands.push_back({s.x[s.x.size() - w] - 0.5, s.x.back() + 0.5, kLate, "late"});
    }
    p.series.push_back(std::move(s));
    panels.push_back(std::move(p));
  }
  viz::ChartStyle style;
  style.panel = {560, 360};
  return viz::DrawCharts(panels, "", style);
}

}  // namespace

std::vector<std::string> RunChartFiles() { return {"thresholds.png", "rw_time.png"}; }

std::string WriteRunCharts(const std::string& run_data, const std::string& out_dir) {
  try {
    const RunData data = RunData::parse(run_data);
    const std::vector<cv::Mat> images = {ThresholdsChart(data), RwTimeChart(data)};
    const std::vector<std::string> files = RunChartFiles();
    for (size_t i = 0; i < files.size(); ++i) {
      const std::string path = (fs::path(out_dir) / files[i]).string();
      if (!cv::imwrite(path, images[i])) return "cannot write " + path;
    }
  } catch (const std::exception& e) {
    return std::string("the run's charts: ") + e.what();
  }
  return "";
}

}  // namespace bioforage::report
