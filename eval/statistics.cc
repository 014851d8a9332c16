#include "eval/statistics.h"

#include <algorithm>
#include <cmath>

namespace visim::eval {

Summary Summarize(std::vector<double> values) {
  Summary summary;
  summary.count = values.size();
  if (values.empty()) return summary;
  const double n = static_cast<double>(values.size());
  double sum = 0.0, sum_squares = 0.0;
  for (double v : values) {
    sum += v;
    sum_squares += v * v;
  }
  summary.mean = sum / n;
  summary.rmse = std::sqrt(sum_squares / n);
  // Two passes: the deviations from the mean, not sum_squares - n mean^2, which cancels to
  // noise when the spread is small against the mean.
  double sum_deviations = 0.0;
  for (double v : values) sum_deviations += (v - summary.mean) * (v - summary.mean);
  summary.std = std::sqrt(sum_deviations / n);
  const auto [min, max] = std::minmax_element(values.begin(), values.end());
  summary.min = *min;
  summary.max = *max;
  // The median by selection, not a full sort: O(n) where a run has 1e5 errors per list.
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  summary.median =
      values.size() % 2 == 1 ? *mid : 0.5 * (*std::max_element(values.begin(), mid) + *mid);
  return summary;
}

}  // namespace visim::eval
