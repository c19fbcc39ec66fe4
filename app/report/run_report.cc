#include "app/report/run_report.h"

namespace bioforage::report {

std::vector<std::string> WriteRunReport(const std::string& run_dir, const std::string& python,
                                        std::string* error, const std::string& out_dir) {
  (void)run_dir;
  (void)python;
  (void)out_dir;
  if (error != nullptr) *error = "the run report is not written yet";
  return {};
}

}  // namespace bioforage::report
