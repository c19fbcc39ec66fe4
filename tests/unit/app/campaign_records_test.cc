// Resume detection on synthetic records (a run's record is complete, partial, of another run or
// of another model: noise, targets, controllers) and compacted records, which read the same.
// Split from campaign_test.cc, which tests the specs, the enumeration of runs and runs.csv.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/campaign/run_state.h"
#include "app/campaign/spec.h"
#include "app/runs/records.h"
#include "app/runs/runs.h"
#include "core/config.h"
#include "core/record_io.h"
#include "tests/unit/app/campaign_fixtures.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;
using bioforage::testing::WriteFile;
using fixtures::WriteArena;
using fixtures::WriteRecord;

// A spec of arena T1 (written into `dir`), three robots, B-Y-R-V, alpha 1, then `rest`.
Campaign LoadT1Campaign(const std::string& dir, const std::string& rest) {
  WriteArena(dir, "T1.textproto", "T1");
  const std::string spec = dir + "/spec.textproto";
  WriteFile(spec, "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\n" + rest);
  return LoadCampaign(spec, dir);
}

TEST(Campaign, ResumeDetection) {
  ScratchDir dir("campaign-resume");
  const Campaign c = LoadT1Campaign(dir.path(), "seed: [1, 2]\ncycles: 4\n");
  ASSERT_EQ(c.runs.size(), 2u);
  const campaign::Run& run = c.runs[0];
  const std::string rd = dir.path() + "/run";
  fs::create_directories(rd);
  const std::string pb = rd + "/run.pb";
  EXPECT_EQ(CheckRun(rd, run), RunState::kMissing);
  WriteRecord(pb, run.experiment, 4, true);
  EXPECT_EQ(CheckRun(rd, run), RunState::kComplete);
  WriteRecord(pb, run.experiment, 2, false);  // died mid-way
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  WriteRecord(pb, run.experiment, 2, true, 2, "interrupted");
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  WriteRecord(pb, c.runs[1].experiment, 4, true);  // another run's record (seed 2)
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  // The same id under another model (here the noise off, as before it was the default): redone,
  // never mixed into a campaign of the new model.
  config::Experiment noiseless = run.experiment;
  noiseless.mutable_brain()->set_search_turn_spread_deg(0);
  noiseless.mutable_robot()->set_wheel_speed_noise(0);
  WriteRecord(pb, noiseless, 4, true);
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  config::Experiment moved = run.experiment;
  moved.mutable_target(0)->mutable_position()->set_x(0.5);
  WriteRecord(pb, moved, 4, true);
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  // Another controller parameter (the response-threshold's forgetting, team-wide or one robot's)
  // is another model too.
  config::Experiment other_phi = run.experiment;
  other_phi.mutable_controller()->set_kind(config::Controller::CONTROLLER_RESPONSE_THRESHOLD);
  other_phi.mutable_controller()->mutable_response_threshold()->set_phi_per_s(0.05);
  WriteRecord(pb, other_phi, 4, true);
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  config::Experiment one_robot = run.experiment;
  config::RobotController* rc = one_robot.add_robot_controller();
  rc->add_id(1);
  rc->mutable_controller()->set_kind(config::Controller::CONTROLLER_RESPONSE_THRESHOLD);
  WriteRecord(pb, one_robot, 4, true);
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  // The defaults written out are the same model as the defaults left out.
  config::Experiment explicit_defaults = run.experiment;
  explicit_defaults.mutable_brain()->set_search_turn_spread_deg(
      run.experiment.brain().search_turn_spread_deg());
  WriteRecord(pb, explicit_defaults, 4, true);
  EXPECT_EQ(CheckRun(rd, run), RunState::kComplete);
  // A complete record cut inside its last entry (End) is partial.
  WriteRecord(pb, run.experiment, 4, true);
  const std::string bytes = ReadFile(pb);
  WriteFile(pb, bytes.substr(0, bytes.size() - 3));
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  WriteFile(pb, "garbage that is not a record");
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  // With max_sim_time_s, a run stopped by it is complete.
  campaign::Run limited = run;
  limited.experiment.set_max_sim_time_s(100);
  WriteRecord(pb, run.experiment, 2, true, 2, "max sim time");
  EXPECT_EQ(CheckRun(rd, limited), RunState::kComplete);
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  EXPECT_EQ(ReadRunRecord(pb).end_status, metrics::RunStatus::kMaxSimTime);
}

// Spec.compact_records: the record without its poses and retrievals reads the same.
TEST(Campaign, ACompactedRecordReadsTheSame) {
  ScratchDir dir("campaign-compact");
  const Campaign c = LoadT1Campaign(dir.path(), "seed: 1\ncycles: 3\ncompact_records: true\n");
  ASSERT_TRUE(c.spec.compact_records());
  const campaign::Run& run = c.runs[0];
  const std::string rd = dir.path() + "/run";
  fs::create_directories(rd);
  const std::string pb = rd + "/run.pb";
  {
    RecordWriter w(pb);
    record::RecordEntry e;
    *e.mutable_header()->mutable_config() = run.experiment;
    w.Write(e);
    for (int k = 1; k <= 3; ++k) {
      for (int t = 0; t < 5; ++t) {
        record::RecordEntry p;
        p.mutable_poses()->set_tick(100 * k + t);
        p.mutable_poses()->add_robot()->set_x(0.1 * t);
        w.Write(p);
      }
      record::RecordEntry r;
      r.mutable_retrieval()->set_cycle(k - 1);
      r.mutable_retrieval()->set_robot_id(k % 3);
      w.Write(r);
      record::RecordEntry cy;
      cy.mutable_cycle()->set_cycle(k);
      cy.mutable_cycle()->set_rw_time_s(10.0 * k);
      for (int p = 0; p < 4; ++p) cy.mutable_cycle()->add_retriever(p % 3);
      w.Write(cy);
      for (int robot = 0; robot < 3; ++robot) {
        record::RecordEntry tm;
        tm.mutable_telemetry()->set_robot_id(robot);
        tm.mutable_telemetry()->set_cycle(k);
        for (int col = 0; col < 4; ++col) {
          tm.mutable_telemetry()->add_colour(static_cast<config::Colour>(col + 1));
          tm.mutable_telemetry()->add_threshold(static_cast<float>(20 + k + robot + col));
        }
        w.Write(tm);
      }
    }
    record::RecordEntry x;
    x.mutable_end()->set_cycles_completed(3);
    x.mutable_end()->set_reason("cycles done");
    w.Write(x);
  }
  const RunRecord before = ReadRunRecord(pb);
  const auto size_before = fs::file_size(pb);
  EXPECT_TRUE(CompactRecord(pb));
  EXPECT_LT(fs::file_size(pb), size_before);
  const RunRecord after = ReadRunRecord(pb);
  EXPECT_EQ(CheckRun(rd, run), RunState::kComplete);
  ASSERT_EQ(after.cycles.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(after.cycles[k].rw_time_s, before.cycles[k].rw_time_s);
    EXPECT_EQ(after.cycles[k].retrievers, before.cycles[k].retrievers);
    EXPECT_EQ(after.telemetry[k], before.telemetry[k]);
  }
  EXPECT_EQ(after.telemetry_colours, before.telemetry_colours);
  EXPECT_EQ(after.end_status, before.end_status);
  size_t poses = 0;
  ReadRecord(pb, [&](const record::RecordEntry& e) {
    poses += e.has_poses() || e.has_retrieval() ? 1 : 0;
  });
  EXPECT_EQ(poses, 0u);
  EXPECT_FALSE(CompactRecord(pb));  // nothing left to drop: the file is left alone
  // A record cut inside an entry is refused, and kept as it is.
  const std::string bytes = ReadFile(pb);
  WriteFile(pb, bytes.substr(0, bytes.size() - 3));
  EXPECT_THROW(CompactRecord(pb), std::runtime_error);
  EXPECT_EQ(ReadFile(pb).size(), bytes.size() - 3);
}

}  // namespace
}  // namespace bioforage::campaign
