// Order statistics of the benchmark and evaluation reports (by value: the input is sorted in a copy).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace poegrasp {

/// The median (the mean of the two middle values for an even count); 0 for no values.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The nearest-rank percentile, f in (0, 1]: the smallest value with at least a share f of the
/// values at or below it; 0 for no values.
inline double nearestRankPercentile(std::vector<double> v, double f) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(f * static_cast<double>(v.size())));
  return v[std::min(v.size(), std::max<std::size_t>(rank, 1)) - 1];
}

}  // namespace poegrasp
