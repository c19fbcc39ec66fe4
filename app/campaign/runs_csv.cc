#include "app/campaign/runs_csv.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/runs/format.h"
#include "app/runs/runs.h"
#include "core/util/atomic_file.h"

namespace bioforage::campaign {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

std::string RunsCsvHeader() {
  return "id,arena,arena_class,robots,sequence,alpha,seed,domain,status,cycles_completed,"
         "solution,rw_time_first_s,rw_time_last_s,space_first,space_last,wall_time_s,exit_code,"
         "start_unix_s,end_unix_s\n";
}

std::string RunsCsvLine(const RunRow& row) {
  const Run& r = *row.run;
  auto opt = [](bool has, double v, int precision) { return has ? Num(v, precision) : ""; };
  std::ostringstream os;
  os << CsvField(r.id) << ',' << CsvField(r.arena) << ',' << CsvField(r.arena_class) << ','
     << r.robots << ',' << r.sequence << ',' << FormatAlpha(r.alpha) << ',' << r.seed << ','
     << (row.domain >= 0 ? std::to_string(row.domain) : "") << ','
     << metrics::RunStatusName(row.status) << ','
     << (row.has_metrics ? std::to_string(row.metrics.cycles) : "") << ','
     << CsvField(row.has_metrics ? row.metrics.solution_string : "") << ','
     << opt(row.has_metrics, row.metrics.rw_time_first, 3) << ','
     << opt(row.has_metrics, row.metrics.rw_time_last, 3) << ','
     << opt(row.has_metrics, row.metrics.space_first, 4) << ','
     << opt(row.has_metrics, row.metrics.space_last, 4) << ','
     << opt(row.wall_time_s > 0, row.wall_time_s, 2) << ','
     << (row.exit_code >= 0 ? std::to_string(row.exit_code) : "") << ','
     << opt(row.start_unix_s > 0, row.start_unix_s, 3) << ','
     << opt(row.end_unix_s > 0, row.end_unix_s, 3) << '\n';
  return os.str();
}

std::map<std::string, CsvRow> ReadRunsCsv(const std::string& path) {
  std::map<std::string, CsvRow> rows;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = SplitCsvLine(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.empty() || f[0].empty()) continue;
    CsvRow& row = rows[f[0]];
    for (size_t i = 0; i < f.size() && i < header.size(); ++i) row[header[i]] = f[i];
  }
  return rows;
}

double CsvNumber(const CsvRow& row, const std::string& column, double fallback) {
  const auto it = row.find(column);
  if (it == row.end() || it->second.empty()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : fallback;
}

void WriteRunsCsv(const std::string& out_dir, const std::vector<RunRow>& rows) {
  std::string text = RunsCsvHeader();
  for (const RunRow& row : rows) text += RunsCsvLine(row);
  WriteFileAtomically((std::filesystem::path(out_dir) / "runs.csv").string(), text);
}

}  // namespace bioforage::campaign
