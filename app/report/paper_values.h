// The paper's own numbers beside ours: configs/paper_values.json lists each number the paper
// prints (or fixes in words through an equation: marked derived), with its source; the report
// computes ours for each from the campaign, with its 95 % bootstrap interval, and the
// difference. The ids and what ours is for each:
//   s_start/<count>/<class>/<robots>  mean S(w) of the first window of the STM runs of that
//                                     class and group size, count "cycles" or "retrievals"
//   a5_rw_convergence/<robots>        median Rw at which the Rw time settles, A5 STM runs that
//                                     specialised (claims: RwTimeSettledAt)
//   d_start/<robots>                  mean D(0) over the runs of that group size
//   d_final_ltm/<robots>              mean final D over the runs with alpha < 1 of that size
//   distance/<arena>/<pair>           the distance between the two targets in the arena config
// An id it does not know gets no value of ours ("n/a").
#ifndef BIOFORAGE_APP_REPORT_PAPER_VALUES_H_
#define BIOFORAGE_APP_REPORT_PAPER_VALUES_H_

#include <string>
#include <vector>

#include "app/report/analyse.h"
#include "app/report/claims.h"

namespace bioforage::report {

// The paper's numbers of a values file, ours and the differences NaN. Throws ConfigError for a
// file that is missing or is not a bioforage-paper-values/1 file.
std::vector<PaperComparison> ReadPaperValues(const std::string& path);
// Fills ours and the difference of each from the input's runs.
void CompareWithPaper(const ReportInput& input, std::vector<PaperComparison>* values);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_PAPER_VALUES_H_
