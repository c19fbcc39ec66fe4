// A real small `bioforage run`, then `bioforage report RUN_DIR` (the single-run report) and
// `bioforage report DIR` (the campaign report of the same run): each writes report.md and a
// self-contained report.html whose embedded images are the PNG files themselves. The pages are
// then opened in Debian's headless Chromium from file:// (no network): the screenshot is not
// blank and shows the images' colours, the DOM holds the tables and the images, and the page
// logs no console error. Skipped, with a message, only when /usr/bin/chromium is not installed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

namespace fs = std::filesystem;
using testing::BinDir;
using testing::ReadFile;
using testing::RunCommand;
using testing::ScratchDir;

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr double kRunDeadlineS = 240;     // the run (a few seconds here)
constexpr double kReportDeadlineS = 200;  // the report with its plots
constexpr double kBrowserDeadlineS = 90;  // one headless Chromium page

std::string Quote(const std::string& s) { return "'" + s + "'"; }

int Bioforage(const std::vector<std::string>& args, const std::string& log, double seconds) {
  std::string command = BinDir() + "/bioforage";
  for (const std::string& a : args) command += " " + Quote(a);
  return RunCommand(command, log, seconds);
}

// The bytes of RFC 4648 base64 text (no whitespace); throws on a bad character.
std::string DecodeBase64(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    throw std::runtime_error(std::string("bad base64 character ") + c);
  };
  std::string out;
  uint32_t bits = 0;
  int n = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<uint32_t>(value(c));
    if ((n += 6) >= 8) {
      n -= 8;
      out += static_cast<char>((bits >> n) & 0xff);
    }
  }
  return out;
}

// The files of report.md's images (![caption](FILE)), in order.
std::vector<std::string> ImageFiles(const std::string& markdown) {
  std::vector<std::string> files;
  for (size_t p = markdown.find("]("); p != std::string::npos; p = markdown.find("](", p + 1)) {
    const size_t end = markdown.find(')', p);
    files.push_back(markdown.substr(p + 2, end - p - 2));
  }
  return files;
}

// The payloads of the page's data: URIs, in order.
std::vector<std::string> DataUris(const std::string& html) {
  std::vector<std::string> out;
  const std::string mark = "src=\"data:image/png;base64,";
  for (size_t p = html.find(mark); p != std::string::npos; p = html.find(mark, p + 1)) {
    const size_t begin = p + mark.size();
    out.push_back(html.substr(begin, html.find('"', begin) - begin));
  }
  return out;
}

// Every image of report.md is embedded in report.html, byte for byte, and decodes.
void ExpectImagesEmbedded(const std::string& dir, size_t expected) {
  const std::vector<std::string> files = ImageFiles(ReadFile(dir + "/report.md"));
  const std::string html = ReadFile(dir + "/report.html");
  const std::vector<std::string> uris = DataUris(html);
  ASSERT_EQ(files.size(), expected) << dir << "/report.md";
  ASSERT_EQ(uris.size(), files.size()) << "one data: URI per image of report.md";
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string bytes = DecodeBase64(uris[i]);
    EXPECT_EQ(bytes, ReadFile(dir + "/" + files[i])) << files[i] << " embedded as it is";
    const cv::Mat img =
        cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << files[i] << " does not decode";
    EXPECT_GT(img.cols, 100);
    EXPECT_GT(img.rows, 100);
  }
  EXPECT_EQ(html.find("<script"), std::string::npos) << "the page needs no script";
  EXPECT_EQ(html.find("http://"), std::string::npos) << "no external resource";
  EXPECT_EQ(html.find("https://"), std::string::npos) << "no external resource";
}

// Headless Chromium with a fresh profile, off the network, on file://PAGE; `mode` is
// "--screenshot=FILE" or "--dump-dom"; stdout to `out`, stderr (the browser's log with the
// page's console) to `log`. Its exit code.
int Chromium(const std::string& page, const std::string& mode, const std::string& out,
             const std::string& log, const std::string& profile) {
  const std::string command =
      std::string(kChromium) +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --enable-logging=stderr --v=0 --user-data-dir=" +
      Quote(profile) + " --window-size=1200,2000 " + mode + " " + Quote("file://" + page) + " > " +
      Quote(out) + " 2> " + Quote(log);
  return RunCommand(command, "", kBrowserDeadlineS);
}

// The page's console messages in Chromium's log (it logs each as "INFO:CONSOLE(...)" or
// "INFO:CONSOLE:N", whatever its level; the page has no script, so any is an error), uncaught
// exceptions and refused loads.
std::vector<std::string> ConsoleErrors(const std::string& log) {
  std::vector<std::string> errors;
  size_t begin = 0;
  while (begin < log.size()) {
    size_t end = log.find('\n', begin);
    if (end == std::string::npos) end = log.size();
    const std::string line = log.substr(begin, end - begin);
    if (line.find("Uncaught") != std::string::npos || line.find(":CONSOLE") != std::string::npos ||
        line.find("Failed to load resource") != std::string::npos ||
        line.find("Not allowed to load") != std::string::npos) {
      errors.push_back(line);
    }
    begin = end + 1;
  }
  return errors;
}

class ReportHtmlTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDir("int-report-html");
    run_dir_ = scratch_->path() + "/runs/one";  // a campaign folder of one run
    const std::string log = scratch_->path() + "/run.log";
    run_rc_ = Bioforage({"run", "--robots", "3", "--cycles", "6", "--seed", "2", "--out", run_dir_,
                         "--domain", std::to_string(testing::UniqueDomain()), "--quiet"},
                        log, kRunDeadlineS);
    run_log_ = ReadFile(log);
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(run_rc_, 0) << run_log_; }

  // `bioforage report ARGS` into the run's log folder; its exit code.
  static int Report(const std::vector<std::string>& args, std::string* log_text) {
    const std::string log = scratch_->path() + "/report.log";
    std::vector<std::string> all = {"report"};
    all.insert(all.end(), args.begin(), args.end());
    const int rc = Bioforage(all, log, kReportDeadlineS);
    *log_text = ReadFile(log);
    return rc;
  }

  static ScratchDir* scratch_;
  static std::string run_dir_;
  static int run_rc_;
  static std::string run_log_;
};

ScratchDir* ReportHtmlTest::scratch_ = nullptr;
std::string ReportHtmlTest::run_dir_;
int ReportHtmlTest::run_rc_ = -1;
std::string ReportHtmlTest::run_log_;

TEST_F(ReportHtmlTest, SingleRunReportWritesPicturesAndAPageWithThemEmbedded) {
  std::string log;
  ASSERT_EQ(Report({run_dir_}, &log), 0) << log;
  for (const char* f : {"thresholds.png", "rw_time.png", "topdown.png", "report.md", "report.html",
                        "run_data.json"}) {
    EXPECT_TRUE(fs::is_regular_file(run_dir_ + "/" + f)) << f << "\n" << log;
  }
  const std::string md = ReadFile(run_dir_ + "/report.md");
  EXPECT_NE(md.find("# Run report: one"), std::string::npos) << md;
  EXPECT_NE(md.find("| Robot |"), std::string::npos) << "the thresholds table\n" << md;
  EXPECT_NE(md.find("| Rw time (s) |"), std::string::npos) << md;
  EXPECT_EQ(md.find("missing"), std::string::npos) << md;
  ExpectImagesEmbedded(run_dir_, 3);
}

TEST_F(ReportHtmlTest, TheRunReportNeedsNoPython) {
  // One run's pictures are drawn in C++: an interpreter that does not exist changes nothing.
  std::string log;
  const std::string out = scratch_->path() + "/no-python";
  ASSERT_EQ(Report({run_dir_, "--out", out, "--python", "/nonexistent/python3"}, &log), 0) << log;
  for (const char* f : {"thresholds.png", "rw_time.png", "topdown.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out + "/" + f)) << f << "\n" << log;
  }
  EXPECT_EQ(ReadFile(out + "/report.md").find("missing"), std::string::npos);
  ExpectImagesEmbedded(out, 3);
}

TEST_F(ReportHtmlTest, WithoutPythonTheCampaignReportNamesThePackages) {
  std::string log;
  const std::string out = scratch_->path() + "/campaign-no-python";
  EXPECT_EQ(Report({scratch_->path(), "--out", out, "--python", "/nonexistent/python3"}, &log), 1)
      << log;
  const std::string md = ReadFile(out + "/report.md");
  EXPECT_NE(md.find("/nonexistent/python3"), std::string::npos) << md;
  EXPECT_NE(md.find("python3-matplotlib"), std::string::npos) << md;
}

TEST_F(ReportHtmlTest, CampaignReportHasAPageToo) {
  std::string log;
  const std::string out = scratch_->path() + "/campaign-report";
  ASSERT_EQ(Report({scratch_->path(), "--out", out}, &log), 0) << log;
  EXPECT_NE(ReadFile(out + "/report.md").find("# Campaign report"), std::string::npos);
  ExpectImagesEmbedded(out, 4);
}

TEST_F(ReportHtmlTest, HeadlessChromiumRendersTheRunPage) {
  std::string log;
  ASSERT_EQ(Report({run_dir_}, &log), 0) << log;
  if (::access(kChromium, X_OK) != 0) {
    GTEST_SKIP() << kChromium << " is not installed (apt-get install chromium; scripts/deps "
                 << "browser installs it): the page was not opened in a browser";
  }
  const std::string page = fs::absolute(run_dir_ + "/report.html").string();
  const std::string shot = scratch_->path() + "/shot.png";
  const std::string browser_log = scratch_->path() + "/chromium.log";
  {
    ScratchDir profile("int-report-html-profile");
    ASSERT_EQ(Chromium(page, "--screenshot=" + shot, scratch_->path() + "/shot.out", browser_log,
                       profile.path()),
              0)
        << ReadFile(browser_log);
  }
  const cv::Mat img = cv::imread(shot, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << shot << " is not a PNG\n" << ReadFile(browser_log);
  EXPECT_EQ(img.cols, 1200);
  EXPECT_EQ(img.rows, 2000);
  std::set<int> colours;
  for (int y = 0; y < img.rows; y += 2) {
    for (int x = 0; x < img.cols; x += 2) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
    }
  }
  EXPECT_GT(colours.size(), 200u) << "the screenshot is (nearly) one colour";
  // The page's own text, tables and style are grey on white: saturated pixels come from the
  // plots' coloured lines and the robots of the top-down picture, so they show the images drew.
  cv::Mat hsv;
  cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
  std::vector<cv::Mat> channels;
  cv::split(hsv, channels);
  const int saturated = cv::countNonZero((channels[1] > 120) & (channels[2] > 80));
  EXPECT_GT(saturated, 5000) << "no image content in the screenshot " << shot;
  EXPECT_TRUE(ConsoleErrors(ReadFile(browser_log)).empty())
      << ConsoleErrors(ReadFile(browser_log)).front();

  const std::string dom = scratch_->path() + "/dom.html";
  {
    ScratchDir profile("int-report-html-profile");
    ASSERT_EQ(Chromium(page, "--dump-dom", dom, browser_log, profile.path()), 0)
        << ReadFile(browser_log);
  }
  const std::string text = ReadFile(dom);
  EXPECT_NE(text.find("<th>Robot</th>"), std::string::npos) << text.substr(0, 2000);
  EXPECT_NE(text.find("<th>Measure</th>"), std::string::npos);
  size_t tables = 0, images = 0;
  for (size_t p = text.find("<table"); p != std::string::npos; p = text.find("<table", p + 1)) {
    ++tables;
  }
  for (size_t p = text.find("<img"); p != std::string::npos; p = text.find("<img", p + 1)) {
    ++images;
  }
  EXPECT_EQ(tables, 2u);
  EXPECT_EQ(images, 3u);
  const std::vector<std::string> errors = ConsoleErrors(ReadFile(browser_log));
  EXPECT_TRUE(errors.empty()) << errors.front();
}

}  // namespace
}  // namespace bioforage
