// `bioforage render` and the top-down view: a record of a real WorldSim run drawn as PNG and as
// video, and bad input refused with exit code 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/colours.h"
#include "core/config.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"
#include "viz/record_frames.h"
#include "viz/topdown.h"
#include "world/world_sim.h"

// The render subcommand is in the bioforage_cli library.
#include "app/cli/commands.h"

namespace bioforage::world {
namespace {

// Steers every robot straight at the active target from its true pose (a stand-in for the
// agents), backing off when blocked; retrieves targets in sequence and records the run as the
// supervisor would. Returns the number of cycles completed.
int WriteRun(const config::Experiment& cfg, const std::string& path, int cycles) {
  RecordWriter out(path);
  record::RecordEntry header;
  header.mutable_header()->set_format("bioforage-record/1");
  *header.mutable_header()->mutable_config() = cfg;
  out.Write(header);
  WorldSim sim(cfg);
  std::vector<int> seq;
  for (config::Colour c : ParseSequence(cfg.sequence())) {
    for (int i = 0; i < cfg.target_size(); ++i) {
      if (cfg.target(i).colour() == c) seq.push_back(i);
    }
  }
  size_t pos = 0;
  int done = 0;
  sim.SetActiveTarget(seq[0]);
  auto poses = [&] { out.Write(PosesEntry(sim, done)); };
  while (done < cycles && sim.tick() < 20000) {
    if (sim.tick() % 2 == 0) poses();
    for (int r = 0; r < sim.num_robots(); ++r) {
      const SensorData s = sim.Sense(r);
      const Pose2 p = sim.pose(r);
      const config::Target& t = cfg.target(sim.active_target());
      const double e =
          std::remainder(std::atan2(t.position().y() - p.y, t.position().x() - p.x) - p.theta,
                         2 * std::numbers::pi);
      const double v = 0.3 * std::max(0.0, std::cos(e));
      const double w = std::clamp(3.0 * e, -2.0, 2.0);
      WheelSpeeds cmd{v - w * 0.1, v + w * 0.1};
      if (s.contact[kCentre]) cmd = r % 2 ? WheelSpeeds{0.05, -0.15} : WheelSpeeds{-0.15, 0.05};
      sim.SetCommand(r, cmd);
    }
    sim.Step();
    const std::vector<int> on = sim.RobotsOnActiveTarget();
    if (on.empty()) continue;
    record::RecordEntry e;
    e.mutable_retrieval()->set_tick(sim.tick());
    e.mutable_retrieval()->set_cycle(done);
    e.mutable_retrieval()->set_robot_id(on[0]);
    e.mutable_retrieval()->set_target(seq[pos]);
    e.mutable_retrieval()->set_colour(cfg.target(seq[pos]).colour());
    e.mutable_retrieval()->set_sequence_pos(static_cast<int>(pos));
    out.Write(e);
    if (++pos == seq.size()) {
      poses();
      ++done;
      record::RecordEntry c;
      c.mutable_cycle()->set_cycle(done);
      c.mutable_cycle()->set_tick(sim.tick());
      c.mutable_cycle()->set_sim_time(sim.sim_time());
      out.Write(c);
      pos = 0;
    }
    sim.SetActiveTarget(seq[pos]);
  }
  poses();
  return done;
}

int Render(std::vector<std::string> args) {
  args.insert(args.begin(), "render");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return cli::RenderMain(static_cast<int>(argv.size()), argv.data());
}

// Pixels within 40 of the colour's BGR on every channel.
int CountNear(const cv::Mat& img, const std::array<uint8_t, 3>& rgb) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - rgb[2]) < 40 && std::abs(p[1] - rgb[1]) < 40 &&
          std::abs(p[2] - rgb[0]) < 40) {
        ++n;
      }
    }
  }
  return n;
}

class WorldRenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("render");
    config::Experiment cfg = LoadExperiment(testing::SourceDir() + "/configs/arenas/A1.textproto");
    cfg.set_robots(3);
    config_ = new config::Experiment(cfg);
    record_ = new std::string(dir_->path() + "/run.pb");
    cycles_ = WriteRun(cfg, *record_, 2);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete config_;
    delete record_;
  }
  static std::string Path(const std::string& name) { return dir_->path() + "/" + name; }

  static testing::ScratchDir* dir_;
  static config::Experiment* config_;
  static std::string* record_;
  static int cycles_;
};

testing::ScratchDir* WorldRenderTest::dir_ = nullptr;
config::Experiment* WorldRenderTest::config_ = nullptr;
std::string* WorldRenderTest::record_ = nullptr;
int WorldRenderTest::cycles_ = 0;

TEST_F(WorldRenderTest, TheSyntheticRunCompletesCycles) { ASSERT_EQ(cycles_, 2); }

// Loading only the poses of the cycle drawn (what render and the report do, so that a long run's
// drawing needs the memory of one cycle) draws the same picture as loading them all.
TEST_F(WorldRenderTest, ACycleDrawnFromItsOwnPosesIsTheSamePicture) {
  const viz::DrawnRecord all = viz::LoadDrawnRecord(*record_);
  const viz::Cycles cycles = viz::CountCycles(all);
  const viz::Cycles counted = viz::CountRecordCycles(*record_);
  EXPECT_EQ(counted.rw_tick, cycles.rw_tick);
  EXPECT_EQ(counted.available, cycles.available);
  EXPECT_TRUE(viz::LoadDrawnRecord(*record_, viz::CycleRange{1, 0}).poses.empty());
  for (int k = 1; k <= cycles.available; ++k) {
    const viz::DrawnRecord one = viz::LoadDrawnRecord(*record_, viz::CycleRange{k, k});
    if (k == 1) {
      EXPECT_LT(one.poses.size(), all.poses.size()) << "cycle 2's are left out";
    }
    const cv::Mat a = viz::DrawCycleEnd(all, cycles, k), b = viz::DrawCycleEnd(one, cycles, k);
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "cycle " << k;
  }
}

TEST_F(WorldRenderTest, RendersACycleAsPng) {
  const std::string png = Path("cycle1.png");
  ASSERT_EQ(Render({*record_, "--out", png, "--cycle", "1", "--px-per-m", "100"}), 0);
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  viz::TopDownStyle style;
  style.px_per_m = 100;
  const cv::Size want = viz::TopDownSize(*config_, style);
  EXPECT_EQ(img.cols, want.width);
  EXPECT_EQ(img.rows, want.height);
  // 3.1 m of arena and walls at 100 px/m, plus the margins.
  EXPECT_NEAR(img.cols, 310 + 2 * style.margin_px, 2);
  // Every target's colour is there (the active one full, the others pale but still near it
  // for blue and red; a disc of radius 0.15 m is about 700 px at this scale).
  for (const config::Target& t : config_->target()) {
    EXPECT_GT(
        CountNear(img, Info(t.colour()).rgb) +
            CountNear(img, {static_cast<uint8_t>(0.55 * Info(t.colour()).rgb[0] + 0.45 * 222),
                            static_cast<uint8_t>(0.55 * Info(t.colour()).rgb[1] + 0.45 * 222),
                            static_cast<uint8_t>(0.55 * Info(t.colour()).rgb[2] + 0.45 * 222)}),
        300)
        << Info(t.colour()).name;
  }
  // The robots' colours (bodies and trails).
  for (int r = 0; r < 3; ++r) {
    const cv::Scalar c = viz::RobotColour(r);
    EXPECT_GT(CountNear(img, {static_cast<uint8_t>(c[2]), static_cast<uint8_t>(c[1]),
                              static_cast<uint8_t>(c[0])}),
              100)
        << "robot " << r;
  }
  // The default is the last completed cycle.
  ASSERT_EQ(Render({*record_, "--out", Path("last.png")}), 0);
  EXPECT_FALSE(cv::imread(Path("last.png")).empty());
}

// What the read skipped (here a truncated last frame and an empty entry) is said on stderr, as
// `bioforage record` says it; the picture is still drawn.
TEST_F(WorldRenderTest, SkippedBytesAreWarnedAbout) {
  const std::string path = Path("cut.pb");
  const std::string empty_entry = FrameEntry(record::RecordEntry());
  testing::WriteFile(path, testing::ReadFile(*record_) + empty_entry + "BFR2\x10");
  ::testing::internal::CaptureStderr();
  const int code = Render({path, "--out", Path("cut.png"), "--px-per-m", "50"});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 0) << err;
  EXPECT_NE(err.find("bioforage render: warning: " + path), std::string::npos) << err;
  EXPECT_NE(err.find("skipped " + std::to_string(empty_entry.size() + 5) + " bytes"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("no kind this build knows"), std::string::npos) << err;
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
}

TEST_F(WorldRenderTest, DrawTopDownMarksTheActiveTarget) {
  viz::TopDownState state;
  state.poses = {{0.0, 0.0, 0.0}};
  const cv::Mat none = viz::DrawTopDown(*config_, state);
  state.active_target = 0;  // blue
  const cv::Mat blue = viz::DrawTopDown(*config_, state);
  const std::array<uint8_t, 3> rgb = Info(config::BLUE).rgb;
  EXPECT_EQ(CountNear(none, rgb), 0);
  EXPECT_GT(CountNear(blue, rgb), 1000);  // the disc is about 2800 px at 200 px/m
  EXPECT_EQ(none.size(), viz::TopDownSize(*config_, viz::TopDownStyle()));
  EXPECT_EQ(none.cols % 2, 0);
  EXPECT_EQ(none.rows % 2, 0);
}

void ExpectPlayableVideo(const std::string& path, const cv::Size& size) {
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened()) << path;
  cv::Mat frame;
  int frames = 0;
  cv::Mat first;
  while (cap.read(frame)) {
    if (frames == 0) first = frame.clone();
    ++frames;
  }
  EXPECT_GT(frames, 10);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.cols, size.width);
  EXPECT_EQ(first.rows, size.height);
  // Blue is active at the start of a cycle; lossy codecs keep it near its colour.
  EXPECT_GT(CountNear(first, Info(config::BLUE).rgb), 200) << path;
}

TEST_F(WorldRenderTest, RendersCyclesAsMp4AndAvi) {
  viz::TopDownStyle style;
  style.px_per_m = 100;
  const cv::Size size = viz::TopDownSize(*config_, style);
  const std::string mp4 = Path("run.mp4"), avi = Path("run.avi");
  ASSERT_EQ(Render({*record_, "--out", mp4, "--from", "1", "--to", "2", "--px-per-m", "100",
                    "--fps", "30", "--every", "4"}),
            0);
  ExpectPlayableVideo(mp4, size);
  ASSERT_EQ(Render({*record_, "--out", avi, "--cycle", "1", "--px-per-m", "100"}), 0);
  ExpectPlayableVideo(avi, size);
}

TEST_F(WorldRenderTest, BadInputExitsWithTwo) {
  const std::string png = Path("bad.png");
  EXPECT_EQ(Render({Path("missing.pb"), "--out", png}), kExitBadInput);
  testing::WriteFile(Path("text.pb"), "this is not a record\n");
  EXPECT_EQ(Render({Path("text.pb"), "--out", png}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", png, "--cycle", "99"}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", png, "--cycle", "0"}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", png, "--cycle", "x"}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", png, "--frobnicate", "1"}), kExitBadInput);
  EXPECT_EQ(Render({*record_}), kExitBadInput);
  EXPECT_EQ(Render({"--out", png}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", Path("x.gif")}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", Path("x.mp4"), "--from", "2", "--to", "1"}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", Path("x.mp4"), "--to", "9"}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", png, "--from", "1"}), kExitBadInput);
  EXPECT_EQ(Render({*record_, "--out", png, "--cycle", "1", "--fps", "-3"}), kExitBadInput);
  EXPECT_FALSE(std::filesystem::exists(png));
  // A record that is only a header has nothing to draw.
  {
    RecordWriter w(Path("empty.pb"));
    record::RecordEntry e;
    *e.mutable_header()->mutable_config() = *config_;
    w.Write(e);
  }
  EXPECT_EQ(Render({Path("empty.pb"), "--out", png}), kExitBadInput);
  // A write failure is not bad input.
  EXPECT_EQ(Render({*record_, "--out", Path("no/such/dir/x.png")}), 1);
}

}  // namespace
}  // namespace bioforage::world
