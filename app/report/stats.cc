#include "app/report/stats.h"

#include <algorithm>
#include <cmath>

#include "app/campaign/format.h"
#include "core/metrics.h"

namespace bioforage::report {

using campaign::Num;

Stat Describe(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  const double nan = std::nan("");
  Stat s{0, nan, nan, nan, nan, nan, nan, nan};
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() >= 2) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sem = std::sqrt(ss / static_cast<double>(v.size() - 1)) / std::sqrt(double(v.size()));
  }
  s.median = metrics::Quantile(v, 0.5);
  s.q1 = metrics::Quantile(v, 0.25);
  s.q3 = metrics::Quantile(v, 0.75);
  s.min = v.front();
  s.max = v.back();
  return s;
}

std::string MeanSem(const std::vector<double>& v, int precision) {
  const Stat s = Describe(v);
  if (s.n == 0) return kNoRuns;
  if (s.n == 1) return Num(s.mean, precision);
  return Num(s.mean, precision) + " ± " + Num(s.sem, precision);
}

std::string MeanSemN(const std::vector<double>& v, int precision) {
  const Stat s = Describe(v);
  if (s.n == 0) return kNoRuns;
  return MeanSem(v, precision) + " (n=" + std::to_string(s.n) + ")";
}

std::string EarlyLate(const std::vector<double>& early, const std::vector<double>& late,
                      int precision) {
  if (Describe(early).n == 0) return kNoRuns;
  return MeanSem(early, precision) + " → " + MeanSem(late, precision);
}

double Improvement(double first, double last) {
  if (!(std::isfinite(first) && std::isfinite(last)) || first <= 0) return std::nan("");
  return 100.0 * (first - last) / first;
}

}  // namespace bioforage::report
