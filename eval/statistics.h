#ifndef VISIM_EVAL_STATISTICS_H_
#define VISIM_EVAL_STATISTICS_H_

// The summary statistics of a list of errors, as evo reports them (rmse, mean, median, std, min,
// max; std is the population standard deviation, numpy's default).

#include <cstddef>
#include <vector>

namespace visim::eval {

struct Summary {
  size_t count = 0;
  double rmse = 0.0;  // sqrt(mean(v^2))
  double mean = 0.0;
  double median = 0.0;  // mean of the two middle values for an even count
  double std = 0.0;     // sqrt(mean((v - mean)^2)), divided by the count
  double min = 0.0;
  double max = 0.0;
};

// All zero for no values.
Summary Summarize(std::vector<double> values);

}  // namespace visim::eval

#endif  // VISIM_EVAL_STATISTICS_H_
