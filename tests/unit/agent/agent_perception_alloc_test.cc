// Perception allocates nothing per frame once it has seen a frame of that size: its masks,
// labels and flood-fill stack are kept (no cv::connectedComponentsWithStats, no Mat::setTo).
// This binary counts every malloc / calloc / realloc (tests/util/count_allocations.h).
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "agent/perception.h"
#include "core/colours.h"
#include "tests/util/count_allocations.h"

namespace bioforage::agent {
namespace {

using testing::Allocations;

// A 64 x 32 floor with a blob of `colour` in the left third, a one-pixel speck of it on the
// right (erased as noise) and nothing of the other colours.
SensorData Frame(config::Colour colour) {
  SensorData f;
  f.width = 64;
  f.height = 32;
  f.rgb.resize(64 * 32 * 3);
  const std::array<uint8_t, 3> c = Info(colour).rgb;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool blob = (x >= 4 && x < 12 && y >= 10 && y < 20) || (x == 60 && y == 5);
      for (int k = 0; k < 3; ++k) f.rgb[3 * (y * 64 + x) + k] = blob ? c[k] : kFloorRgb[k];
    }
  }
  return f;
}

TEST(PerceptionAllocationTest, ProcessAllocatesNothingPerFrame) {
  PerceptionParams params;
  params.min_blob_px = 3;
  Perception p({config::BLUE, config::RED, config::GREEN}, params);
  const SensorData blue = Frame(config::BLUE), red = Frame(config::RED);
  Percept out;
  p.Process(blue, &out);  // sizes the masks and labels, fills the colour table
  p.Process(red, &out);
  const long before = Allocations();
  for (int i = 0; i < 50; ++i) p.Process(i % 2 ? blue : red, &out);  // blue last
  EXPECT_EQ(Allocations() - before, 0);
  EXPECT_EQ(out.blobs[0], 1);  // blue, the last frame: the blob kept, the speck erased
  EXPECT_EQ(out.pixels[0][kLeft], 80);
  EXPECT_EQ(out.pixels[0][kRight], 0);
}

}  // namespace
}  // namespace bioforage::agent
