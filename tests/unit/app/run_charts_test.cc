// app/report/run_charts.h: thresholds.png and rw_time.png drawn from run_data.json, no Python.
#include "app/report/run_charts.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>

#include "tests/util/test_util.h"

namespace bioforage::report {
namespace {

using testing::ScratchDir;

constexpr char kRunData[] = R"({
  "format": "bioforage-run-data/1", "title": "x", "robots": 2, "i_ina": 14.0,
  "solution": "R_{B,V} - R_Y",
  "cycle": [1, 2, 3, 4], "rw_time_s": [20.5, 15.0, null, 9.0], "space": [2.0, 1.5, 1.0, 0.6],
  "early_window": 2,
  "robot": [
    {"id": 0, "colours": "BYRV", "thresholds": [[10, 12, 14, 16, 18], [10, 8, 6, 4, 2],
                                                [10, null, 10, 10, 10], [10, 11, 12, 13, 14]]},
    {"id": 1, "colours": "BY", "thresholds": [[10, 9, 8, 7, 6], [10, 12, 14, 16, 18]]}
  ]
})";

TEST(RunChartsTest, WritesBothPictures) {
  ScratchDir dir("run_charts");
  ASSERT_EQ(WriteRunCharts(kRunData, dir.path()), "");
  for (const std::string& f : RunChartFiles()) {
    const cv::Mat img = cv::imread(dir.path() + "/" + f);
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_GT(img.cols, 400) << f;
    EXPECT_GT(img.rows, 300) << f;
  }
}

TEST(RunChartsTest, NoCyclesYetStillDrawsThePanels) {
  ScratchDir dir("run_charts_empty");
  EXPECT_EQ(WriteRunCharts(R"({"i_ina": 14, "cycle": [], "rw_time_s": [], "space": [],
                               "robot": [{"id": 0, "colours": "B", "thresholds": [[10]]}]})",
                           dir.path()),
            "");
}

TEST(RunChartsTest, BadDataSaysWhy) {
  ScratchDir dir("run_charts_bad");
  EXPECT_NE(WriteRunCharts("{", dir.path()), "");
  EXPECT_NE(WriteRunCharts(R"({"cycle": []})", dir.path()), "");
}

}  // namespace
}  // namespace bioforage::report
