#pragma once
// Order statistics for the probes' printed figures.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace es::probe {

/// The q-quantile (0..1) of `values` as the element at rank floor(q (n - 1)) of the sorted values;
/// 0 when there are none.
inline double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto rank = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  return values[static_cast<std::size_t>(rank)];
}

}  // namespace es::probe
