#include "eval/evaluation.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "eval/association.h"

namespace visim::eval {
namespace {

std::vector<TimeNs> Stamps(const std::vector<StampedPose>& poses) {
  std::vector<TimeNs> stamps(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) stamps[i] = poses[i].t;
  return stamps;
}

StampedPose AlignedPose(const SimilarityTransform& transform, const Eigen::Quaterniond& q,
                        StampedPose pose) {
  pose.p_GI = transform * pose.p_GI;
  pose.q_GI = (q * pose.q_GI).normalized();
  return pose;
}

Eigen::Matrix3d AlignedCovariance(const SimilarityTransform& transform, const Eigen::Matrix3d& P) {
  return transform.s * transform.s * transform.R * P * transform.R.transpose();
}

// The series `matched` would give after `transform`, without aligning a copy of it.
std::vector<ErrorSample> AlignedErrorSeries(const MatchedTrajectories& matched,
                                            const SimilarityTransform& transform) {
  const Eigen::Quaterniond q(transform.R);
  std::vector<ErrorSample> series(matched.est.size());
  for (size_t i = 0; i < series.size(); ++i) {
    const Eigen::Matrix3d cov_position = AlignedCovariance(transform, matched.cov_position[i]);
    series[i] = ComputeErrorSample(matched.gt[i], AlignedPose(transform, q, matched.est[i]),
                                   &cov_position, &matched.cov_orientation[i]);
  }
  return series;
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
  for (StampedPose& pose : matched->est) pose = AlignedPose(transform, q, pose);
  for (Eigen::Matrix3d& P : matched->cov_position) P = AlignedCovariance(transform, P);
}

absl::StatusOr<RunEvaluation> EvaluateRun(const EvalTrajectory& ground_truth,
                                          const EvalTrajectory& estimate,
                                          const EvaluationOptions& options) {
  RunEvaluation run;
  run.estimate_poses = estimate.poses.size();
  run.ground_truth_poses = ground_truth.poses.size();
  const std::vector<StampPair> pairs = AssociateByTime(
      Stamps(estimate.poses), Stamps(ground_truth.poses), options.max_time_difference);
  if (pairs.size() < 3 && pairs.size() == estimate.poses.size()) {
    // Every stamp matched: the estimate is just short.
    return absl::InvalidArgumentError(
        absl::StrCat("the estimate has ", estimate.poses.size(), " poses; an evaluation needs 3"));
  }
  if (pairs.size() < 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("only ", pairs.size(), " of ", estimate.poses.size(),
                     " estimate stamps are within ", NanosToSeconds(options.max_time_difference),
                     " s of a ground-truth stamp (need 3); do the files share a time base?"));
  }
  // Association drops an estimate pose silently otherwise: one past the ground truth's ends, or
  // one that a ground-truth pose nearer another estimate pose serves.
  if (pairs.size() < estimate.poses.size()) {
    run.warnings.push_back(absl::StrFormat(
        "only %zu of its %zu poses are evaluated: the others have no ground-truth pose within "
        "%g s that is not nearer another of its poses (--max_dt; a ground-truth pose serves one "
        "estimate pose)",
        pairs.size(), estimate.poses.size(), NanosToSeconds(options.max_time_difference)));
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
  run.has_nees = matched.has_covariance();
  // The NEES alignment, when it differs, from the estimate before the ATE alignment.
  const bool own_nees_alignment = run.has_nees && options.nees_alignment != options.alignment;
  if (own_nees_alignment) {
    auto transform = Align(matched, options.nees_alignment);
    if (!transform.ok()) {
      return absl::Status(transform.status().code(),
                          absl::StrCat("for the NEES: ", transform.status().message()));
    }
    run.nees_alignment = *transform;
    run.nees_series = AlignedErrorSeries(matched, run.nees_alignment);
  }
  ApplyAlignment(run.alignment, &matched);

  if (own_nees_alignment) {
    // The errors after the ATE alignment, with the sigmas and NEES of the NEES alignment.
    run.series.resize(matched.est.size());
    for (size_t i = 0; i < run.series.size(); ++i) {
      ErrorSample& sample = run.series[i];
      const ErrorSample& consistency = run.nees_series[i];
      sample = ComputeErrorSample(matched.gt[i], matched.est[i], nullptr, nullptr);
      sample.position_sigma = consistency.position_sigma;
      sample.orientation_sigma = consistency.orientation_sigma;
      sample.nees_position = consistency.nees_position;
      sample.nees_orientation = consistency.nees_orientation;
    }
  } else {
    run.series = ComputeErrorSeries(matched);
  }
  run.ate = ComputeAte(run.series);
  if (options.alignment == AlignmentMethod::kSE3 || options.alignment == AlignmentMethod::kSim3) {
    // The fitted rotation about the positions' main direction rests on their spread across it:
    // its standard error is about the residual over that spread and sqrt(n). Above half a degree
    // it is of the size of a good estimator's orientation error.
    constexpr double kPoorlyFixedRad = 0.5 * M_PI / 180.0;
    std::vector<Eigen::Vector3d> gt_positions;
    gt_positions.reserve(matched.gt.size());
    for (const StampedPose& pose : matched.gt) gt_positions.push_back(pose.p_GI);
    const PositionSpread spread = SpreadOf(gt_positions);
    const double residual_m = run.ate.position_rmse_m;
    const double n = static_cast<double>(gt_positions.size());
    const double uncertainty_rad = spread.across_m > 0.0
                                       ? residual_m / (spread.across_m * std::sqrt(n))
                                       : (residual_m > 0.0 ? M_PI : 0.0);
    if (uncertainty_rad > kPoorlyFixedRad) {
      run.warnings.push_back(absl::StrFormat(
          "the %s alignment's rotation about the positions' main direction is uncertain by about "
          "%.2g deg (position residual %.2g m, %zu poses spread %.2g m along that direction and "
          "%.2g m across it): the orientation errors after it may be mostly the alignment's; a "
          "longer estimate, or --align=posyaw, fixes it",
          AlignmentMethodName(options.alignment), std::min(180.0, uncertainty_rad * 180.0 / M_PI),
          residual_m, gt_positions.size(), spread.along_m, spread.across_m));
    }
  }
  run.rpe = ComputeRpe(matched, options.rpe_lengths_m, options.rpe_tolerance_m);
  if (!run.has_nees) return run;
  if (!own_nees_alignment) {
    run.nees_alignment = run.alignment;
    run.nees_series = run.series;
  }
  run.nees = ComputeNees(run.series, options.confidence);
  return run;
}

}  // namespace visim::eval
