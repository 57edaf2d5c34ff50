// Small signal measurements shared by the leg controller tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace neuroloco::test {

// Times (fractional steps) where x crosses `level` upwards, by linear interpolation.
inline std::vector<double> upward_crossings(const std::vector<double>& x, double level = 0.0) {
  std::vector<double> t;
  for (std::size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] < level && x[i] >= level) t.push_back(static_cast<double>(i - 1) + (level - x[i - 1]) / (x[i] - x[i - 1]));
  return t;
}

// Mean period (steps) from the upward crossings after `skip` initial ones; 0 if fewer than two remain.
inline double mean_period(const std::vector<double>& x, std::size_t skip = 2, double level = 0.0) {
  const auto t = upward_crossings(x, level);
  if (t.size() < skip + 2) return 0;
  return (t.back() - t[skip]) / static_cast<double>(t.size() - 1 - skip);
}

inline double max_abs(const std::vector<double>& x, std::size_t from = 0) {
  double m = 0;
  for (std::size_t i = from; i < x.size(); ++i) m = std::max(m, std::abs(x[i]));
  return m;
}

}  // namespace neuroloco::test
