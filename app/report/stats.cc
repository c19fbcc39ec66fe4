#include "app/report/stats.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "app/runs/format.h"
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

namespace {

std::vector<double> Finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v) {
    if (std::isfinite(x)) out.push_back(x);
  }
  return out;
}

// The interval of `draws` (finite ones) around `estimate`.
Interval FromDraws(double estimate, std::vector<double> draws) {
  draws = Finite(draws);
  std::sort(draws.begin(), draws.end());
  const double nan = std::nan("");
  if (!std::isfinite(estimate) || draws.empty()) return {estimate, nan, nan};
  return {estimate, metrics::Quantile(draws, 0.025), metrics::Quantile(draws, 0.975)};
}

// One resample of v with replacement.
std::vector<double> Resample(const std::vector<double>& v, std::mt19937_64& rng) {
  std::vector<double> out(v.size());
  for (double& x : out) x = v[static_cast<size_t>(rng() % v.size())];
  return out;
}

}  // namespace

double MeanOf(const std::vector<double>& v) { return Describe(v).mean; }

double MedianOf(const std::vector<double>& v) { return Describe(v).median; }

Interval Bootstrap(const std::vector<double>& v, const Estimator& f) {
  const std::vector<double> x = Finite(v);
  if (x.empty()) return FromDraws(std::nan(""), {});
  std::mt19937_64 rng(kBootstrapSeed);
  std::vector<double> draws;
  draws.reserve(kResamples);
  for (int b = 0; b < kResamples; ++b) draws.push_back(f(Resample(x, rng)));
  return FromDraws(f(x), std::move(draws));
}

Interval ShareInterval(int k, size_t n) {
  std::vector<double> v(n, 0.0);
  for (size_t i = 0; i < n && static_cast<int>(i) < k; ++i) v[i] = 1.0;
  return Bootstrap(v, MeanOf);
}

namespace {

Interval TwoGroups(const std::vector<double>& a, const std::vector<double>& b,
                   const std::function<double(double, double)>& combine, const Estimator& f) {
  const std::vector<double> xa = Finite(a), xb = Finite(b);
  if (xa.empty() || xb.empty()) return FromDraws(std::nan(""), {});
  std::mt19937_64 rng(kBootstrapSeed);
  std::vector<double> draws;
  draws.reserve(kResamples);
  for (int i = 0; i < kResamples; ++i) {
    const double fa = f(Resample(xa, rng));
    draws.push_back(combine(fa, f(Resample(xb, rng))));
  }
  return FromDraws(combine(f(xa), f(xb)), std::move(draws));
}

}  // namespace

Interval DifferenceInterval(const std::vector<double>& a, const std::vector<double>& b,
                            const Estimator& f) {
  return TwoGroups(
      a, b, [](double fa, double fb) { return fb - fa; }, f);
}

Interval RatioInterval(const std::vector<double>& a, const std::vector<double>& b,
                       const Estimator& f) {
  return TwoGroups(
      a, b, [](double fa, double fb) { return fb != 0.0 ? fa / fb : std::nan(""); }, f);
}

Interval ClusterBootstrap(size_t groups,
                          const std::function<double(const std::vector<size_t>&)>& f) {
  if (groups == 0) return FromDraws(std::nan(""), {});
  std::vector<size_t> all(groups);
  for (size_t g = 0; g < groups; ++g) all[g] = g;
  std::mt19937_64 rng(kBootstrapSeed);
  std::vector<double> draws;
  draws.reserve(kResamples);
  std::vector<size_t> pick(groups);
  for (int b = 0; b < kResamples; ++b) {
    for (size_t& g : pick) g = static_cast<size_t>(rng() % groups);
    draws.push_back(f(pick));
  }
  return FromDraws(f(all), std::move(draws));
}

std::string WithInterval(const Interval& i, int precision, const std::string& unit) {
  if (!std::isfinite(i.estimate)) return "n/a";
  std::string out = Num(i.estimate, precision) + unit;
  if (std::isfinite(i.lo) && std::isfinite(i.hi) && !(i.lo == i.estimate && i.hi == i.estimate)) {
    out += " [" + Num(i.lo, precision) + ", " + Num(i.hi, precision) + "]";
  }
  return out;
}

int SettledAt(const std::vector<double>& series, int window, double band) {
  const int n = static_cast<int>(series.size());
  if (window < 1 || n < window) return -1;
  const double late = metrics::EarlyLateOf(series, window).late;
  int settled = n + 1;
  for (int j = n; j >= window; --j) {
    const double m =
        MedianOf(std::vector<double>(series.begin() + (j - window), series.begin() + j));
    if (!(std::fabs(m - late) <= band * std::fabs(late))) break;
    settled = j;
  }
  return settled;
}

}  // namespace bioforage::report
