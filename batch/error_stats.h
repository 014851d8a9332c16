#ifndef VISIM_BATCH_ERROR_STATS_H_
#define VISIM_BATCH_ERROR_STATS_H_

// RMSE, 99th percentile and maximum of a series of non-negative errors (or magnitudes).

#include <cstddef>
#include <vector>

namespace visim::batch {

struct ErrorStats {
  size_t count = 0;
  double rmse = 0.0;
  double p99 = 0.0;  // the smallest value with at least 99 % of the series at or below it
  double max = 0.0;
};

ErrorStats ComputeErrorStats(std::vector<double> values);

}  // namespace visim::batch

#endif  // VISIM_BATCH_ERROR_STATS_H_
