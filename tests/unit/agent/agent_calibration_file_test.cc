// The calibration file: a brain built from the file `bioforage run` writes has the network
// parameters of a brain that calibrated itself, bit for bit; a malformed file is ignored.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "agent/calibration_file.h"
#include "core/config.h"
#include "tests/util/test_util.h"

namespace bioforage::agent {
namespace {

using testing::ReadFile;
using testing::ScratchDir;
using testing::WriteFile;

// Every byte of the derived fields equal (memcmp: -0.0 and NaN compare as bits).
void ExpectSameCalibration(const ForagingParams& a, const ForagingParams& b) {
  auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  EXPECT_TRUE(same(a.o_bias, b.o_bias));
  EXPECT_TRUE(same(a.measured_baseline_hz, b.measured_baseline_hz));
  EXPECT_TRUE(same(a.tau_k_s, b.tau_k_s));
  EXPECT_TRUE(same(a.k_bias, b.k_bias));
  EXPECT_TRUE(same(a.search_pause_ms, b.search_pause_ms));
  EXPECT_TRUE(same(a.tau_t_f, b.tau_t_f));
  for (auto f : {&ForagingParams::w_iv_c, &ForagingParams::w_iv_l, &ForagingParams::w_iv_r,
                 &ForagingParams::w_s, &ForagingParams::w_io_l, &ForagingParams::w_io_r,
                 &ForagingParams::w_io_c, &ForagingParams::speed_io_c, &ForagingParams::w_f}) {
    EXPECT_TRUE(same(a.*f, b.*f));
  }
}

TEST(CalibrationFileTest, ReadBackExactlyAndMalformedIgnored) {
  const ScratchDir dir("calibration");
  const config::Experiment cfg = DefaultExperiment();
  const std::string path = dir.path() + "/calibration.txt";
  WriteCalibrationFile(cfg, path);
  ASSERT_TRUE(std::filesystem::exists(path));
  const ForagingParams from_file = CalibratedParamsFromFile(cfg, path);  // read, not computed
  // The same settings calibrated in this process, with no file.
  const ForagingParams computed = CalibratedParamsOf(cfg);
  ExpectSameCalibration(from_file, computed);
  // A malformed file: calibrated afresh, the file left alone.
  const std::string bad = dir.path() + "/bad.txt";
  WriteFile(bad, "not a calibration\n");
  ExpectSameCalibration(CalibratedParamsFromFile(cfg, bad), computed);
  EXPECT_EQ(ReadFile(bad), "not a calibration\n");
  // No file yet: calibrated and written.
  const std::string fresh = dir.path() + "/fresh.txt";
  ExpectSameCalibration(CalibratedParamsFromFile(cfg, fresh), computed);
  EXPECT_EQ(ReadFile(fresh), ReadFile(path));
}

// A file for other settings is not used for these.
TEST(CalibrationFileTest, AFileForOtherSettingsIsIgnored) {
  const ScratchDir dir("calibration");
  config::Experiment other = DefaultExperiment();
  other.mutable_brain()->set_search_turn_deg(30.0);
  const std::string path = dir.path() + "/calibration.txt";
  WriteCalibrationFile(other, path);
  const config::Experiment cfg = DefaultExperiment();
  ExpectSameCalibration(CalibratedParamsFromFile(cfg, path), CalibratedParamsOf(cfg));
}

}  // namespace
}  // namespace bioforage::agent
