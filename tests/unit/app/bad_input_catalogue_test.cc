// The bad-input catalogue: every config validation rule (one row each, with the file:line the
// message names), fault schedules (the event and column), records (truncated, random bytes,
// another version) and campaign specs. Each row is one bad input and the message it must give;
// the processes turn these errors into exit code 2 (core/exit_codes.h).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/campaign/spec.h"
#include "core/config.h"
#include "core/faults.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

// Lines 1-6; a row's text starts at line 7.
constexpr char kArena[] = "arena { name: \"A1\" shape: RECTANGLE width_m: 3.0 height_m: 2.0 }\n";
constexpr char kTargets[] =
    "target { colour: BLUE position { x: 1.1975 y: -0.0415 } }\n"
    "target { colour: YELLOW position { x: -0.6353 y: 0.7119 } }\n"
    "target { colour: RED position { x: -1.1975 y: -0.7119 } }\n"
    "target { colour: VIOLET position { x: 0.836 y: -0.7119 } }\n";
constexpr char kSequence[] = "sequence: \"B-Y-R-V\"\n";

std::string Base() { return std::string(kArena) + kTargets + kSequence; }

struct ConfigRow {
  std::string text;     // the whole config
  int line;             // the line the message names (0: none)
  std::string message;  // what it says after "FILE:LINE: "
};

std::vector<ConfigRow> ConfigRows() {
  const std::string b = Base();
  const std::string no_seq = std::string(kArena) + kTargets;
  auto arena = [](const std::string& fields) {
    return "arena {\n  name: \"A1\"\n" + fields + "\n}\n" + std::string(kTargets) + kSequence;
  };
  return {
      {b + "robots: 0\n", 7, "robots must be at least 1, got 0"},
      {b + "robots: 201\n", 7, "robots must be at most 200, got 201"},
      {b + "cycles: 0\n", 7, "cycles must be at least 1, got 0"},
      {b + "robot { length_m: 0 }\n", 7, "robot.length_m must be > 0"},
      {b + "robot { width_m: 0 }\n", 7, "robot.width_m must be > 0"},
      {b + "robot { height_m: 0 }\n", 7, "robot.height_m must be > 0"},
      {b + "robot { mass_kg: -1 }\n", 7, "robot.mass_kg must be > 0"},
      {b + "robot { wheel_base_m: 0 }\n", 7, "robot.wheel_base_m must be > 0"},
      {b + "robot { max_wheel_speed_mps: 0 }\n", 7, "robot.max_wheel_speed_mps must be > 0"},
      {b + "robot { max_wheel_accel_mps2: nan }\n", 7, "robot.max_wheel_accel_mps2 must be > 0"},
      {b + "robot { friction: -0.5 }\n", 7, "robot.friction must be >= 0"},
      {b + "sensors { camera_width_px: 2 }\n", 7, "sensors.camera_width_px must be in 3..1024"},
      {b + "sensors { camera_height_px: 0 }\n", 7, "sensors.camera_height_px must be in 1..1024"},
      {b + "sensors { camera_fov_deg: 180 }\n", 7, "sensors.camera_fov_deg must be in (0, 180)"},
      {b + "sensors { camera_height_m: 0 }\n", 7, "sensors.camera_height_m must be > 0"},
      {b + "sensors { camera_tilt_deg: 90 }\n", 7, "sensors.camera_tilt_deg must be in [0, 90)"},
      {b + "sensors { range_max_m: 0 }\n", 7, "range_max_m must be > 0"},
      {b + "sensors { rays_per_side: 33 }\n", 7, "sensors.rays_per_side must be in 1..32"},
      {b + "physics { control_period_s: 2 }\n", 7, "physics.control_period_s must be in (0, 1] s"},
      {b + "physics { substeps: 0 }\n", 7, "physics.substeps must be in 1..100"},
      {b + "physics { gravity_mps2: 0 }\n", 7, "gravity must be > 0"},
      {b + "brain { alpha: 1.5 }\n", 7, "brain.alpha must be in [0, 1], got 1.5"},
      {b + "brain { vth_initial: 1e9 }\n", 7, "brain needs vth_min <= vth_initial <= vth_max"},
      {b + "brain { ltm_window: 0 }\n", 7, "brain.ltm_window must be in 1..1000"},
      {b + "brain { neuron_dt_ms: 2 }\n", 7, "brain.neuron_dt_ms must be in (0, 1] ms"},
      {b + "brain { forward_speed_mps: 0 }\n", 7, "brain.forward_speed_mps must be > 0"},
      {b + "brain { input_noise: -1 }\n", 7, "brain.input_noise must be in [0, 100]"},
      {b + "timing { agent_timeout_s: 0 }\n", 7, "must be > 0"},
      {b + "timing { peer_timeout_s: -1 }\n", 7, "must be > 0"},
      {b + "timing { lost_wait_s: -1 }\n", 7, "must be >= 0"},
      {b + "timing { startup_timeout_s: 0 }\n", 7, "must be > 0"},
      {b + "timing { join_wait_s: -1 }\n", 7, "must be >= 0"},
      {b + "timing { record_pose_every: 0 }\n", 7, "must be >= 1"},
      {b + "max_sim_time_s: -1\n", 7, "max_sim_time_s must be >= 0"},
      {b + "until_stable_cycles: -2\n", 7, "until_stable_cycles must be >= 0 (0: off), got -2"},
      {b + "robots: 4\nstart { id: 4 position { x: 0 y: 0 } }\n", 8, "start id must be in 0..3"},
      {b + "start { id: 0 position { x: 0 y: 0 } }\nstart { id: 0 position { x: 0.5 y: 0 } }\n", 8,
       "duplicate robot id 0"},
      {b + "start { id: 1 }\n", 7, "start has no position"},
      {arena("  width_m: 0"), 3, "arena.width_m must be > 0"},
      {arena("  width_m: 3\n  height_m: -2"), 4, "arena.height_m must be > 0"},
      {arena("  shape: CIRCLE\n  diameter_m: 0"), 4, "arena.diameter_m must be > 0"},
      {arena("  wall_height_m: 0"), 3, "arena.wall_height_m must be > 0"},
      {arena("  wall_thickness_m: 0"), 3, "arena.wall_thickness_m must be > 0"},
      {std::string(kArena) + "sequence: \"B\"\n", 0, "the config has no target"},
      {no_seq + "target { position { x: 0 y: 0 } }\n" + kSequence, 6, "target 4 has no colour"},
      {no_seq + "target { colour: BLUE position { x: 0 y: 0 } }\n" + kSequence, 6,
       "two targets are blue"},
      {no_seq + "target { colour: GREEN }\n" + kSequence, 6, "target 4 has no position"},
      {no_seq + "target { colour: GREEN position { x: 0 y: 0 } radius_m: 0 }\n" + kSequence, 6,
       "target radius_m must be > 0"},
      {no_seq + "target { colour: GREEN position { x: 9 y: 0 } }\n" + kSequence, 6,
       "green target at ("},
      {no_seq + "target { colour: GREEN position { x: 1.2 y: 0 } }\n" + kSequence, 6, "green"},
      {no_seq + "sequence: \"B-Y-X\"\n", 6, "sequence"},
      {no_seq + "sequence: \"B-Y-G\"\n", 6, "sequence names green (G) but no target has that"},
      {no_seq + "sequence: \"B-Y-B\"\n", 6, "sequence names B twice"},
      {b + "robots: 200\n", 7, "robots of"},
      {b + "no_such_field: 1\n", 7, "no_such_field"},
      {b + "robots: {\n", 7, ""},
  };
}

TEST(BadInputCatalogueTest, EveryConfigRuleNamesItsFileAndLine) {
  for (const ConfigRow& row : ConfigRows()) {
    try {
      ParseExperiment(row.text, "cat.textproto");
      ADD_FAILURE() << "accepted:\n" << row.text;
    } catch (const ConfigError& e) {
      // Line 0: a rule about something absent names the file only.
      const std::string want =
          row.line > 0 ? "cat.textproto:" + std::to_string(row.line) + ":" : "cat.textproto: ";
      EXPECT_EQ(std::string(e.what()).rfind(want, 0), 0u) << e.what() << "\nwanted " << want;
      EXPECT_NE(std::string(e.what()).find(row.message), std::string::npos)
          << e.what() << "\nwanted " << row.message;
    }
  }
}

TEST(BadInputCatalogueTest, EveryBadFaultScheduleNamesTheEventAndColumn) {
  const config::Experiment cfg = DefaultExperiment();  // 4 robots, B-Y-R-V
  struct Row {
    std::string spec, message;
  };
  const std::vector<Row> rows = {
      {"explode world @cycle 1", "fault 1 ('explode world @cycle 1'), column 1: unknown action"},
      {"kill moon @cycle 1", "column 6: unknown target 'moon'"},
      {"kill world", "expected a trigger"},
      {"kill world cycle 3", "expected a trigger (@cycle N, @tick N, @+Ns), got 'cycle'"},
      {"kill world @cycle -1", "expected a whole number >= 0, got '-1'"},
      {"kill world @cycle x", "expected a whole number >= 0"},
      {"kill world @+2", "column 12"},
      {"kill world @+nans", "column 12"},
      {"pause agent-1 @cycle 5", "pause needs 'for DURATION'"},
      {"kill agent-1 @cycle 5 for 2s", "'for' goes only with pause"},
      {"restart world fresh @+1s", "'fresh' goes only with the restart of an agent"},
      {"kill world @cycle 1 now", "unexpected 'now'"},
      {"kill world @cycle 1; kill agent-9 @cycle 2", "fault 2 ('kill agent-9 @cycle 2')"},
      {"kill agent-9 @cycle 2", "no robot 9"},
      {"kill agent-specialist-pink @cycle 2", "unknown colour 'pink'"},
      {"kill agent-specialist-green @cycle 2", "the config has no green target"},
  };
  for (const Row& row : rows) {
    try {
      faults::ValidateSchedule(faults::ParseSchedule(row.spec, "--faults"), cfg, "--faults");
      ADD_FAILURE() << "accepted: " << row.spec;
    } catch (const faults::FaultSpecError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--faults", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(row.message), std::string::npos)
          << e.what() << "\nwanted " << row.message;
    }
  }
  for (const char* chaos : {"x", "1:0", "1:-3", "1:", "1:abc", "-1"}) {
    EXPECT_THROW(faults::ParseChaos(chaos), faults::FaultSpecError) << chaos;
  }
}

TEST(BadInputCatalogueTest, BadRecordsAreReadAsFarAsTheyGoOrRefused) {
  testing::ScratchDir dir("catalogue");
  record::RecordEntry header, cycle;
  header.mutable_header()->set_format("bioforage-record/1");
  cycle.mutable_cycle()->set_cycle(1);
  const std::string whole = FrameEntry(header) + FrameEntry(cycle);
  struct Row {
    std::string name, bytes;
    bool refused;     // not a record: throws (exit 2)
    int64_t entries;  // otherwise: the whole entries read, with a warning
  };
  std::string flipped = whole;
  flipped[whole.size() - 1] ^= 1;
  std::string v3 = whole;
  v3[3] = '3';
  const std::vector<Row> rows = {
      {"truncated", whole.substr(0, whole.size() - 3), false, 1},
      {"corrupt last entry", flipped, false, 1},
      {"random bytes", "\x13\x37 these are not the bytes you are looking for", true, 0},
      {"wrong version", v3, true, 0},
      {"no header", FrameEntry(cycle), true, 0},
  };
  for (const Row& row : rows) {
    const std::string path = dir.path() + "/run.pb";
    testing::WriteFile(path, row.bytes);
    RecordReadStats stats;
    if (row.refused) {
      EXPECT_THROW(ReadRecord(
                       path, [](const record::RecordEntry&) {}, &stats),
                   std::runtime_error)
          << row.name;
      continue;
    }
    EXPECT_FALSE(ReadRecord(
        path, [](const record::RecordEntry&) {}, &stats))
        << row.name;
    EXPECT_EQ(stats.entries, row.entries) << row.name;
    EXPECT_GT(stats.bytes_skipped, 0) << row.name;
    EXPECT_FALSE(stats.why.empty()) << row.name;
  }
}

TEST(BadInputCatalogueTest, EveryBadCampaignSpecNamesItsLine) {
  struct Row {
    std::string text;
    int line;
    std::string message;
  };
  const std::string ok = "arena: \"A1\"\nrobots: 4\nsequence: \"B-Y-R-V\"\nalpha: 1.0\nseed: 1\n";
  const std::vector<Row> rows = {
      {"robots: 4\nsequence: \"B-Y-R-V\"\nalpha: 1.0\nseed: 1\n", 0, "lists no arena"},
      {ok + "robots: 0\n", 6, "robots must be at least 1, got 0"},
      {ok + "robots: 4\n", 6, "group size 4 is listed twice"},
      {ok + "alpha: 2\n", 6, "alpha must be in [0, 1], got 2"},
      {ok + "seed: 1\n", 6, "seed 1 is listed twice"},
      {ok + "cycles: 0\n", 6, "cycles must be at least 1, got 0"},
      {ok + "sequence: \"B-Y-R-V\"\n", 6, "sequence B-Y-R-V is listed twice"},
      {ok + "max_sim_time_s: -1\n", 6, "max_sim_time_s must be >= 0"},
      {ok + "no_such: 1\n", 6, "no_such"},
  };
  for (const Row& row : rows) {
    try {
      campaign::ParseCampaign(row.text, "c.textproto", ".", testing::DataDir());
      ADD_FAILURE() << "accepted:\n" << row.text;
    } catch (const ConfigError& e) {
      if (row.line > 0) {
        EXPECT_EQ(e.line(), row.line) << e.what();
      }
      EXPECT_NE(std::string(e.what()).find(row.message), std::string::npos)
          << e.what() << "\nwanted " << row.message;
    }
  }
}

}  // namespace
}  // namespace bioforage
