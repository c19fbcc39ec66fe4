// ExportMcap (app/cli/record_mcap.h) on a small record made here: one message per channel and
// entry as docs/outputs.md says, the scene drawn again only when the active target or a robot's
// liveness changes, the active target's label above the walls; a file that is no record writes
// nothing. The file's layout is mcap_writer_test's; the integration test reads a real run's
// with the MCAP project's reader.
#include "app/cli/record_mcap.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/config.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage::cli {
namespace {

record::RecordEntry Poses(int64_t tick, int active, bool robot1_alive) {
  record::RecordEntry e;
  record::Poses* p = e.mutable_poses();
  p->set_tick(tick);
  p->set_sim_time(tick * 0.05);
  p->set_active_target(active);
  for (int r = 0; r < 2; ++r) {
    record::RobotPose* pose = p->add_robot();
    pose->set_robot_id(r);
    pose->set_x(0.3 * r);
    pose->set_alive(r == 0 || robot1_alive);
  }
  return e;
}

TEST(RecordMcapTest, OneMessagePerEntryOnItsChannel) {
  testing::ScratchDir dir("record_mcap");
  const std::string record = dir.path() + "/run.pb";
  {
    RecordWriter w(record);
    record::RecordEntry header;
    *header.mutable_header()->mutable_config() = DefaultExperiment();
    header.mutable_header()->mutable_config()->set_robots(2);
    w.Write(header);
    w.Write(Poses(2, 0, true));
    w.Write(Poses(4, 0, true));  // nothing changed: no scene
    record::RecordEntry retrieval;
    retrieval.mutable_retrieval()->set_robot_id(1);
    retrieval.mutable_retrieval()->set_colour(config::BLUE);
    w.Write(retrieval);
    w.Write(Poses(6, 1, true));
    w.Write(Poses(8, 1, false));
    record::RecordEntry cycle, telemetry, fault, end;
    cycle.mutable_cycle()->set_cycle(1);
    cycle.mutable_cycle()->set_sim_time(0.4);
    w.Write(cycle);
    telemetry.mutable_telemetry()->set_robot_id(1);
    telemetry.mutable_telemetry()->set_cycle(1);
    telemetry.mutable_telemetry()->add_colour(config::BLUE);
    telemetry.mutable_telemetry()->add_threshold(19.5f);
    w.Write(telemetry);
    fault.mutable_fault()->set_action("kill");
    fault.mutable_fault()->set_process("agent-1");
    w.Write(fault);
    end.mutable_end()->set_reason("cycles done");
    w.Write(end);
  }
  const std::string mcap = dir.path() + "/run.mcap";
  const McapExport e = ExportMcap(record, mcap);
  EXPECT_TRUE(e.complete);
  const std::map<std::string, int64_t> want = {
      {"/scene", 3},
      {"/tf", 4},
      {"/robot0/camera", 4},
      {"/robot1/camera", 4},
      {"/rw", 1},
      {"/robot0/thresholds", 0},
      {"/robot1/thresholds", 1},
      {"/events", 4}};  // a retrieval, a Rw, a fault, the end
  EXPECT_EQ(e.messages, want);
  EXPECT_EQ(e.total, 21);
  EXPECT_GE(e.chunks, 1u);
  EXPECT_EQ(e.bytes, std::filesystem::file_size(mcap));
  EXPECT_NE(DescribeExport(mcap, e).find("/tf 4"), std::string::npos) << DescribeExport(mcap, e);
}

// Foxglove draws a text label with the depth test: one below the wall top beside a wall loses
// its end inside the wall, so the active target's label is above the walls' height.
TEST(RecordMcapTest, ActiveLabelAboveTheWalls) {
  testing::ScratchDir dir("record_mcap");
  const std::string record = dir.path() + "/run.pb";
  const config::Experiment cfg = DefaultExperiment();
  {
    RecordWriter w(record);
    record::RecordEntry header;
    *header.mutable_header()->mutable_config() = cfg;
    header.mutable_header()->mutable_config()->set_robots(2);
    w.Write(header);
    w.Write(Poses(2, 0, true));
  }
  const std::string mcap = dir.path() + "/run.mcap";
  ASSERT_TRUE(ExportMcap(record, mcap).complete);
  const std::string bytes = testing::ReadFile(mcap);
  const size_t text = bytes.find("\"text\":\"active: ");
  ASSERT_NE(text, std::string::npos);
  const size_t z = bytes.rfind("\"z\":", text);  // the label's pose, its last key before text
  ASSERT_NE(z, std::string::npos);
  EXPECT_GT(std::stod(bytes.substr(z + 4, 16)), cfg.arena().wall_height_m());
}

TEST(RecordMcapTest, NoRecordWritesNoFile) {
  testing::ScratchDir dir("record_mcap");
  const std::string bad = dir.path() + "/bad.pb";
  testing::WriteFile(bad, "no record here");
  EXPECT_THROW(ExportMcap(bad, dir.path() + "/x.mcap"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/x.mcap"));
  testing::WriteFile(bad, "");
  EXPECT_THROW(ExportMcap(bad, dir.path() + "/x.mcap"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/x.mcap"));
}

}  // namespace
}  // namespace bioforage::cli
