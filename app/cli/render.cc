// bioforage render RECORD --out FILE [--cycle K | --from K1 --to K2] [--fps N] [--px-per-m N]
//                  [--every N]
//
// Draws a recorded run top-down (world/topdown.h): a PNG of the arena at the end of one cycle
// with that cycle's trails, or a video (.mp4 with the mp4v codec, .avi with MJPG) over a range of
// cycles, one frame per recorded pose (or every N-th), the trails restarting at each cycle.
#include <cstdio>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#if BIOFORAGE_HAVE_VIDEOIO
#include <opencv2/videoio.hpp>
#endif
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "core/record_io.h"
#include "process/flags.h"
#include "viz/record_frames.h"
#include "viz/topdown.h"

namespace bioforage::cli {
namespace {

int BadInput(const std::string& message) {
  std::fprintf(stderr, "bioforage render: %s\n", message.c_str());
  return kExitBadInput;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct RenderFlags {
  std::string record_path;
  std::string out;
  int cycle = 0, from = 0, to = 0, every = 1;
  double fps = 25.0, px_per_m = 200.0;
};

void AddRenderFlags(flags::App& app, RenderFlags* f) {
  constexpr int kMax = std::numeric_limits<int>::max();
  app.add_option("RECORD", f->record_path, "A run record (DIR/run.pb)")
      ->required()
      ->type_name("FILE");
  app.add_option("--out", f->out,
                 ".png: the arena at the end of cycle K with that cycle's trails; .mp4 (mp4v) or "
                 ".avi (MJPG): a video over cycles K1..K2")
      ->required()
      ->type_name("FILE");
  auto* cycle = app.add_option("--cycle", f->cycle, "The cycle to draw (1-based)")
                    ->type_name("K")
                    ->check(flags::Range(1, kMax))
                    ->default_str("the last completed one");
  auto* from = app.add_option("--from", f->from, "The first cycle of a video")
                   ->type_name("K1")
                   ->check(flags::Range(1, kMax))
                   ->default_str("1");
  auto* to = app.add_option("--to", f->to, "The last cycle of a video")
                 ->type_name("K2")
                 ->check(flags::Range(1, kMax))
                 ->default_str("the last one");
  cycle->excludes(from)->excludes(to);
  app.add_option("--fps", f->fps, "Video frames per second")
      ->type_name("N")
      ->check(flags::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--px-per-m", f->px_per_m, "Scale (pixels per metre)")
      ->type_name("N")
      ->check(flags::Range(10.0, 2000.0))
      ->capture_default_str();
  app.add_option("--every", f->every, "Video: one frame every N recorded poses")
      ->type_name("N")
      ->check(flags::Range(1, kMax))
      ->capture_default_str();
  app.footer("Exit codes: 0 written, 1 cannot write, 2 bad input (flags, record, cycle range).");
}

// Empty if cycle k can be drawn, else why not.
std::string OutOfRange(const viz::Cycles& cycles, long long k, const char* what,
                       const std::string& path) {
  if (k <= cycles.available) return "";
  return std::string(what) + " " + std::to_string(k) + " is out of range: " + path +
         " has cycles 1.." + std::to_string(cycles.available) +
         (cycles.available > cycles.complete ? " (the last incomplete)" : "");
}

// The cycles drawn, [k1, k2]: --cycle K (default the last complete one) for a picture,
// --from/--to (default all) or --cycle for a video.
viz::CycleRange Drawn(const RenderFlags& f, const viz::Cycles& cycles, bool png) {
  if (png) {
    const int k = f.cycle > 0 ? f.cycle : std::max(cycles.complete, 1);
    return {k, k};
  }
  viz::CycleRange r{1, cycles.available};
  if (f.cycle > 0) r.first = r.last = f.cycle;
  if (f.from > 0) r.first = f.from;
  if (f.to > 0) r.last = f.to;
  return r;
}

int WritePng(const RenderFlags& f, const viz::DrawnRecord& rec, const viz::Cycles& cycles, int k,
             const viz::TopDownStyle& style) {
  if (const std::string why = OutOfRange(cycles, k, "cycle", f.record_path); !why.empty()) {
    return BadInput(why);
  }
  const cv::Mat last = viz::DrawCycleEnd(rec, cycles, k, style);
  if (last.empty()) return BadInput("cycle " + std::to_string(k) + " has no poses");
  try {
    if (!cv::imwrite(f.out, last)) {
      std::fprintf(stderr, "bioforage render: cannot write %s\n", f.out.c_str());
      return kExitFailure;
    }
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "bioforage render: cannot write %s: %s\n", f.out.c_str(), e.what());
    return kExitFailure;
  }
  std::printf("wrote %s (cycle %d, %dx%d px)\n", f.out.c_str(), k, last.cols, last.rows);
  return kExitOk;
}

int WriteVideo(const RenderFlags& f, const viz::DrawnRecord& rec, const viz::Cycles& cycles,
               viz::CycleRange span, const viz::TopDownStyle& style, bool mp4) {
  const int k1 = span.first, k2 = span.last;
  for (const std::string& why : {OutOfRange(cycles, k1, "--from", f.record_path),
                                 OutOfRange(cycles, k2, "--to", f.record_path)}) {
    if (!why.empty()) return BadInput(why);
  }
  if (k1 > k2) {
    return BadInput("--from " + std::to_string(k1) + " is after --to " + std::to_string(k2));
  }
#if !BIOFORAGE_HAVE_VIDEOIO
  (void)rec, (void)style, (void)mp4;
  std::fprintf(stderr,
               "bioforage render: %s: this build has no OpenCV videoio, so it writes no video "
               "(scripts/deps video installs libopencv-videoio-dev; then rebuild); render PNGs "
               "with --cycle\n",
               f.out.c_str());
  return kExitFailure;
#else
  const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                         : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  const cv::Size size = viz::TopDownSize(rec.config, style);
  cv::VideoWriter writer;
  try {
    writer.open(f.out, cv::CAP_FFMPEG, fourcc, f.fps, size);
    if (!writer.isOpened()) writer.open(f.out, fourcc, f.fps, size);
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "bioforage render: %s\n", e.what());
  }
  if (!writer.isOpened()) {
    std::fprintf(stderr,
                 "bioforage render: cannot open a video writer for %s with the %s codec: this "
                 "OpenCV has no encoder for it%s\n",
                 f.out.c_str(), mp4 ? "mp4v" : "MJPG",
                 mp4 ? "; try --out with .avi (MJPG), or render PNGs" : "; try .mp4");
    return kExitFailure;
  }
  long long frames = 0;
  viz::DrawFrames(rec, cycles, k1, k2, true, f.every, style, [&](const cv::Mat& img) {
    writer.write(img);
    ++frames;
  });
  writer.release();
  std::error_code ec;
  if (frames == 0 || !std::filesystem::exists(f.out, ec) ||
      std::filesystem::file_size(f.out, ec) == 0) {
    std::fprintf(stderr, "bioforage render: the video writer produced no file at %s\n",
                 f.out.c_str());
    return kExitFailure;
  }
  std::printf("wrote %s (cycles %d..%d, %lld frames at %.3g fps, %dx%d px)\n", f.out.c_str(), k1,
              k2, frames, f.fps, size.width, size.height);
  return kExitOk;
#endif
}

int Render(const RenderFlags& f) {
  const std::string ext = Lower(std::filesystem::path(f.out).extension().string());
  const bool png = ext == ".png";
  const bool video = ext == ".mp4" || ext == ".avi";
  if (!png && !video) return BadInput("--out must end in .png, .mp4 or .avi: " + f.out);
  if (png && (f.from > 0 || f.to > 0)) return BadInput("--from/--to make a video; use --cycle K");
  // Two passes over the record: its cycles, then the poses of the cycles drawn only.
  viz::Cycles cycles;
  viz::DrawnRecord rec;
  viz::CycleRange span;
  try {
    cycles = viz::CountRecordCycles(f.record_path);
    if (cycles.available == 0) return BadInput(f.record_path + " has no poses to draw");
    span = Drawn(f, cycles, png);
    rec = viz::LoadDrawnRecord(f.record_path, span);
  } catch (const std::exception& e) {  // unreadable, not a record, a bad header config
    return BadInput(e.what());
  }
  if (rec.read.bytes_skipped > 0) {
    std::fprintf(stderr, "bioforage render: warning: %s\n",
                 DescribeSkipped(f.record_path, rec.read).c_str());
  }
  viz::TopDownStyle style;
  style.px_per_m = f.px_per_m;
  return png ? WritePng(f, rec, cycles, span.first, style)
             : WriteVideo(f, rec, cycles, span, style, ext == ".mp4");
}

}  // namespace

int RenderMain(int argc, char** argv) {
  flags::App app(
      "bioforage render: draws a recorded run top-down, a PNG of one cycle or a video over a "
      "range of cycles (one frame per recorded pose, the trails restarting at each cycle)",
      "bioforage render");
  CommonFlags common;
  AddCommonFlags(app, "bioforage render", &common);
  RenderFlags flags;
  AddRenderFlags(app, &flags);
  return RunApp(app, common, argc, argv, [&] { return Render(flags); });
}

}  // namespace bioforage::cli
