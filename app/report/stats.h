// Statistics over runs for the report's cells: mean, SEM, quartiles, and their notation.
#ifndef BIOFORAGE_APP_REPORT_STATS_H_
#define BIOFORAGE_APP_REPORT_STATS_H_

#include <cstddef>
#include <string>
#include <vector>

namespace bioforage::report {

// What a cell shows for a group without runs.
inline constexpr const char* kNoRuns = "n/a (no runs)";

struct Stat {
  size_t n = 0;  // finite values
  double mean;
  double sem;  // standard error of the mean, NaN for fewer than 2 values
  double median;
  double q1;
  double q3;
  double min;
  double max;
};

// The finite values of v described (NaN fields for none).
Stat Describe(std::vector<double> v);

// "12.3 ± 0.4" (SEM over the runs), "12.3" for a single run, kNoRuns for none.
std::string MeanSem(const std::vector<double>& v, int precision);
// MeanSem with " (n=N)".
std::string MeanSemN(const std::vector<double>& v, int precision);
// "early → late", each as MeanSem.
std::string EarlyLate(const std::vector<double>& early, const std::vector<double>& late,
                      int precision);
// 100 (first - last) / first; NaN unless both are finite and first > 0.
double Improvement(double first, double last);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_STATS_H_
