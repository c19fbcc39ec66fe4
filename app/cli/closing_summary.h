// The closing summary of `bioforage run`: a few lines a person reads at the end, made from the
// run's summary.json only (never from the launcher's observer): the solution in the paper's
// notation and the cycle it emerged at, each robot's final thresholds against I_ina, Rw time,
// space and distance early against late, and where the files are.
#ifndef BIOFORAGE_CLI_CLOSING_SUMMARY_H_
#define BIOFORAGE_CLI_CLOSING_SUMMARY_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace bioforage::cli {

// What the end of the run drew: the files written (full paths or names), or why none were.
struct RunPictures {
  std::vector<std::string> files;
  std::string error;  // empty when drawing succeeded
};

// The cycles compared as "early" and "late": the first and the last min(10, K / 2) of K.
int EarlyLateWindow(int cycles);

// The closing summary of the run in `run_dir` whose summary.json is `summary` (keys in
// docs/outputs.md); ends with a newline. A pure function: same summary, same text.
std::string ClosingSummary(const nlohmann::json& summary, const std::string& run_dir,
                           const RunPictures& pictures);

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_CLOSING_SUMMARY_H_
