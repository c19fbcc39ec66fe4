// report.md: the paper's tables (1-5) and figures (3, 4) from a campaign's runs, in Markdown.
#ifndef BIOFORAGE_APP_REPORT_MARKDOWN_H_
#define BIOFORAGE_APP_REPORT_MARKDOWN_H_

#include <string>
#include <vector>

#include "app/report/analyse.h"

namespace bioforage::report {

// The report. `plots` names the PNG files written (empty if none); `plot_error` says why they
// are missing.
std::string ReportMarkdown(const ReportInput& input, const std::vector<std::string>& plots,
                           const std::string& plot_error);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_MARKDOWN_H_
