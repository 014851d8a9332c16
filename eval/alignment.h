#ifndef VISIM_EVAL_ALIGNMENT_H_
#define VISIM_EVAL_ALIGNMENT_H_

#include <string>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace visim::eval {

enum class AlignmentMethod {
  kNone,         // identity: the estimate is already in the ground-truth frame
  kSE3,          // rotation + translation (6 DoF)
  kPositionYaw,  // rotation about gravity (z) + translation (4 DoF): what a VIO can observe
  kSim3,         // rotation + translation + scale (7 DoF): monocular visual odometry
};

// "none", "se3", "posyaw", "sim3"; InvalidArgument otherwise.
absl::StatusOr<AlignmentMethod> ParseAlignmentMethod(const std::string& name);
const char* AlignmentMethodName(AlignmentMethod method);

// x_G = s * R * x_E + t: maps the estimate's frame E into the ground-truth frame G.
struct SimilarityTransform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_E) const { return s * (R * x_E) + t; }
};

// The least-squares alignment of Umeyama (1991): minimises sum_i |gt_i - (s R est_i + t)|^2 over
// the transforms `method` allows, using the positions only. The 4-DoF case maximises
// trace(Rz(yaw) * sum est_i gt_i^T) in closed form: yaw = atan2(M10 - M01, M00 + M11) with
// M = sum (gt_i - mean) (est_i - mean)^T.
// InvalidArgument when the points cannot fix the transform: different counts, fewer than 3 (2 for
// position+yaw), or a degenerate spread (all points on a line for SE(3)/Sim(3), no horizontal
// extent for position+yaw).
absl::StatusOr<SimilarityTransform> AlignPositions(absl::Span<const Eigen::Vector3d> est,
                                                   absl::Span<const Eigen::Vector3d> gt,
                                                   AlignmentMethod method);

// How far `positions` spread, as RMS distances from their mean: along their main direction (the
// square root of their covariance's largest eigenvalue) and across it (of the second). A
// rotation fitted to them (an SE(3) or Sim(3) alignment) is fixed about the main direction only
// by the spread across it: with position residuals e over n points, to about e / (across sqrt(n))
// radians. Zero for fewer than two points.
struct PositionSpread {
  double along_m = 0.0;
  double across_m = 0.0;
};
PositionSpread SpreadOf(absl::Span<const Eigen::Vector3d> positions);

}  // namespace visim::eval

#endif  // VISIM_EVAL_ALIGNMENT_H_
