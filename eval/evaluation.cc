#include "eval/evaluation.h"

#include <optional>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "eval/association.h"

namespace visim::eval {
namespace {

std::vector<TimeNs> Stamps(const std::vector<StampedPose>& poses) {
  std::vector<TimeNs> stamps(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) stamps[i] = poses[i].t;
  return stamps;
}

absl::StatusOr<SimilarityTransform> Align(const MatchedTrajectories& matched,
                                          AlignmentMethod method) {
  std::vector<Eigen::Vector3d> est_positions, gt_positions;
  est_positions.reserve(matched.est.size());
  gt_positions.reserve(matched.gt.size());
  for (size_t i = 0; i < matched.est.size(); ++i) {
    est_positions.push_back(matched.est[i].p_GI);
    gt_positions.push_back(matched.gt[i].p_GI);
  }
  return AlignPositions(est_positions, gt_positions, method);
}

}  // namespace

void ApplyAlignment(const SimilarityTransform& transform, MatchedTrajectories* matched) {
  const Eigen::Quaterniond q(transform.R);
  for (StampedPose& pose : matched->est) {
    pose.p_GI = transform * pose.p_GI;
    pose.q_GI = (q * pose.q_GI).normalized();
  }
  const double s2 = transform.s * transform.s;
  for (Eigen::Matrix3d& P : matched->cov_position) {
    P = s2 * transform.R * P * transform.R.transpose();
  }
}

absl::StatusOr<RunEvaluation> EvaluateRun(const EvalTrajectory& ground_truth,
                                          const EvalTrajectory& estimate,
                                          const EvaluationOptions& options) {
  RunEvaluation run;
  run.estimate_poses = estimate.poses.size();
  run.ground_truth_poses = ground_truth.poses.size();
  const std::vector<StampPair> pairs = AssociateByTime(
      Stamps(estimate.poses), Stamps(ground_truth.poses), options.max_time_difference);
  if (pairs.size() < 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("only ", pairs.size(), " of ", estimate.poses.size(),
                     " estimate stamps are within ", NanosToSeconds(options.max_time_difference),
                     " s of a ground-truth stamp (need 3); do the files share a time base?"));
  }
  MatchedTrajectories& matched = run.matched;
  matched.gt.reserve(pairs.size());
  matched.est.reserve(pairs.size());
  if (estimate.has_covariance()) {
    matched.cov_orientation.reserve(pairs.size());
    matched.cov_position.reserve(pairs.size());
  }
  for (const StampPair& pair : pairs) {
    matched.gt.push_back(ground_truth.poses[pair.gt_index]);
    matched.est.push_back(estimate.poses[pair.est_index]);
    if (estimate.has_covariance()) {
      matched.cov_orientation.push_back(estimate.cov_orientation[pair.est_index]);
      matched.cov_position.push_back(estimate.cov_position[pair.est_index]);
    }
  }

  VISIM_ASSIGN_OR_RETURN(run.alignment, Align(matched, options.alignment));
  // The NEES alignment starts from the unaligned estimate; kept only when it differs.
  std::optional<MatchedTrajectories> for_nees;
  if (matched.has_covariance() && options.nees_alignment != options.alignment) {
    for_nees = matched;
  }
  ApplyAlignment(run.alignment, &matched);

  run.series = ComputeErrorSeries(matched);
  run.ate = ComputeAte(run.series);
  run.rpe = ComputeRpe(matched, options.rpe_lengths_m, options.rpe_tolerance_m);
  run.has_nees = matched.has_covariance();
  if (!run.has_nees) return run;
  run.nees_alignment = run.alignment;
  run.nees_series = run.series;
  if (for_nees.has_value()) {
    auto transform = Align(*for_nees, options.nees_alignment);
    if (!transform.ok()) {
      return absl::Status(transform.status().code(),
                          absl::StrCat("for the NEES: ", transform.status().message()));
    }
    run.nees_alignment = *transform;
    ApplyAlignment(run.nees_alignment, &*for_nees);
    run.nees_series = ComputeErrorSeries(*for_nees);
    for (size_t i = 0; i < run.series.size(); ++i) {
      ErrorSample& sample = run.series[i];
      const ErrorSample& consistency = run.nees_series[i];
      sample.position_sigma = consistency.position_sigma;
      sample.orientation_sigma = consistency.orientation_sigma;
      sample.nees_position = consistency.nees_position;
      sample.nees_orientation = consistency.nees_orientation;
    }
  }
  run.nees = ComputeNees(run.series, options.confidence);
  return run;
}

}  // namespace visim::eval
