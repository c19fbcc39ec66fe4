// runs.csv, the campaign's table of runs (docs/outputs.md): written after every change, read
// back when a campaign resumes and by tests. The one CSV reader and writer of the tools.
#ifndef BIOFORAGE_APP_CAMPAIGN_RUNS_CSV_H_
#define BIOFORAGE_APP_CAMPAIGN_RUNS_CSV_H_

#include <map>
#include <string>
#include <vector>

#include "app/campaign/spec.h"
#include "app/runs/measures.h"
#include "core/metrics.h"

namespace bioforage::campaign {

struct RunRow {
  const Run* run = nullptr;
  int domain = -1;
  metrics::RunStatus status = metrics::RunStatus::kPending;  // written as RunStatusName
  int exit_code = -1;
  bool has_metrics = false;
  bool stalled = false;  // the record ends "stalled" (the stall detector)
  RunMetrics metrics;
  double wall_time_s = 0.0;
  double start_unix_s = 0.0;  // 0: unknown
  double end_unix_s = 0.0;
};
std::string RunsCsvHeader();
std::string RunsCsvLine(const RunRow& row);
// A field quoted as CSV needs it (commas, quotes, newlines).
std::string CsvField(const std::string& text);
// The fields of one CSV line (fields may be quoted, with "" for a quote).
std::vector<std::string> SplitCsvLine(const std::string& line);

// One row of a runs.csv read back: column -> value.
using CsvRow = std::map<std::string, std::string>;
// A runs.csv as id -> row; empty if the file does not exist.
std::map<std::string, CsvRow> ReadRunsCsv(const std::string& path);
// The value of a column as a number; `fallback` if it is missing, empty or not a number.
double CsvNumber(const CsvRow& row, const std::string& column, double fallback);

// Writes OUT_DIR/runs.csv at once (atomically).
void WriteRunsCsv(const std::string& out_dir, const std::vector<RunRow>& rows);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_RUNS_CSV_H_
