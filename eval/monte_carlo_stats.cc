#include "eval/monte_carlo_stats.h"

#include <algorithm>

#include "absl/container/flat_hash_map.h"
#include "base/status_macros.h"

namespace visim::eval {

MonteCarloResult AggregateRuns(absl::Span<const RunEvaluation> runs, double confidence) {
  VISIM_CHECK(!runs.empty()) << "no runs to aggregate";
  MonteCarloResult result;
  result.runs = runs.size();

  std::vector<double> ate_position, ate_orientation;
  for (const RunEvaluation& run : runs) {
    ate_position.push_back(run.ate.position_rmse_m);
    ate_orientation.push_back(run.ate.orientation_rmse_deg);
  }
  result.ate_position_m = Summarize(ate_position);
  result.ate_orientation_deg = Summarize(ate_orientation);

  for (size_t k = 0; k < runs.front().rpe.size(); ++k) {
    MonteCarloRpe rpe;
    rpe.length_m = runs.front().rpe[k].length_m;
    std::vector<double> position, orientation;
    for (const RunEvaluation& run : runs) {
      VISIM_CHECK(run.rpe.size() == runs.front().rpe.size() && run.rpe[k].length_m == rpe.length_m)
          << "runs evaluated with different RPE lengths";
      if (run.rpe[k].segments == 0) continue;
      position.push_back(run.rpe[k].position_rmse_m);
      orientation.push_back(run.rpe[k].orientation_rmse_deg);
    }
    rpe.position_rmse_m = Summarize(position);
    rpe.orientation_rmse_deg = Summarize(orientation);
    result.rpe.push_back(rpe);
  }

  for (const RunEvaluation& run : runs) {
    if (!run.has_nees) return result;
  }
  // Stamps every run has: count the runs per stamp; the first run fixes the order.
  absl::flat_hash_map<TimeNs, int> runs_with_stamp;
  absl::flat_hash_map<TimeNs, std::pair<double, double>> nees_sums;
  for (const RunEvaluation& run : runs) {
    for (const ErrorSample& sample : run.series) {
      ++runs_with_stamp[sample.t];
      auto& sums = nees_sums[sample.t];
      sums.first += sample.nees_position;
      sums.second += sample.nees_orientation;
    }
  }
  const int n = static_cast<int>(runs.size());
  AneesSeries& anees = result.anees;
  for (const ErrorSample& sample : runs.front().series) {
    if (runs_with_stamp[sample.t] != n) continue;
    const auto& sums = nees_sums[sample.t];
    anees.t.push_back(sample.t);
    anees.position.push_back(sums.first / n);
    anees.orientation.push_back(sums.second / n);
  }
  if (anees.t.empty()) return result;
  result.has_nees = true;
  anees.per_time_bounds = AverageNeesBounds(3, n, confidence);
  anees.confidence = confidence;
  size_t position_inside = 0, orientation_inside = 0;
  for (size_t i = 0; i < anees.t.size(); ++i) {
    position_inside += anees.per_time_bounds.Contains(anees.position[i]) ? 1 : 0;
    orientation_inside += anees.per_time_bounds.Contains(anees.orientation[i]) ? 1 : 0;
    anees.mean_position += anees.position[i];
    anees.mean_orientation += anees.orientation[i];
  }
  const double stamps = static_cast<double>(anees.t.size());
  anees.position_inside_fraction = position_inside / stamps;
  anees.orientation_inside_fraction = orientation_inside / stamps;
  anees.mean_position /= stamps;
  anees.mean_orientation /= stamps;
  anees.mean_bounds = AverageNeesBounds(3, n * static_cast<int>(anees.t.size()), confidence);
  return result;
}

}  // namespace visim::eval
