// One real `bioforage run`, then `bioforage report` on it (the built binary, which finds the
// plotting script in the build tree's share/bioforage and runs the configured Python): the
// run's summary.json and cycles.jsonl (supervisor/run_log.cc) and the report's per-run measures
// (app/runs/measures.cc) give the same D(k) series and the same rise times, because both
// are metrics::DiversityOverCycles; report.md, report_data.json and the plots agree with them.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/report/plots.h"
#include "app/runs/measures.h"
#include "app/runs/records.h"
#include "core/metrics.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::BinDir;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;
using Json = nlohmann::json;

constexpr int kCycles = 20;
constexpr double kRunDeadlineS = 300;     // the run (about 20 s here)
constexpr double kReportDeadlineS = 200;  // the report with its plots

// `bioforage ARGS...` to completion in its own process group (testing::RunCommand: killed at
// the deadline, nothing left behind); its exit code, or kTimedOut.
int Bioforage(const std::vector<std::string>& args, const std::string& log, double seconds) {
  std::string command = BinDir() + "/bioforage";
  for (const std::string& a : args) command += " '" + a + "'";
  return bioforage::testing::RunCommand(command, log, seconds);
}

std::vector<double> Doubles(const Json& array) { return array.get<std::vector<double>>(); }

// D(k) (or CasteDiversity, `key`), k = 0 .. K: summary.json's start, then each cycles.jsonl line.
std::vector<double> Series(const Json& summary, const std::vector<Json>& lines, const char* start,
                           const char* key) {
  std::vector<double> out = {summary.at("diversity").at(start).get<double>()};
  for (const Json& line : lines) out.push_back(line.at(key).get<double>());
  return out;
}

TEST(IntegrationReport, SummaryAndReportGiveTheSameDiversityAndRiseTime) {
  ScratchDir dir("int-report");
  const std::string run_dir = dir.path() + "/runs/one";  // a campaign folder of one run
  ASSERT_EQ(Bioforage({"run", "--robots", "3", "--cycles", std::to_string(kCycles), "--seed", "1",
                       "--alpha", "0.5", "--out", run_dir, "--domain",
                       std::to_string(bioforage::testing::UniqueDomain()), "--quiet"},
                      dir.path() + "/run.log", kRunDeadlineS),
            0)
      << ReadFile(dir.path() + "/run.log");

  const Json summary = Json::parse(ReadFile(run_dir + "/summary.json"));
  const RunRecord record = ReadRunRecord(run_dir + "/run.pb");
  const RunMetrics m = AnalyseRun(record);
  ASSERT_EQ(summary.at("cycles_completed"), kCycles);
  ASSERT_TRUE(m.has_telemetry) << "the agents' thresholds were recorded";
  ASSERT_EQ(summary.at("files").at("cycles"), "cycles.jsonl");
  std::vector<Json> lines;
  std::istringstream jsonl(ReadFile(run_dir + "/cycles.jsonl"));
  for (std::string l; std::getline(jsonl, l);) lines.push_back(Json::parse(l));
  ASSERT_EQ(lines.size(), static_cast<size_t>(kCycles)) << "a line per Rw";
  const std::vector<double> d = Series(summary, lines, "start", "diversity");
  EXPECT_EQ(d, m.diversity);  // exactly: the JSON doubles round-trip
  EXPECT_EQ(Series(summary, lines, "caste_start", "caste_diversity"), m.caste_diversity);
  EXPECT_EQ(summary.at("diversity").at("rise_time_cycles"), m.diversity_rise);
  EXPECT_EQ(summary.at("diversity").at("caste_rise_time_cycles"), m.caste_diversity_rise);
  EXPECT_EQ(summary.at("solution"), m.solution_string);
  ASSERT_FALSE(m.specialisation.empty());
  // The supervisor's live S is the in-window figure (the last window against its own solution);
  // the report's S(w) is measured before the held-out window (docs/model.md). Over 20 cycles
  // both take the solution from the last 10.
  const size_t n = record.cycles.size();
  const std::vector<double> in_window = metrics::SpecialisationIndex(
      record.cycles, metrics::SolutionAt(record.cycles, 3, n), metrics::SolutionWindow(n));
  ASSERT_FALSE(in_window.empty());
  EXPECT_EQ(summary.at("specialisation").at("latest").get<double>(), in_window.back());
  EXPECT_EQ(lines.back().at("specialisation").get<double>(), in_window.back());
  EXPECT_EQ(m.specialisation.size(), n - 2 * static_cast<size_t>(m.window) + 1);
  EXPECT_EQ(lines.back().at("solution"), m.solution_string);
  EXPECT_EQ(summary.at("social_entropy_bits").get<double>(), m.solution_entropy);

  // The report, from another working directory: the same numbers in report.md and the data.
  const std::string log = dir.path() + "/report.log";
  ASSERT_EQ(Bioforage({"report", dir.path()}, log, kReportDeadlineS), 0) << ReadFile(log);
  const std::string md = ReadFile(dir.path() + "/report.md");
  const std::string rise =
      m.diversity_rise >= 0 ? std::to_string(m.diversity_rise) : "n/a (never rose)";
  EXPECT_NE(md.find("| one | " + std::to_string(kCycles) + " | `" + m.solution_string + "` | "),
            std::string::npos)
      << md;
  EXPECT_NE(md.find(" | " + rise + " | "), std::string::npos) << md;
  const Json data = Json::parse(ReadFile(dir.path() + "/report_data.json"));
  int groups_with_the_run = 0;
  for (const Json& g : data.at("groups")) {
    if (g.at("runs") != 1) continue;
    ++groups_with_the_run;
    EXPECT_EQ(Doubles(g.at("d_mean")), d);
    if (m.diversity_rise >= 0) {
      EXPECT_EQ(Doubles(g.at("rise")), std::vector<double>{1.0 * m.diversity_rise});
    }
  }
  EXPECT_EQ(groups_with_the_run, 1);
  for (const std::string& png : report::PlotFiles()) {
    EXPECT_GT(fs::file_size(fs::path(dir.path()) / png), 1000u) << png;
    EXPECT_NE(md.find("](" + png + ")"), std::string::npos) << png;
  }
  EXPECT_EQ(md.find("Plots missing"), std::string::npos) << md;
}

}  // namespace
}  // namespace bioforage::campaign
