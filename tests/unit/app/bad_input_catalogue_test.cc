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
      {b + "cycles: 0\n", 7, "cycles must be in [1, 10000000] Rw, got 0"},
      {b + "robot { length_m: 0 }\n", 7, "robot.length_m must be in (0, 2] m, got 0"},
      {b + "robot { width_m: 0 }\n", 7, "robot.width_m must be in (0, 2] m, got 0"},
      {b + "robot { height_m: 0 }\n", 7, "robot.height_m must be in (0, 2] m, got 0"},
      {b + "robot { mass_kg: -1 }\n", 7, "robot.mass_kg must be in (0, 1000] kg, got -1"},
      {b + "robot { wheel_base_m: 0 }\n", 7, "robot.wheel_base_m must be in (0, 2] m, got 0"},
      {b + "robot { max_wheel_speed_mps: 0 }\n", 7,
       "robot.max_wheel_speed_mps must be in (0, 10] m/s, got 0"},
      {b + "robot { max_wheel_accel_mps2: nan }\n", 7,
       "robot.max_wheel_accel_mps2 must be in (0, 100] m/s^2, got nan"},
      {b + "robot { friction: -0.5 }\n", 7, "robot.friction must be in [0, 10], got -0.5"},
      {b + "sensors { camera_width_px: 2 }\n", 7,
       "sensors.camera_width_px must be in [3, 1024] px, got 2"},
      {b + "sensors { camera_height_px: 0 }\n", 7,
       "sensors.camera_height_px must be in [1, 1024] px, got 0"},
      {b + "sensors { camera_fov_deg: 180 }\n", 7,
       "sensors.camera_fov_deg must be in (0, 180) deg, got 180"},
      {b + "sensors { camera_height_m: 0 }\n", 7,
       "sensors.camera_height_m must be in (0, 5] m, got 0"},
      {b + "sensors { camera_tilt_deg: 90 }\n", 7,
       "sensors.camera_tilt_deg must be in [0, 90) deg, got 90"},
      {b + "sensors { range_max_m: 0 }\n", 7, "sensors.range_max_m must be in (0, 20] m, got 0"},
      {b + "sensors { rays_per_side: 33 }\n", 7,
       "sensors.rays_per_side must be in [1, 32], got 33"},
      {b + "physics { control_period_s: 2 }\n", 7,
       "physics.control_period_s must be in [0.001, 1] s, got 2"},
      {b + "physics { substeps: 0 }\n", 7, "physics.substeps must be in [1, 100], got 0"},
      {b + "physics { gravity_mps2: 0 }\n", 7,
       "physics.gravity_mps2 must be in (0, 100] m/s^2, got 0"},
      {b + "brain { alpha: 1.5 }\n", 7, "brain.alpha must be in [0, 1], got 1.5"},
      {b + "brain { vth_initial: 1e9 }\n", 7,
       "brain.vth_initial must be in [-1000, 1000] (unit of I), got 1000000000"},
      {b + "brain { ltm_window: 0 }\n", 7, "brain.ltm_window must be in [1, 1000] Rw, got 0"},
      {b + "brain { neuron_dt_ms: 2 }\n", 7, "brain.neuron_dt_ms must be in [0.1, 1] ms, got 2"},
      {b + "brain { forward_speed_mps: 0 }\n", 7,
       "brain.forward_speed_mps must be in (0, 0.4] m/s"},
      {b + "brain { input_noise: -1 }\n", 7,
       "brain.input_noise must be in [0, 100] (unit of I), got -1"},
      {b + "timing { agent_timeout_s: 0 }\n", 7, "timing.agent_timeout_s must be in (0, 3600] s"},
      {b + "timing { peer_timeout_s: -1 }\n", 7, "timing.peer_timeout_s must be in (0, 3600] s"},
      {b + "timing { lost_wait_s: -1 }\n", 7, "timing.lost_wait_s must be in [0, 86400] s"},
      {b + "timing { startup_timeout_s: 0 }\n", 7, "timing.startup_timeout_s must be in (0, 3600]"},
      {b + "timing { join_wait_s: -1 }\n", 7, "timing.join_wait_s must be in [0, 3600] s"},
      {b + "timing { record_pose_every: 0 }\n", 7,
       "timing.record_pose_every must be in [1, 1000000] ticks"},
      {b + "max_sim_time_s: -1\n", 7,
       "max_sim_time_s must be in [0, 1000000000] s (0: no limit), got -1"},
      {b + "until_stable_cycles: -2\n", 7,
       "until_stable_cycles must be in [0, 10000000] Rw (0: off), got -2"},
      {b + "robots: 4\nstart { id: 4 position { x: 0 y: 0 } }\n", 8, "start id must be in 0..3"},
      {b + "start { id: 0 position { x: 0 y: 0 } }\nstart { id: 0 position { x: 0.5 y: 0 } }\n", 8,
       "duplicate robot id 0"},
      {b + "start { id: 1 }\n", 7, "start has no position"},
      {arena("  width_m: 0"), 3, "arena.width_m must be in (0, 20] m, got 0"},
      {arena("  width_m: 3\n  height_m: -2"), 4, "arena.height_m must be in (0, 20] m, got -2"},
      {arena("  shape: CIRCLE\n  diameter_m: 0"), 4,
       "arena.diameter_m must be in (0, 20] m, got 0"},
      {arena("  wall_height_m: 0"), 3, "arena.wall_height_m must be in (0, 5] m, got 0"},
      {arena("  wall_thickness_m: 0"), 3, "arena.wall_thickness_m must be in (0, 1] m, got 0"},
      {std::string(kArena) + "sequence: \"B\"\n", 0, "the config has no target"},
      {no_seq + "target { position { x: 0 y: 0 } }\n" + kSequence, 6, "target 4 has no colour"},
      {no_seq + "target { colour: BLUE position { x: 0 y: 0 } }\n" + kSequence, 6,
       "two targets are blue"},
      {no_seq + "target { colour: GREEN }\n" + kSequence, 6, "target 4 has no position"},
      {no_seq + "target { colour: GREEN position { x: 0 y: 0 } radius_m: 0 }\n" + kSequence, 6,
       "target radius_m must be in (0, 5] m, got 0"},
      {no_seq + "target { colour: GREEN position { x: 9 y: 0 } }\n" + kSequence, 6,
       "green target at ("},
      {no_seq + "target { colour: GREEN position { x: 1.2 y: 0 } }\n" + kSequence, 6, "green"},
      {no_seq + "sequence: \"B-Y-X\"\n", 6, "sequence"},
      {no_seq + "sequence: \"B-Y-G\"\n", 6, "sequence names green (G) but no target has that"},
      {no_seq + "sequence: \"B-Y-B\"\n", 6, "sequence names B twice"},
      {b + "robots: 200\n", 7, "robots of"},
      // Room by area for four robots, but the target leaves the seed's draws none.
      {"arena { name: \"S\" width_m: 1 height_m: 1 }\n"
       "target { colour: BLUE position { x: 0 y: 0 } radius_m: 0.4 }\nsequence: \"B\"\nrobots: 4\n",
       4, "cannot place robot 0 of 4 in arena S after 10000 random draws (seed 1"},
      // The rules agents, the world and the pictures applied alone before: checked at load.
      {b + "brain { vision_saturation_px: -3 }\n", 7,
       "brain.vision_saturation_px must be in (0, 1048576] px, got -3"},
      {b + "brain { vision_hue_tolerance_deg: nan }\n", 7,
       "brain.vision_hue_tolerance_deg must be in (0, 90) deg, got nan"},
      {b + "brain { vision_min_blob_px: -5 }\n", 7,
       "brain.vision_min_blob_px must be in [0, 1048576] px, got -5"},
      {b + "brain { vision_min_saturation: 1.5 }\n", 7, "brain.vision_min_saturation must be in"},
      {b + "brain { vision_min_value: -0.1 }\n", 7, "brain.vision_min_value must be in [0, 1]"},
      {b + "brain { avoid_distance_m: 0 }\n", 7, "brain.avoid_distance_m must be in (0, 20] m"},
      {b + "physics { control_period_s: 1e-9 }\n", 7,
       "physics.control_period_s must be in [0.001, 1] s, got 1e-09"},
      {b + "brain { neuron_dt_ms: 1e-9 }\n", 7,
       "brain.neuron_dt_ms must be in [0.1, 1] ms, got 1e-09"},
      {b + "brain { forward_speed_mps: 0.5 }\n", 7,
       "brain.forward_speed_mps must be in (0, 0.4] m/s (the read-out's fastest), got 0.5"},
      {b + "brain { turn_speed_mps: 0.3 }\n", 7, "brain.turn_speed_mps must be in (0, 0.2] m/s"},
      {b + "brain { search_turn_deg: 0 }\n", 7, "brain.search_turn_deg must be in (0, 360] deg"},
      {b + "brain { vth_min: 5 vth_initial: 4 }\n", 7,
       "brain needs vth_min <= vth_initial <= vth_max, got 5, 4, 22"},
      {b + "brain { i_ina: 1e308 }\n", 7,
       "brain.i_ina must be in [0, 1000] (unit of I), got 1e+308"},
      {b + "brain { input_noise: inf }\n", 7,
       "brain.input_noise must be in [0, 100] (unit of I), got inf"},
      {b + "brain { dv_depolarise: -1 }\n", 7, "brain.dv_depolarise must be in [0, 100]"},
      {b + "brain { dv_hyperpolarise: 1 }\n", 7, "brain.dv_hyperpolarise must be in [-100, 0]"},
      {b + "brain { ltm_gain: 1e9 }\n", 7, "brain.ltm_gain must be in [0, 100], got 1000000000"},
      {b + "brain { hunger_rate_per_s: inf }\n", 7, "brain.hunger_rate_per_s must be in (0, 1000]"},
      {b + "physics { gravity_mps2: 2147483648 }\n", 7,
       "physics.gravity_mps2 must be in (0, 100] m/s^2, got 2147483648"},
      {b + "robot { max_wheel_speed_mps: 1e20 }\n", 7,
       "robot.max_wheel_speed_mps must be in (0, 10] m/s, got 1e+20"},
      {b + "sensors { range_side_angle_deg: 200 }\n", 7, "sensors.range_side_angle_deg must be in"},
      {b + "sensors { range_side_spread_deg: -1 }\n", 7,
       "sensors.range_side_spread_deg must be in"},
      {b + "cycles: 2000000000\n", 7, "cycles must be in [1, 10000000] Rw, got 2000000000"},
      {b + "stall_time_s: inf\n", 7, "stall_time_s must be in [0, 1000000000] s (0: off), got inf"},
      {b + "start { id: 0 position { x: 0 y: 0 } heading_deg: nan }\n", 7,
       "start heading_deg must be in [-360, 360] deg, got nan"},
      {no_seq + "target { colour: GREEN position { x: 0 y: 0 } radius_m: 6 }\n" + kSequence, 6,
       "target radius_m must be in (0, 5] m, got 6"},
      {arena("  width_m: 1000\n  height_m: 1000"), 3,
       "arena.width_m must be in (0, 20] m, got 1000"},
      {arena("  arena_class: \"bogus\""), 3,
       "arena.arena_class must be \"asymmetric\", \"competitive\" or \"symmetric\""},
      {"arena {\n  name: \"\"\n}\n" + std::string(kTargets) + kSequence, 2, "arena.name is empty"},
      {"arena {\n  name: \"A\xff\xfe\"\n}\n" + std::string(kTargets) + kSequence, 2,
       "arena.name is not valid UTF-8 text"},
      {"arena {\n  name: \"A\\001\"\n}\n" + std::string(kTargets) + kSequence, 2,
       "arena.name holds a control character"},
      {"arena {\n  name: \"" + std::string(65, 'x') + "\"\n}\n" + std::string(kTargets) + kSequence,
       2, "arena.name has 65 bytes, at most 64"},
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
  for (const char* kill : {"1", "a@1", "1@", "1@-2", "@", "1@2@3", "random@3", "1234567@1"}) {
    EXPECT_THROW(faults::ParseKillAgent(kill, "--kill-agent"), faults::FaultSpecError) << kill;
  }
  EXPECT_EQ(faults::ParseKillAgent("2@40", "x").text, "kill agent-2 @cycle 40");
  EXPECT_THROW(faults::ParseSchedule("kill world @cycle 1 # \xff", "--faults"),
               faults::FaultSpecError);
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
      // Each run's fault, parsed and checked as the launcher will.
      {ok + "fault { name: \"boom\" faults: \"explode everything now\" }\n", 6,
       "fault \"boom\": fault 1 ('explode everything now'), column 1: unknown action 'explode'"},
      // One fault syntax: kill_agent is refused at its line, naming the faults line to write.
      {ok + "fault { name: \"k\" kill_agent: \"random@3\" }\n", 6,
       "kill_agent \"random@3\" is no longer read; write faults: \"kill agent-random @cycle 3\""},
      {ok + "fault { name: \"k\" kill_agent: \"2@40\" }\n", 6,
       "fault \"k\": kill_agent \"2@40\" is no longer read; write faults: \"kill agent-2 @cycle "
       "40\" "
       "(docs/faults.md)"},
      {ok + "fault {\n  name: \"k\"\n  kill_agent: \"two@3\"\n}\n", 8,
       "write faults: \"kill agent-ID @cycle K\""},
      {ok + "fault { name: \"k\" faults: \"kill agent-9 @cycle 3\" }\n", 6,
       "no robot 9 in a run of 4 robots"},
      {ok + "fault { name: \"k\" faults: \"kill agent-specialist-green @cycle 3\" }\n", 6,
       "the config has no green target"},
      {ok + "name: \"\xff\"\n", 6, "name is not valid UTF-8 text"},
      // A variant's fields go through the config's validation, at the group size's line.
      {ok + "variant { name: \"v\" brain { vision_saturation_px: -3 } }\n", 2,
       "brain.vision_saturation_px must be in (0, 1048576] px, got -3"},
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
