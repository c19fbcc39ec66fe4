// Statistics over runs for the report's cells: mean, SEM, quartiles, and their notation; the
// bootstrap intervals of the claims table; when a series settles.
#ifndef BIOFORAGE_APP_REPORT_STATS_H_
#define BIOFORAGE_APP_REPORT_STATS_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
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

// A 95 % percentile bootstrap interval: `estimate` on the data, lo and hi the 2.5 % and 97.5 %
// quantiles of the estimate over kResamples resamples drawn with replacement. The generator is
// std::mt19937_64 seeded with kBootstrapSeed for every interval and a draw is rng() % n, both
// fixed by the standard, so the same data give the same interval on every machine. NaN fields
// for no finite data.
struct Interval {
  double estimate = std::numeric_limits<double>::quiet_NaN();
  double lo = std::numeric_limits<double>::quiet_NaN();
  double hi = std::numeric_limits<double>::quiet_NaN();
  bool Above(double x) const { return lo > x; }  // the whole interval above x
  bool Below(double x) const { return hi < x; }
  bool Contains(double x) const { return lo <= x && x <= hi; }
};
inline constexpr int kResamples = 2000;
inline constexpr uint64_t kBootstrapSeed = 20150320;  // the paper's acceptance date

using Estimator = std::function<double(const std::vector<double>&)>;
double MeanOf(const std::vector<double>& v);    // NaN for none
double MedianOf(const std::vector<double>& v);  // NaN for none
// `f` on the finite values of v, with its interval.
Interval Bootstrap(const std::vector<double>& v, const Estimator& f);
// The share k / n, as the mean of k ones and n - k zeros.
Interval ShareInterval(int k, size_t n);
// f(b) - f(a) for two independent groups, each resampled on its own (kResamples pairs).
Interval DifferenceInterval(const std::vector<double>& a, const std::vector<double>& b,
                            const Estimator& f);
// f(a) / f(b), the same way; NaN where f(b) is 0.
Interval RatioInterval(const std::vector<double>& a, const std::vector<double>& b,
                       const Estimator& f);
// An estimate over groups of items resampled as whole groups (a cluster bootstrap):
// f(the chosen groups, with repeats). The groups are indices 0 .. groups - 1.
Interval ClusterBootstrap(size_t groups,
                          const std::function<double(const std::vector<size_t>&)>& f);
// "0.62 [0.55, 0.70]" with `precision` decimals and an optional unit after the estimate; the
// estimate alone where the interval is the estimate itself (every resample gave it); "n/a"
// without data.
std::string WithInterval(const Interval& i, int precision, const std::string& unit = "");

// When a series settles: the first k (1-based, k >= window) such that, for every j >= k, the
// median of the `window` values ending at j lies within band * late of `late`, the series' late
// mean (metrics::EarlyLateOf(series, window): the mean of its last min(window, n / 2) values);
// n + 1 if the last running median is outside the band; -1 for a series shorter than `window`.
// A series that settles only at its end gives a k near n: a caller that needs to tell the two
// apart compares k with n.
int SettledAt(const std::vector<double>& series, int window, double band);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_STATS_H_
