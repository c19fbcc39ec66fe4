// viz/charts.h: the line charts of the run report, drawn with OpenCV.
#include "viz/charts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace bioforage::viz {
namespace {

// Pixels of exactly this colour (BGR) in the image.
int CountColour(const cv::Mat& img, const cv::Vec3b& colour) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == colour;
  }
  return n;
}

void ExpectTicks(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
}

TEST(NiceTicksTest, StepsOfOneTwoOrFiveTimesAPowerOfTen) {
  ExpectTicks(NiceTicks(0, 10, 5), {0, 2, 4, 6, 8, 10});
  ExpectTicks(NiceTicks(-0.3, 0.3, 6), {-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3});
  EXPECT_EQ(NiceTicks(-0.3, 0.3, 6)[3], 0.0);  // exactly: a tick label "0", not "-0.0"
  const std::vector<double> t = NiceTicks(3, 147, 8);
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.front(), 20);
  EXPECT_EQ(t.back(), 140);
  EXPECT_TRUE(NiceTicks(1, 1).empty());
}

TEST(DrawChartsTest, PanelsInRowsUnderTheTitle) {
  ChartStyle style;
  style.panel = {300, 200};
  style.cols = 2;
  const cv::Mat img = DrawCharts(std::vector<ChartPanel>(3), "one\ntwo", style);
  EXPECT_EQ(img.cols, 600);
  EXPECT_EQ(img.rows, 10 + 2 * 24 + 2 * 200);
  EXPECT_EQ(img.type(), CV_8UC3);
}

TEST(DrawChartsTest, DrawsEachSeriesInItsColourAndCutsItAtNaN) {
  const cv::Vec3b red(0, 0, 255), green(0, 255, 0);
  ChartPanel p;
  p.series.push_back({{0, 1, 2, 3}, {0, 1, 4, 9}, cv::Scalar(0, 0, 255), "a"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.series.push_back({{0, 1, 2, 3}, {nan, nan, nan, nan}, cv::Scalar(0, 255, 0), "b"});
  p.lines.push_back({5.0, "five"});
  const cv::Mat img = DrawCharts({p}, "", ChartStyle());
  EXPECT_GT(CountColour(img, red), 100);
  // A series with no point draws nothing but its legend swatch (18 px, 2 px thick).
  EXPECT_LT(CountColour(img, green), 60);
}

TEST(DrawChartsTest, AnEmptyPanelSaysSo) {
  ChartPanel empty;
  empty.empty_text = "no cycles";
  const cv::Mat blank = DrawCharts({ChartPanel()}, "", ChartStyle());
  const cv::Mat said = DrawCharts({empty}, "", ChartStyle());
  EXPECT_GT(cv::norm(blank, said, cv::NORM_L1), 0);
}

}  // namespace
}  // namespace bioforage::viz
