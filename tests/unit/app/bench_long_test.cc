// The long-run benchmark's arithmetic on a hand-made cycles.jsonl: the spans of the second and
// the last tenth of the cycles, their ticks and wall time, and the figures it prints.
#include "app/cli/bench_long.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/util/test_util.h"

namespace bioforage::cli {
namespace {

TEST(BenchLong, SpansOfTheSecondAndTheLastTenthFromCyclesJsonl) {
  testing::ScratchDir dir("bench_long");
  const std::string path = dir.path() + "/cycles.jsonl";
  {
    std::ofstream out(path);
    // 100 cycles of 4 ticks; a tick costs 1 ms up to cycle 50, then 2 ms.
    double wall = 0.0;
    for (int k = 1; k <= 100; ++k) {
      wall += 4 * (k <= 50 ? 1e-3 : 2e-3);
      out << nlohmann::json({{"cycle", k}, {"tick", 4 * k}, {"wall_time_s", wall}}).dump() << "\n";
    }
    out << "{\"cycle\": 101, \"tick\"";  // a line cut by a crash is skipped
  }
  CycleSpan early, late;
  MeasureSpans(path, 100, &early, &late);
  EXPECT_EQ(early.first, 11);
  EXPECT_EQ(early.last, 20);
  EXPECT_EQ(late.first, 91);
  EXPECT_EQ(late.last, 100);
  EXPECT_EQ(early.ticks, 40);
  EXPECT_EQ(late.ticks, 40);
  EXPECT_NEAR(early.ms_per_tick(), 1.0, 1e-9);
  EXPECT_NEAR(late.ms_per_tick(), 2.0, 1e-9);

  LongBenchResult r;
  r.early = early;
  r.late = late;
  r.peak_rss_kb["world"] = 51200;
  r.files = {{"run.pb", 3 << 20}};
  const std::string text = FormatLongBench(r);
  EXPECT_NE(text.find("ratio late/early per tick: 2.000"), std::string::npos) << text;
  EXPECT_NE(text.find("  world "), std::string::npos) << text;
  EXPECT_NE(text.find(" 50.0 MB\n"), std::string::npos) << text;
  EXPECT_NE(text.find("run.pb"), std::string::npos) << text;
}

TEST(BenchLong, MissingLinesLeaveTheSpanEmpty) {
  testing::ScratchDir dir("bench_long_short");
  CycleSpan early, late;
  MeasureSpans(dir.path() + "/none.jsonl", 10000, &early, &late);
  EXPECT_EQ(early.first, 1001);
  EXPECT_EQ(late.last, 10000);
  EXPECT_EQ(early.ticks, 0);
  EXPECT_EQ(late.ms_per_tick(), 0.0);
}

}  // namespace
}  // namespace bioforage::cli
