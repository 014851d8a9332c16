#include "batch/error_stats.h"

#include <algorithm>
#include <cmath>

namespace visim::batch {

ErrorStats ComputeErrorStats(std::vector<double> values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum2 = 0.0;
  for (double v : values) {
    sum2 += v * v;
    s.max = std::max(s.max, v);
  }
  s.rmse = std::sqrt(sum2 / static_cast<double>(values.size()));
  // Rank ceil(0.99 n), 1-based.
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + (rank - 1), values.end());
  s.p99 = values[rank - 1];
  return s;
}

}  // namespace visim::batch
