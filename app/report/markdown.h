// report.md: the paper's tables (1-5) and figures (3, 4) from a campaign's runs, in Markdown.
#ifndef BIOFORAGE_APP_REPORT_MARKDOWN_H_
#define BIOFORAGE_APP_REPORT_MARKDOWN_H_

#include <string>
#include <vector>

#include "app/report/analyse.h"

namespace bioforage::report {

// A Markdown pipe table ('|' in a cell escaped); an empty cell is shown as `empty_cell`.
class MarkdownTable {
 public:
  MarkdownTable(std::vector<std::string> header, std::string empty_cell)
      : header_(std::move(header)), empty_cell_(std::move(empty_cell)) {}
  void Row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str() const;  // the table and a blank line

 private:
  std::string Line(const std::vector<std::string>& cells) const;
  std::vector<std::string> header_;
  std::string empty_cell_;
  std::vector<std::vector<std::string>> rows_;
};

// The report. `plots` names the PNG files written (empty if none); `plot_error` says why they
// are missing.
std::string ReportMarkdown(const ReportInput& input, const std::vector<std::string>& plots,
                           const std::string& plot_error);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_MARKDOWN_H_
