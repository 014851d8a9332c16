#include "eval/evaluation.h"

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
  for (const StampPair& pair : pairs) {
    matched.gt.push_back(ground_truth.poses[pair.gt_index]);
    matched.est.push_back(estimate.poses[pair.est_index]);
    if (estimate.has_covariance()) {
      matched.cov_orientation.push_back(estimate.cov_orientation[pair.est_index]);
      matched.cov_position.push_back(estimate.cov_position[pair.est_index]);
    }
  }

  std::vector<Eigen::Vector3d> est_positions, gt_positions;
  est_positions.reserve(pairs.size());
  gt_positions.reserve(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    est_positions.push_back(matched.est[i].p_GI);
    gt_positions.push_back(matched.gt[i].p_GI);
  }
  VISIM_ASSIGN_OR_RETURN(run.alignment,
                         AlignPositions(est_positions, gt_positions, options.alignment));
  ApplyAlignment(run.alignment, &matched);

  run.series = ComputeErrorSeries(matched);
  run.ate = ComputeAte(run.series);
  run.rpe = ComputeRpe(matched, options.rpe_lengths_m, options.rpe_tolerance_m);
  run.has_nees = matched.has_covariance();
  if (run.has_nees) run.nees = ComputeNees(run.series, options.confidence);
  return run;
}

}  // namespace visim::eval
