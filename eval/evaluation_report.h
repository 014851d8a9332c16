#ifndef VISIM_EVAL_EVALUATION_REPORT_H_
#define VISIM_EVAL_EVALUATION_REPORT_H_

// Writing evaluation results: per-time error CSVs, a per-run CSV, a JSON summary and the table
// printed by `evaluate`.

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "eval/evaluation.h"
#include "eval/monte_carlo_stats.h"
#include "nlohmann/json.hpp"

namespace visim::eval {

// Columns: t [s, exact to the ns], t_rel [s since the first row], pos_err_{x,y,z} [m, p_gt - p_est
// in G], pos_err [m], ori_err_{x,y,z} [deg, body frame], ori_err [deg], pos_sigma_{x,y,z} [m],
// ori_sigma_{x,y,z} [deg], nees_pos, nees_ori, gt_{x,y,z} and est_{x,y,z} [m, the positions in
// G, the estimate aligned], nees_pos_err_{x,y,z} [m] and nees_ori_err_{x,y,z} [deg] (the errors
// after the NEES alignment). Errors and positions are after the run's alignment, sigma, NEES and
// the nees_*_err columns after its NEES alignment; without covariances those are empty.
absl::Status WriteErrorSeriesCsv(const std::string& path, const RunEvaluation& run);

// Columns: t, t_rel, anees_pos, anees_ori, lower, upper (the per-time bounds).
absl::Status WriteAneesCsv(const std::string& path, const AneesSeries& anees);

// One row per run: name, poses, matched, ATE RMSE, RPE RMSE per length, mean NEES, then the mean,
// median, std and max of the ATE and of each RPE length (columns named <rmse column>_<stat>).
absl::Status WriteRunsCsv(const std::string& path, absl::Span<const std::string> names,
                          absl::Span<const RunEvaluation> runs);

nlohmann::json SummaryJson(absl::Span<const std::string> names,
                           absl::Span<const RunEvaluation> runs, const MonteCarloResult& aggregate,
                           const EvaluationOptions& options);

// A plain-text table of the runs and, for several runs, their aggregate.
std::string FormatTable(absl::Span<const std::string> names, absl::Span<const RunEvaluation> runs,
                        const MonteCarloResult& aggregate);

}  // namespace visim::eval

#endif  // VISIM_EVAL_EVALUATION_REPORT_H_
