#ifndef VISIM_EVAL_METRICS_H_
#define VISIM_EVAL_METRICS_H_

// Error metrics of an estimated trajectory against ground truth, on poses already associated
// one-to-one and aligned (see eval/evaluation.h).

#include <cmath>
#include <limits>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/types/span.h"
#include "eval/chi_square.h"
#include "eval/statistics.h"
#include "trajectory/pose_file.h"

namespace visim::eval {

// Matched poses: est[i] estimates gt[i]. Covariances (of est, in the conventions of
// eval/trajectory_io.h) are empty or one per pose.
struct MatchedTrajectories {
  std::vector<StampedPose> gt;
  std::vector<StampedPose> est;
  std::vector<Eigen::Matrix3d> cov_orientation;
  std::vector<Eigen::Matrix3d> cov_position;

  bool has_covariance() const { return !cov_position.empty(); }
};

// The error of one pose.
struct ErrorSample {
  TimeNs t = 0;                                                 // ground-truth stamp
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();     // p_gt - p_est, in G [m]
  Eigen::Vector3d orientation_error = Eigen::Vector3d::Zero();  // Log(R_est^T R_gt), body [rad]
  // With covariances only (else NaN): standard deviations per component and the NEES.
  Eigen::Vector3d position_sigma = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Vector3d orientation_sigma = Eigen::Vector3d::Constant(std::nan(""));
  double nees_position = std::nan("");
  double nees_orientation = std::nan("");
};

// Rotation vector of a unit quaternion, angle in [0, pi]; exact near 0 (atan2, no acos).
Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q);

// The error of one pose; with covariances (both non-null) also the sigmas and the NEES
// e^T P^-1 e, 3 dof each.
ErrorSample ComputeErrorSample(const StampedPose& gt, const StampedPose& est,
                               const Eigen::Matrix3d* cov_position,
                               const Eigen::Matrix3d* cov_orientation);

// One ErrorSample per matched pose.
std::vector<ErrorSample> ComputeErrorSeries(const MatchedTrajectories& matched);

// Absolute trajectory error: RMSE of |position error| [m] and of the orientation error angle
// [deg] over all samples, and the other statistics of the same two lists (evo's APE with
// `-r trans_part` and `-r angle_deg`).
struct AteResult {
  size_t samples = 0;
  double position_rmse_m = 0.0;       // position_m.rmse
  double orientation_rmse_deg = 0.0;  // orientation_deg.rmse
  Summary position_m;
  Summary orientation_deg;
};
AteResult ComputeAte(absl::Span<const ErrorSample> series);

// Relative pose error over sub-trajectories of a travelled distance, as ov_eval computes it
// (the KITTI/TUM-style distance-based RPE): for every start pose i, the end pose j >= i is the one
// whose ground-truth travelled distance d_j is closest to d_i + length, kept when
// |d_j - d_i - length| < tolerance_m. The segment error is E = (T_gt_i^-1 T_gt_j)^-1
// (T_est_i^-1 T_est_j); its translation norm [m] and rotation angle [deg] are reported (both are
// what ov_eval reports: its rotation of E into the world frame changes neither). A length with no
// segment has segments == 0 and zero errors.
struct RpeResult {
  double length_m = 0.0;
  size_t segments = 0;
  double position_mean_m = 0.0;       // position_m.mean
  double position_rmse_m = 0.0;       // position_m.rmse
  double orientation_mean_deg = 0.0;  // orientation_deg.mean
  double orientation_rmse_deg = 0.0;  // orientation_deg.rmse
  Summary position_m;                 // over the segments
  Summary orientation_deg;
};
std::vector<RpeResult> ComputeRpe(const MatchedTrajectories& matched,
                                  absl::Span<const double> lengths_m, double tolerance_m);

// Time average of the NEES of one run, and the chi-square bounds of that average if the samples
// were independent (samples * average ~ chi-square(3 * samples)).
struct NeesResult {
  size_t samples = 0;
  double mean_position = 0.0;
  double mean_orientation = 0.0;
  NeesBounds bounds;
};
// Requires samples with NEES (a series with covariances); `confidence` in (0, 1).
NeesResult ComputeNees(absl::Span<const ErrorSample> series, double confidence);

}  // namespace visim::eval

#endif  // VISIM_EVAL_METRICS_H_
