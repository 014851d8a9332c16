#ifndef VISIM_EVAL_MONTE_CARLO_STATS_H_
#define VISIM_EVAL_MONTE_CARLO_STATS_H_

// Aggregation of the evaluations of several runs of one scene (Monte Carlo) against the same
// ground truth.

#include <vector>

#include "absl/types/span.h"
#include "eval/chi_square.h"
#include "eval/evaluation.h"
#include "eval/statistics.h"
#include "trajectory/time.h"

namespace visim::eval {

struct MonteCarloRpe {
  double length_m = 0.0;
  Summary position_rmse_m;  // over the runs that have a segment of this length
  Summary orientation_rmse_deg;
};

// The average NEES over N runs at each ground-truth stamp that every run evaluated:
// ANEES(t) = 1/N sum_runs NEES_run(t). For consistent runs N * ANEES(t) ~ chi-square(3 N), so
// ANEES(t) lies within `per_time_bounds` with probability `confidence`.
struct AneesSeries {
  std::vector<TimeNs> t;
  std::vector<double> position;
  std::vector<double> orientation;
  NeesBounds per_time_bounds;
  double confidence = 0.0;  // the probability per_time_bounds hold
  // Share of the stamps whose ANEES is within per_time_bounds (about `confidence` when consistent).
  double position_inside_fraction = 0.0;
  double orientation_inside_fraction = 0.0;
  // Time averages of ANEES(t) and their bounds if all N * T samples were independent
  // (chi-square(3 N T) / (N T)): a filter's errors are correlated in time, so read these bounds
  // as a guide; the per-time test above is the rigorous one.
  double mean_position = 0.0;
  double mean_orientation = 0.0;
  NeesBounds mean_bounds;
};

struct MonteCarloResult {
  size_t runs = 0;
  Summary ate_position_m;
  Summary ate_orientation_deg;
  std::vector<MonteCarloRpe> rpe;  // lengths as in the runs
  bool has_nees = false;           // every run had covariances and they share >= 1 stamp
  AneesSeries anees;
};

// `runs` must be non-empty and all computed with the same RPE lengths.
MonteCarloResult AggregateRuns(absl::Span<const RunEvaluation> runs, double confidence);

}  // namespace visim::eval

#endif  // VISIM_EVAL_MONTE_CARLO_STATS_H_
