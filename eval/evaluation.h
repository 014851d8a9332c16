#ifndef VISIM_EVAL_EVALUATION_H_
#define VISIM_EVAL_EVALUATION_H_

// Evaluation of one estimated trajectory against ground truth: association by time, alignment,
// then the metrics of eval/metrics.h.

#include <vector>

#include "absl/status/statusor.h"
#include "eval/alignment.h"
#include "eval/metrics.h"
#include "eval/trajectory_io.h"
#include "trajectory/time.h"

namespace visim::eval {

struct EvaluationOptions {
  // Alignment of the estimate before ATE and RPE (and the per-time errors).
  AlignmentMethod alignment = AlignmentMethod::kSE3;
  // Alignment before the NEES. A VIO observes roll and pitch against gravity, so its covariance
  // holds them tight; a 6-DoF alignment fitted to noisy positions tilts the estimate by more than
  // that and inflates the orientation NEES of a consistent filter (3.6-16.6 against 2.1-2.6 in a
  // tum_corridor study). Position+yaw only moves what a VIO cannot observe. Rotating the
  // covariances with the alignment would not help: a NEES is unchanged when error and
  // covariance turn together; it is the tilt the alignment adds to the error that inflates it.
  AlignmentMethod nees_alignment = AlignmentMethod::kPositionYaw;
  // Association window (eval/association.h); 20 ms as in ov_eval and the TUM tools.
  TimeNs max_time_difference = 20 * 1000 * 1000;
  // RPE segment lengths and end-point tolerance; ov_eval's defaults.
  std::vector<double> rpe_lengths_m = {8.0, 16.0, 24.0, 32.0, 40.0, 48.0};
  double rpe_tolerance_m = 0.5;
  // Two-sided probability of the NEES chi-square bounds.
  double confidence = 0.95;
};

struct RunEvaluation {
  size_t estimate_poses = 0;
  size_t ground_truth_poses = 0;
  SimilarityTransform alignment;  // estimate frame -> ground-truth frame
  MatchedTrajectories matched;    // associated pairs, estimate aligned into the ground-truth frame
  // Errors after `alignment`; with covariances, the sigma and NEES fields are those after
  // `nees_alignment` (the same transform when the options ask for the same method).
  std::vector<ErrorSample> series;
  // With covariances: the transform of the NEES alignment and the whole series after it (errors
  // too, so the errors can be shown against their sigma bounds); empty without covariances.
  SimilarityTransform nees_alignment;
  std::vector<ErrorSample> nees_series;
  AteResult ate;
  std::vector<RpeResult> rpe;
  bool has_nees = false;
  NeesResult nees;
  // What makes the figures above less telling than they look (a poorly fixed alignment), one
  // sentence each, for the user.
  std::vector<std::string> warnings;
};

// Maps an estimate into the ground-truth frame: p -> s R p + t, R_GI -> R R_GI. The position
// covariance becomes s^2 R P R^T; the orientation covariance, a body-frame error, is unchanged.
void ApplyAlignment(const SimilarityTransform& transform, MatchedTrajectories* matched);

// InvalidArgument when fewer than 3 estimate stamps find a ground-truth stamp within the window,
// or when the alignment is degenerate.
absl::StatusOr<RunEvaluation> EvaluateRun(const EvalTrajectory& ground_truth,
                                          const EvalTrajectory& estimate,
                                          const EvaluationOptions& options);

}  // namespace visim::eval

#endif  // VISIM_EVAL_EVALUATION_H_
