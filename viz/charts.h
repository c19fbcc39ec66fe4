// Line charts for people, drawn with OpenCV (no Python): a grid of panels, each with its axes,
// ticks, grid, series (lines with dots, a gap where y is NaN), shaded x bands, dashed horizontal
// reference lines and a legend. The run report's thresholds.png and rw_time.png are drawn with
// it (app/report/run_charts.h). Text is OpenCV's Hershey font: ASCII only.
#ifndef BIOFORAGE_VIZ_CHARTS_H_
#define BIOFORAGE_VIZ_CHARTS_H_

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace bioforage::viz {

struct ChartSeries {
  std::vector<double> x, y;  // the same length; y NaN: no point there (the line is cut)
  cv::Scalar colour;         // BGR
  std::string label;         // in the legend; "" for none
  int dot_px = 2;            // radius of the dot at each point, 0 for none
};

struct ChartBand {  // a translucent band over x0..x1, the whole height of the plot
  double x0 = 0, x1 = 0;
  cv::Scalar colour;
  std::string label;  // in the legend; "" for none
};

struct ChartLine {  // a dashed horizontal line at y, its label written above its left end
  double y = 0;
  std::string label;
};

struct ChartPanel {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  std::vector<ChartBand> bands;
  std::vector<ChartLine> lines;
  std::string empty_text = "no data";  // written in the middle when no series has a point
};

struct ChartStyle {
  cv::Size panel = {620, 340};     // px per panel
  int cols = 2;                    // panels per row
  bool share_y = false;            // one y range for every panel
  bool legend_lower_left = false;  // else upper right
};

// The panels in rows of style.cols under a title (lines split at '\n'; "" for none); BGR, 8 bits
// per channel. An empty list gives the title alone.
cv::Mat DrawCharts(const std::vector<ChartPanel>& panels, const std::string& title,
                   const ChartStyle& style = ChartStyle());

// Tick values for the range lo..hi: about `target` of them at 1, 2 or 5 times a power of ten,
// within the range (lo < hi).
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

}  // namespace bioforage::viz

#endif  // BIOFORAGE_VIZ_CHARTS_H_
