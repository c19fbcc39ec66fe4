#include "viz/charts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace bioforage::viz {
namespace {

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kText(30, 30, 30);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kFrame(120, 120, 120);
const cv::Scalar kGrey(140, 140, 140);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kSmall = 0.4;   // tick labels, legend
constexpr double kMedium = 0.5;  // axis labels, panel titles
constexpr double kLarge = 0.55;  // the title
constexpr int kTitleLine = 24;   // px per line of the title

// The plot area inside a panel: room for the tick labels and the y label on the left, the ticks
// and the x label below, the title above.
constexpr int kLeft = 66, kRight = 14, kTop = 28, kBottom = 46;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Empty() const { return lo > hi; }
  // Padded by `pad` of its width on each side; a single value or none gets a unit width.
  Range Padded(double pad) const {
    if (Empty()) return Range{0, 1};
    if (lo == hi) return Range{lo - 1, hi + 1};
    const double d = (hi - lo) * pad;
    return Range{lo - d, hi + d};
  }
};

cv::Size TextSize(const std::string& s, double scale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline);
}

// Writes s with its baseline at y, its left end at x (align 0), centred (1) or right end (2).
void Text(cv::Mat* img, const std::string& s, int x, int y, double scale, const cv::Scalar& colour,
          int align = 0) {
  const int w = TextSize(s, scale).width;
  cv::putText(*img, s, {x - align * w / 2, y}, kFont, scale, colour, 1, cv::LINE_AA);
}

std::string TickLabel(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(decimals);
  s << (std::abs(v) < step * 1e-6 ? 0.0 : v);
  return s.str();
}

// The y label, written upwards and centred on the plot's height, left of the tick labels.
void VerticalText(cv::Mat* img, const std::string& s, int x, int y_mid) {
  const cv::Size sz = TextSize(s, kMedium);
  cv::Mat strip(sz.height + 8, sz.width + 4, CV_8UC3, kWhite);
  cv::putText(strip, s, {2, sz.height + 2}, kFont, kMedium, kText, 1, cv::LINE_AA);
  cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect at(x, y_mid - strip.rows / 2, strip.cols, strip.rows);
  const cv::Rect inside = at & cv::Rect(0, 0, img->cols, img->rows);
  strip(inside - at.tl()).copyTo((*img)(inside));
}

void DashedLine(cv::Mat* img, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour) {
  const double len = cv::norm(b - a);
  if (len <= 0) return;
  const cv::Point2d u = (b - a) / len;
  for (double t = 0; t < len; t += 13) {
    const cv::Point2d p = a + u * t, q = a + u * std::min(t + 8, len);
    cv::line(*img, p, q, colour, 1, cv::LINE_AA);
  }
}

void Legend(cv::Mat* img, const ChartPanel& p, const cv::Rect& plot, bool lower_left) {
  struct Entry {
    std::string label;
    cv::Scalar colour;
    bool band;
  };
  std::vector<Entry> entries;
  for (const ChartSeries& s : p.series) {
    if (!s.label.empty()) entries.push_back({s.label, s.colour, false});
  }
  for (const ChartBand& b : p.bands) {
    if (!b.label.empty()) entries.push_back({b.label, b.colour, true});
  }
  if (entries.empty()) return;
  constexpr int kSwatch = 18, kGap = 10, kPad = 6;
  int width = kPad;
  for (const Entry& e : entries) width += kSwatch + 4 + TextSize(e.label, kSmall).width + kGap;
  const int height = 20;
  const cv::Point tl = lower_left ? cv::Point(plot.x + 6, plot.br().y - height - 6)
                                  : cv::Point(plot.br().x - width - 6, plot.y + 6);
  cv::rectangle(*img, cv::Rect(tl, cv::Size(width, height)), kWhite, cv::FILLED);
  cv::rectangle(*img, cv::Rect(tl, cv::Size(width, height)), kGrid, 1);
  int x = tl.x + kPad;
  const int mid = tl.y + height / 2;
  for (const Entry& e : entries) {
    if (e.band) {
      cv::Mat roi = (*img)(cv::Rect(x, mid - 5, kSwatch, 10));
      cv::addWeighted(roi, 0.7, cv::Mat(roi.size(), roi.type(), e.colour), 0.3, 0, roi);
    } else {
      cv::line(*img, {x, mid}, {x + kSwatch, mid}, e.colour, 2, cv::LINE_AA);
    }
    x += kSwatch + 4;
    Text(img, e.label, x, mid + 4, kSmall, kText);
    x += TextSize(e.label, kSmall).width + kGap;
  }
}

Range YRange(const ChartPanel& p) {
  Range y;
  for (const ChartSeries& s : p.series) {
    for (double v : s.y) y.Add(v);
  }
  for (const ChartLine& l : p.lines) y.Add(l.y);
  return y;
}

void DrawPanel(cv::Mat* img, const ChartPanel& p, const cv::Rect& area, const Range& y_data,
               const ChartStyle& style) {
  const cv::Rect plot(area.x + kLeft, area.y + kTop, area.width - kLeft - kRight,
                      area.height - kTop - kBottom);
  Range xr;
  bool any = false;
  for (const ChartSeries& s : p.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.y[i])) {
        xr.Add(s.x[i]);
        any = true;
      }
    }
  }
  for (const ChartBand& b : p.bands) {
    xr.Add(b.x0);
    xr.Add(b.x1);
  }
  const Range x = xr.Padded(0.02);
  const Range y = y_data.Padded(0.06);
  auto px = [&](double vx, double vy) {
    return cv::Point2d(plot.x + (vx - x.lo) / (x.hi - x.lo) * plot.width,
                       plot.br().y - (vy - y.lo) / (y.hi - y.lo) * plot.height);
  };
  for (const ChartBand& b : p.bands) {
    const int x0 = static_cast<int>(std::lround(std::max(px(b.x0, 0).x, double(plot.x))));
    const int x1 = static_cast<int>(std::lround(std::min(px(b.x1, 0).x, double(plot.br().x))));
    if (x1 <= x0) continue;
    cv::Mat roi = (*img)(cv::Rect(x0, plot.y, x1 - x0, plot.height));
    cv::addWeighted(roi, 0.85, cv::Mat(roi.size(), roi.type(), b.colour), 0.15, 0, roi);
  }
  const std::vector<double> xt = NiceTicks(x.lo, x.hi, 8), yt = NiceTicks(y.lo, y.hi, 6);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double v : xt) {
    const cv::Point2d a = px(v, y.lo), b = px(v, y.hi);
    cv::line(*img, a, b, kGrid, 1);
    cv::line(*img, a, a + cv::Point2d(0, 4), kFrame, 1);
    Text(img, TickLabel(v, xstep), static_cast<int>(a.x), plot.br().y + 17, kSmall, kText, 1);
  }
  for (double v : yt) {
    const cv::Point2d a = px(x.lo, v), b = px(x.hi, v);
    cv::line(*img, a, b, kGrid, 1);
    cv::line(*img, a, a - cv::Point2d(4, 0), kFrame, 1);
    Text(img, TickLabel(v, ystep), plot.x - 7, static_cast<int>(a.y) + 4, kSmall, kText, 2);
  }
  for (const ChartLine& l : p.lines) {
    DashedLine(img, px(x.lo, l.y), px(x.hi, l.y), kText);
    Text(img, l.label, plot.x + 4, static_cast<int>(px(x.lo, l.y).y) - 4, kSmall, kText);
  }
  for (const ChartSeries& s : p.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i + 1 < n; ++i) {
      if (std::isfinite(s.y[i]) && std::isfinite(s.y[i + 1])) {
        cv::line(*img, px(s.x[i], s.y[i]), px(s.x[i + 1], s.y[i + 1]), s.colour, 2, cv::LINE_AA);
      }
    }
    for (size_t i = 0; s.dot_px > 0 && i < n; ++i) {
      if (std::isfinite(s.y[i])) {
        cv::circle(*img, px(s.x[i], s.y[i]), s.dot_px, s.colour, cv::FILLED, cv::LINE_AA);
      }
    }
  }
  cv::rectangle(*img, plot, kFrame, 1);
  if (!any) {
    Text(img, p.empty_text, plot.x + plot.width / 2, plot.y + plot.height / 2, kMedium, kGrey, 1);
  }
  Legend(img, p, plot, style.legend_lower_left);
  Text(img, p.title, plot.x + plot.width / 2, area.y + kTop - 9, kMedium, kText, 1);
  Text(img, p.x_label, plot.x + plot.width / 2, area.br().y - 8, kMedium, kText, 1);
  VerticalText(img, p.y_label, area.x + 2, plot.y + plot.height / 2);
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power * 10;
  for (double m : {1.0, 2.0, 5.0}) {
    if (power * m >= raw) {
      step = power * m;
      break;
    }
  }
  // Whole multiples of the step (no running sum, whose rounding would leave 0 as 1e-17).
  for (double i = std::ceil(lo / step - 1e-9); i * step <= hi + step * 1e-9; ++i) {
    ticks.push_back(i * step);
  }
  return ticks;
}

cv::Mat DrawCharts(const std::vector<ChartPanel>& panels, const std::string& title,
                   const ChartStyle& style) {
  std::vector<std::string> lines;
  std::istringstream in(title);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  const int cols = std::max(1, std::min<int>(style.cols, std::max<int>(1, panels.size())));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const int head = lines.empty() ? 6 : 10 + kTitleLine * static_cast<int>(lines.size());
  cv::Mat img(head + rows * style.panel.height, cols * style.panel.width, CV_8UC3, kWhite);
  for (size_t i = 0; i < lines.size(); ++i) {
    Text(&img, lines[i], img.cols / 2, 4 + kTitleLine * static_cast<int>(i + 1), kLarge, kText, 1);
  }
  Range shared;
  for (const ChartPanel& p : panels) {
    const Range r = YRange(p);
    shared.Add(r.lo);
    shared.Add(r.hi);
  }
  for (size_t i = 0; i < panels.size(); ++i) {
    const cv::Rect area(static_cast<int>(i % cols) * style.panel.width,
                        head + static_cast<int>(i / cols) * style.panel.height, style.panel.width,
                        style.panel.height);
    DrawPanel(&img, panels[i], area, style.share_y ? shared : YRange(panels[i]), style);
  }
  return img;
}

}  // namespace bioforage::viz
