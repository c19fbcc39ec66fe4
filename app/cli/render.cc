// bioforage render RECORD --out FILE [--cycle K | --from K1 --to K2] [--fps N] [--px-per-m N]
//                  [--every N]
//
// Draws a recorded run top-down (world/topdown.h): a PNG of the arena at the end of one cycle
// with that cycle's trails, or a video (.mp4 with the mp4v codec, .avi with MJPG) over a range of
// cycles, one frame per recorded pose (or every N-th), the trails restarting at each cycle.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "core/colours.h"
#include "core/config.h"
#include "core/record_io.h"
#include "viz/topdown.h"

namespace bioforage::cli {
namespace {

constexpr char kUsage[] =
    "usage: bioforage render RECORD --out FILE [--cycle K | --from K1 --to K2]\n"
    "                        [--fps N] [--px-per-m N] [--every N]\n"
    "  RECORD        a run record (DIR/run.pb)\n"
    "  --out FILE    .png: the arena at the end of cycle K with that cycle's trails;\n"
    "                .mp4 (mp4v) or .avi (MJPG): a video over cycles K1..K2\n"
    "  --cycle K     the cycle to draw (1-based; default: the last completed one)\n"
    "  --from, --to  the cycles of a video (default: all)\n"
    "  --fps N       video frames per second (default 25)\n"
    "  --px-per-m N  scale (default 200)\n"
    "  --every N     video: one frame every N recorded poses (default 1)\n";

int BadInput(const std::string& message) {
  std::fprintf(stderr, "bioforage render: %s\n", message.c_str());
  return kExitBadInput;
}

bool ParseInt(const std::string& text, long long lo, long long hi, long long* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi) return false;
  *out = v;
  return true;
}

bool ParseDouble(const std::string& text, double lo, double hi, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !(v >= lo && v <= hi)) return false;
  *out = v;
  return true;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Record {
  config::Experiment config;
  std::vector<record::Poses> poses;
  std::vector<record::Cycle> cycles;  // in cycle order
  std::vector<record::Retrieval> retrievals;
};

// Cycle k (1-based) covers the poses with tick in (T[k-1], T[k]], T being the Rw ticks; the
// cycle after the last Rw, if poses follow it, is the incomplete cycle N + 1.
struct Cycles {
  std::vector<int64_t> rw_tick;  // rw_tick[k - 1] = tick of Rw k
  int complete = 0;
  int available = 0;
  int64_t Begin(int k) const {  // exclusive
    return k <= 1 ? std::numeric_limits<int64_t>::min() : rw_tick[k - 2];
  }
  int64_t End(int k) const {  // inclusive
    return k <= complete ? rw_tick[k - 1] : std::numeric_limits<int64_t>::max();
  }
};

Cycles CountCycles(const Record& rec) {
  Cycles c;
  for (const record::Cycle& cy : rec.cycles) c.rw_tick.push_back(cy.tick());
  c.complete = static_cast<int>(c.rw_tick.size());
  c.available = c.complete;
  const int64_t last = c.complete > 0 ? c.rw_tick.back() : std::numeric_limits<int64_t>::min();
  for (const record::Poses& p : rec.poses) {
    if (p.tick() > last) {
      c.available = c.complete + 1;
      break;
    }
  }
  return c;
}

std::string Caption(const Record& rec, const Cycles& cycles, int k, const record::Poses& at,
                    const std::vector<int>& retrieved_by) {
  const config::Experiment& cfg = rec.config;
  char head[256];
  std::snprintf(head, sizeof(head), "%s %s | seed %llu | %d robots | cycle %d/%d%s | t %.1f s",
                cfg.arena().name().c_str(), cfg.arena().arena_class().c_str(),
                static_cast<unsigned long long>(cfg.seed()), cfg.robots(), k, cycles.complete,
                k > cycles.complete ? " (incomplete)" : "", at.sim_time());
  std::string text = head;
  std::string takers;
  for (size_t i = 0; i < retrieved_by.size(); ++i) {
    if (retrieved_by[i] < 0) continue;
    const int colour = cfg.target(static_cast<int>(i)).colour();
    takers += std::string(takers.empty() ? "" : " ") + Letter(colour) + ":" +
              std::to_string(retrieved_by[i]);
  }
  if (!takers.empty()) text += " | " + takers;
  return text;
}

// Draws cycles [k1, k2]; calls emit for each frame (every pose, or every `every`-th and the
// cycle's last, when `all_frames`; otherwise only the cycle's last pose).
template <typename Emit>
void Frames(const Record& rec, const Cycles& cycles, int k1, int k2, bool all_frames, int every,
            const viz::TopDownStyle& style, Emit emit) {
  const config::Experiment& cfg = rec.config;
  const int n = cfg.robots();
  for (int k = k1; k <= k2; ++k) {
    const int64_t begin = cycles.Begin(k), end = cycles.End(k);
    viz::TopDownState state;
    state.trails.assign(n, {});
    state.alive.assign(n, true);
    state.poses.assign(n, Pose2{});
    state.retrieved_by.assign(cfg.target_size(), -1);
    // The trail starts where the robot was when the cycle began.
    const record::Poses* before = nullptr;
    std::vector<const record::Poses*> in;
    for (const record::Poses& p : rec.poses) {
      if (p.tick() <= begin) before = &p;
      if (p.tick() > begin && p.tick() <= end) in.push_back(&p);
    }
    if (in.empty()) continue;
    if (before != nullptr) {
      for (const record::RobotPose& rp : before->robot()) {
        if (rp.robot_id() >= 0 && rp.robot_id() < n) {
          state.trails[rp.robot_id()].push_back({rp.x(), rp.y()});
        }
      }
    }
    size_t next_retrieval = 0;
    std::vector<const record::Retrieval*> taken;
    for (const record::Retrieval& r : rec.retrievals) {
      if (r.cycle() == k - 1) taken.push_back(&r);
    }
    for (size_t i = 0; i < in.size(); ++i) {
      const record::Poses& p = *in[i];
      for (const record::RobotPose& rp : p.robot()) {
        if (rp.robot_id() < 0 || rp.robot_id() >= n) continue;
        state.poses[rp.robot_id()] = {rp.x(), rp.y(), rp.theta()};
        state.alive[rp.robot_id()] = !rp.has_alive() || rp.alive();
        state.trails[rp.robot_id()].push_back({rp.x(), rp.y()});
      }
      while (next_retrieval < taken.size() && taken[next_retrieval]->tick() <= p.tick()) {
        const record::Retrieval& r = *taken[next_retrieval++];
        if (r.target() >= 0 && r.target() < cfg.target_size()) {
          state.retrieved_by[r.target()] = r.robot_id();
        }
      }
      const bool last = i + 1 == in.size();
      if (!last && (!all_frames || i % every != 0)) continue;
      state.active_target = p.active_target();
      state.caption = Caption(rec, cycles, k, p, state.retrieved_by);
      emit(viz::DrawTopDown(cfg, state, style));
    }
  }
}

}  // namespace

int RenderMain(int argc, char** argv) {
  std::string record_path, out;
  long long cycle = 0, from = 0, to = 0, every = 1;
  double fps = 25.0, px_per_m = 200.0;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg.rfind("--", 0) != 0) {
      if (!record_path.empty()) return BadInput("more than one record given: " + arg);
      record_path = arg;
      continue;
    }
    std::string value;
    const size_t eq = arg.find('=');
    if (eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    } else if (i + 1 < argc) {
      value = argv[++i];
    } else {
      return BadInput(arg + " needs a value\n" + kUsage);
    }
    constexpr long long kMax = std::numeric_limits<int>::max();
    if (arg == "--out") {
      out = value;
    } else if (arg == "--cycle") {
      if (!ParseInt(value, 1, kMax, &cycle)) return BadInput("--cycle wants a cycle >= 1");
    } else if (arg == "--from") {
      if (!ParseInt(value, 1, kMax, &from)) return BadInput("--from wants a cycle >= 1");
    } else if (arg == "--to") {
      if (!ParseInt(value, 1, kMax, &to)) return BadInput("--to wants a cycle >= 1");
    } else if (arg == "--fps") {
      if (!ParseDouble(value, 0.1, 1000, &fps)) return BadInput("--fps wants 0.1 .. 1000");
    } else if (arg == "--px-per-m") {
      if (!ParseDouble(value, 10, 2000, &px_per_m)) return BadInput("--px-per-m wants 10 .. 2000");
    } else if (arg == "--every") {
      if (!ParseInt(value, 1, kMax, &every)) return BadInput("--every wants N >= 1");
    } else {
      return BadInput("unknown flag " + arg + "\n" + kUsage);
    }
  }
  if (record_path.empty()) return BadInput(std::string("no record given\n") + kUsage);
  if (out.empty()) return BadInput(std::string("--out FILE is required\n") + kUsage);
  const std::string ext = Lower(std::filesystem::path(out).extension().string());
  const bool png = ext == ".png";
  const bool video = ext == ".mp4" || ext == ".avi";
  if (!png && !video) return BadInput("--out must end in .png, .mp4 or .avi: " + out);
  if (cycle > 0 && (from > 0 || to > 0)) return BadInput("give --cycle or --from/--to, not both");
  if (png && (from > 0 || to > 0)) return BadInput("--from/--to make a video; use --cycle K");

  Record rec;
  bool have_header = false;
  try {
    ReadRecord(record_path, [&](const record::RecordEntry& e) {
      switch (e.entry_case()) {
        case record::RecordEntry::kHeader:
          if (!have_header) rec.config = e.header().config();
          have_header = true;
          break;
        case record::RecordEntry::kPoses:
          rec.poses.push_back(e.poses());
          break;
        case record::RecordEntry::kCycle:
          rec.cycles.push_back(e.cycle());
          break;
        case record::RecordEntry::kRetrieval:
          rec.retrievals.push_back(e.retrieval());
          break;
        default:
          break;
      }
    });
  } catch (const std::exception& e) {
    return BadInput(e.what());
  }
  if (!have_header) return BadInput(record_path + " has no header");
  try {
    ValidateExperiment(rec.config, record_path + " (header config)");
  } catch (const ConfigError& e) {
    return BadInput(e.what());
  }
  const Cycles cycles = CountCycles(rec);
  if (cycles.available == 0) return BadInput(record_path + " has no poses to draw");
  auto check = [&](long long k, const char* what) {
    if (k > cycles.available) {
      BadInput(std::string(what) + " " + std::to_string(k) + " is out of range: " + record_path +
               " has cycles 1.." + std::to_string(cycles.available) +
               (cycles.available > cycles.complete ? " (the last incomplete)" : ""));
      return false;
    }
    return true;
  };
  viz::TopDownStyle style;
  style.px_per_m = px_per_m;

  if (png) {
    const int k = cycle > 0 ? static_cast<int>(cycle) : std::max(cycles.complete, 1);
    if (!check(k, "cycle")) return kExitBadInput;
    cv::Mat last;
    Frames(rec, cycles, k, k, false, 1, style, [&](const cv::Mat& img) { last = img; });
    if (last.empty()) return BadInput("cycle " + std::to_string(k) + " has no poses");
    try {
      if (!cv::imwrite(out, last)) {
        std::fprintf(stderr, "bioforage render: cannot write %s\n", out.c_str());
        return 1;
      }
    } catch (const cv::Exception& e) {
      std::fprintf(stderr, "bioforage render: cannot write %s: %s\n", out.c_str(), e.what());
      return 1;
    }
    std::printf("wrote %s (cycle %d, %dx%d px)\n", out.c_str(), k, last.cols, last.rows);
    return 0;
  }

  int k1 = 1, k2 = cycles.available;
  if (cycle > 0) k1 = k2 = static_cast<int>(cycle);
  if (from > 0) k1 = static_cast<int>(from);
  if (to > 0) k2 = static_cast<int>(to);
  if (!check(k1, "--from") || !check(k2, "--to")) return kExitBadInput;
  if (k1 > k2)
    return BadInput("--from " + std::to_string(k1) + " is after --to " + std::to_string(k2));
  const bool mp4 = ext == ".mp4";
  const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                         : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  const cv::Size size = viz::TopDownSize(rec.config, style);
  cv::VideoWriter writer;
  try {
    writer.open(out, cv::CAP_FFMPEG, fourcc, fps, size);
    if (!writer.isOpened()) writer.open(out, fourcc, fps, size);
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "bioforage render: %s\n", e.what());
  }
  if (!writer.isOpened()) {
    std::fprintf(stderr,
                 "bioforage render: cannot open a video writer for %s with the %s codec: this "
                 "OpenCV has no encoder for it%s\n",
                 out.c_str(), mp4 ? "mp4v" : "MJPG",
                 mp4 ? "; try --out with .avi (MJPG), or render PNGs" : "; try .mp4");
    return 1;
  }
  long long frames = 0;
  Frames(rec, cycles, k1, k2, true, static_cast<int>(every), style, [&](const cv::Mat& img) {
    writer.write(img);
    ++frames;
  });
  writer.release();
  std::error_code ec;
  if (frames == 0 || !std::filesystem::exists(out, ec) ||
      std::filesystem::file_size(out, ec) == 0) {
    std::fprintf(stderr, "bioforage render: the video writer produced no file at %s\n",
                 out.c_str());
    return 1;
  }
  std::printf("wrote %s (cycles %d..%d, %lld frames at %.3g fps, %dx%d px)\n", out.c_str(), k1, k2,
              frames, fps, size.width, size.height);
  return 0;
}

}  // namespace bioforage::cli
